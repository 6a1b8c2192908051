#pragma once
// The scenario's building as the trainee walks through it: which floor is underfoot, what
// blocks the way (walls with their openings cut out, furniture, closed doors), doors that
// swing open. Bodies are upright cylinders; everything is axis-aligned boxes, so moving
// is exact and deterministic: each axis in turn, stopping at the first contact.
#include <optional>
#include <string>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/training/scenario.hpp"

namespace cave::training {

struct Box3 {
    vec3 min{0.0f}, max{0.0f};
    vec3 color{0.7f};
    float emissive = 0;
    std::string name;
};

class Building {
public:
    explicit Building(const Scenario& scenario);

    // The walkable height under `p` for feet at `y`: the highest floor at most `step`
    // above the feet (stairs and ramps are climbed, a floor above the head is not).
    std::optional<float> floor_height(vec2 p, float y, float step = 0.35f) const;
    // Moves a body of `radius` with its feet at `y` from `p` by `delta`; it slides along
    // what blocks it. Returns where it ends.
    vec2 move(vec2 p, float y, vec2 delta, float radius = 0.3f) const;
    bool blocked(vec2 p, float y, float radius = 0.3f) const;

    // Doors: opened by the trainee, swinging in `door_swing_s`.
    static constexpr float door_swing_s = 1.0f;
    std::size_t door_count() const { return doors_.size(); }
    const DoorSpec& door(std::size_t i) const { return doors_[i].spec; }
    float door_open(std::size_t i) const { return doors_[i].open; }  // 0 closed .. 1 open
    bool door_opening(std::size_t i) const { return doors_[i].opening; }
    // The closed door nearest `p` within `reach` of its middle and in front (along
    // `forward`); none if there is none. Locked doors count (the trainee can try).
    std::optional<std::size_t> door_in_reach(vec2 p, float y, vec2 forward, float reach = 1.3f) const;
    bool open_door(std::size_t i);  // false: locked or already open
    void step(float dt);
    // The door panel's bounds as it blocks the way now (closed until nearly open).
    Box3 door_bounds(std::size_t i) const { return door_box(doors_.at(i)); }
    bool solid(std::size_t box) const { return solid_.at(box); }
    // The door panel's world matrix (a unit cube scaled and placed).
    mat4 door_matrix(std::size_t i) const;

    // Static geometry for drawing and collision: walls with openings cut out, furniture.
    const std::vector<Box3>& boxes() const { return boxes_; }
    const std::vector<FloorArea>& floors() const { return floors_; }

private:
    struct Door {
        DoorSpec spec;
        float open = 0;
        bool opening = false;
    };
    Box3 door_box(const Door& d) const;  // the panel's bounds as it stands (closed until nearly open)

    std::vector<FloorArea> floors_;
    std::vector<Box3> boxes_;
    std::vector<bool> solid_;
    std::vector<Door> doors_;
};

}  // namespace cave::training
