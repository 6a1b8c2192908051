#pragma once
// Entities are an index into slot arrays plus a generation that changes every time the
// slot is freed, so a handle to a destroyed entity is detected, never silently aliased to
// whatever reuses its slot. A slot whose generation would wrap is retired for good.
#include <cstdint>
#include <functional>
#include <vector>

namespace cave {

struct Entity {
    static constexpr std::uint32_t invalid_index = 0xFFFFFFFFu;
    std::uint32_t index = invalid_index;
    std::uint32_t generation = 0;

    constexpr bool is_null() const { return index == invalid_index; }
    friend constexpr bool operator==(Entity a, Entity b) = default;
};

inline constexpr Entity null_entity{};

class EntityRegistry {
public:
    Entity create();
    // Frees the slot; returns false (and does nothing) for a dead or stale handle.
    bool destroy(Entity e);
    bool alive(Entity e) const { return e.index < slots_.size() && slots_[e.index].alive && slots_[e.index].generation == e.generation; }
    std::size_t alive_count() const { return alive_count_; }
    std::size_t slot_count() const { return slots_.size(); }
    // The live handle for a slot index, or null_entity.
    Entity at(std::uint32_t index) const;

    // Test hook: pretend a slot has been recycled `generation` times (to test retirement).
    void force_generation_for_testing(std::uint32_t index, std::uint32_t generation);

private:
    struct Slot {
        std::uint32_t generation = 0;
        bool alive = false;
    };
    std::vector<Slot> slots_;
    std::vector<std::uint32_t> free_;
    std::size_t alive_count_ = 0;
};

}  // namespace cave

template <>
struct std::hash<cave::Entity> {
    std::size_t operator()(cave::Entity e) const noexcept { return std::hash<std::uint64_t>{}((std::uint64_t{e.generation} << 32) | e.index); }
};
