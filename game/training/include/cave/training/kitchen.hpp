#pragma once
// The kitchen scenario's parts (docs/fire.md, "The kitchen"): the pan of oil burning on the
// stove, the stove's power switch (its isolator on the wall), and the fire blanket in its
// holder; read from a scenario's "kitchen" section.
#include <span>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/physics/pbd.hpp"
#include "cave/training/fire_blanket.hpp"
#include "cave/training/fire_field.hpp"
#include "cave/training/oil_pan.hpp"

namespace cave::training {

struct KitchenSpec {
    OilPanSpec pan;
    std::uint32_t pan_surface = 0;  // the oil's burnable surface, by index
    std::string stove;  // the box the pan stands on (the scenario's boxes)
    vec3 isolator{0.0f};  // the stove's power switch, world
    float isolator_reach_m = 1.1f;
    bool power_on = true;  // at the start
    FireBlanketSpec blanket;
};

// The "kitchen" section; `burnables` and `box_names` are the scenario's, for the names it
// gives. Throws ConfigError naming the file and field.
KitchenSpec read_kitchen(const ConfigNode& n, std::span<const BurnableSurface> burnables, std::span<const std::string> box_names);

// What the blanket drapes over: the floor under the pan, the pan, and every solid box and
// wall within 3 m of it (boxes as they are, walls as their slabs: `solids`).
std::vector<Collider> kitchen_colliders(const KitchenSpec& kitchen, std::span<const Aabb> solids, float floor_y);

}  // namespace cave::training
