#include "cave/ecs/world.hpp"

#include <string>

namespace cave {

void CommandBuffer::destroy(Entity e) {
    commands_.emplace_back([e](World& w) { w.destroy(e); });
}

void World::require_alive(Entity e, const char* what) const {
    if (!entities_.alive(e)) {
        throw std::logic_error(std::string("World: ") + what + " on a dead or stale entity " + std::to_string(e.index) + ":" +
                               std::to_string(e.generation));
    }
}

bool World::destroy(Entity e) {
    if (!entities_.alive(e)) return false;
    // Check every pool first so a rejected destroy leaves the entity whole.
    for (const auto& p : pools_) {
        if (p && p->locked() && p->contains(e)) {
            throw std::logic_error("World: destroy of an entity with " + std::string(p->component_name()) +
                                   " while a view iterates it; record it in World::commands() instead");
        }
    }
    for (const auto& p : pools_) {
        if (p) p->remove(e);
    }
    return entities_.destroy(e);
}

void World::flush() {
    // Commands may record more commands; run them all, in order. Swap out the batch so
    // recording during a command never invalidates what is being run.
    std::vector<std::function<void(World&)>> batch;
    while (!commands_.commands_.empty()) {
        batch.swap(commands_.commands_);
        for (auto& command : batch) command(*this);
        batch.clear();
    }
}

}  // namespace cave
