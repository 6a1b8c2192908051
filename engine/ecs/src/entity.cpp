#include "cave/ecs/entity.hpp"

#include <limits>
#include <stdexcept>

namespace cave {

Entity EntityRegistry::create() {
    std::uint32_t index = 0;
    if (!free_.empty()) {
        index = free_.back();
        free_.pop_back();
    } else {
        if (slots_.size() >= Entity::invalid_index) throw std::length_error("EntityRegistry: out of entity slots");
        index = static_cast<std::uint32_t>(slots_.size());
        slots_.emplace_back();
    }
    slots_[index].alive = true;
    ++alive_count_;
    return Entity{index, slots_[index].generation};
}

bool EntityRegistry::destroy(Entity e) {
    if (!alive(e)) return false;
    Slot& slot = slots_[e.index];
    slot.alive = false;
    --alive_count_;
    if (slot.generation == std::numeric_limits<std::uint32_t>::max()) return true;  // retired
    ++slot.generation;
    free_.push_back(e.index);
    return true;
}

Entity EntityRegistry::at(std::uint32_t index) const {
    if (index >= slots_.size() || !slots_[index].alive) return null_entity;
    return Entity{index, slots_[index].generation};
}

void EntityRegistry::force_generation_for_testing(std::uint32_t index, std::uint32_t generation) {
    if (index < slots_.size()) slots_[index].generation = generation;
}

}  // namespace cave
