#include "cave/training/kitchen.hpp"

#include <algorithm>

namespace cave::training {

namespace {

void read_pan(const ConfigNode& n, OilPanSpec& pan) {
    n.expect_only({"surface",
                   "rim_centre",
                   "radius",
                   "depth",
                   "heat_capacity_j_per_k",
                   "start_c",
                   "autoignition_c",
                   "reignite_margin_c",
                   "stove_kw",
                   "flame_feedback_kw",
                   "loss_w_per_k",
                   "covered_loss_w_per_k",
                   "smother_s",
                   "reflash_s",
                   "flare_up_kw",
                   "flare_up_s",
                   "flare_up_radius_m",
                   "wet_chemical_cooling_kj_per_kg",
                   "wet_chemical_seal_kg_per_m2",
                   "seal_decay_per_s"});
    pan.surface = n.get<std::string>("surface");
    pan.rim_centre = n.get<vec3>("rim_centre");
    pan.radius = n.positive_or("radius", pan.radius);
    pan.depth = n.positive_or("depth", pan.depth);
    auto positive = [&](const char* key, double& value) {
        value = n.get_or(key, value);
        if (!(value > 0)) n[key].fail("expected a number > 0");
    };
    auto non_negative = [&](const char* key, double& value) {
        value = n.get_or(key, value);
        if (!(value >= 0)) n[key].fail("expected a number >= 0");
    };
    positive("heat_capacity_j_per_k", pan.heat_capacity_j_per_k);
    positive("start_c", pan.start_c);
    positive("autoignition_c", pan.autoignition_c);
    non_negative("reignite_margin_c", pan.reignite_margin_c);
    positive("boiling_c", pan.boiling_c);
    if (pan.boiling_c <= pan.autoignition_c + pan.reignite_margin_c) n["boiling_c"].fail("expected more than autoignition_c + reignite_margin_c");
    non_negative("stove_kw", pan.stove_kw);
    non_negative("flame_feedback_kw", pan.flame_feedback_kw);
    positive("loss_w_per_k", pan.loss_w_per_k);
    positive("covered_loss_w_per_k", pan.covered_loss_w_per_k);
    positive("smother_s", pan.smother_s);
    positive("reflash_s", pan.reflash_s);
    non_negative("flare_up_kw", pan.flare_up_kw);
    positive("flare_up_s", pan.flare_up_s);
    positive("flare_up_radius_m", pan.flare_up_radius_m);
    non_negative("splash_within_m", pan.splash_within_m);
    non_negative("wet_chemical_cooling_kj_per_kg", pan.wet_chemical_cooling_kj_per_kg);
    positive("wet_chemical_seal_kg_per_m2", pan.wet_chemical_seal_kg_per_m2);
    non_negative("seal_decay_per_s", pan.seal_decay_per_s);
}

}  // namespace

KitchenSpec read_kitchen(const ConfigNode& n, std::span<const BurnableSurface> burnables, std::span<const std::string> box_names) {
    n.expect_only({"pan", "stove", "isolator", "power_on", "blanket"});
    KitchenSpec k;
    k.stove = n.get<std::string>("stove");
    if (std::find(box_names.begin(), box_names.end(), k.stove) == box_names.end()) n["stove"].fail("no box named \"" + k.stove + "\" in /boxes");
    read_pan(n["pan"], k.pan);
    const auto surface = std::find_if(burnables.begin(), burnables.end(), [&](const BurnableSurface& b) { return b.name == k.pan.surface; });
    if (surface == burnables.end()) n["pan"]["surface"].fail("no burnable surface named \"" + k.pan.surface + "\" in /fire/surfaces");
    if (surface->fire_class != FireClass::F) n["pan"]["surface"].fail("the pan's oil must be a class \"F\" surface");
    k.pan_surface = static_cast<std::uint32_t>(surface - burnables.begin());
    k.isolator = n.get<vec3>("isolator");
    k.power_on = n.get_or("power_on", true);
    const ConfigNode b = n["blanket"];
    b.expect_only({"holder", "size_m", "particles", "mass_kg", "hold_distance_m"});
    k.blanket.holder = b.get<vec3>("holder");
    k.blanket.size_m = b.positive_or("size_m", k.blanket.size_m);
    k.blanket.particles = b.get_or<std::uint32_t>("particles", k.blanket.particles);
    if (k.blanket.particles < 4 || k.blanket.particles > 40) b["particles"].fail("expected 4 to 40 particles a side");
    k.blanket.mass_kg = b.positive_or("mass_kg", k.blanket.mass_kg);
    k.blanket.hold_distance_m = b.positive_or("hold_distance_m", k.blanket.hold_distance_m);
    return k;
}

std::vector<Collider> kitchen_colliders(const KitchenSpec& kitchen, std::span<const Aabb> solids, float floor_y) {
    // Glass-fibre cloth on a greasy hob and a pan's rim grips: where it lies it stays (the solver's
    // friction removes this share of the sliding each substep).
    constexpr float near_m = 3.0f, friction = 0.95f;
    std::vector<Collider> c;
    c.push_back({Collider::Kind::plane, vec3(0.0f, floor_y, 0.0f), vec3(0, 1, 0), 0.0f, friction});
    const vec3 rim = kitchen.pan.rim_centre;
    c.push_back({Collider::Kind::cylinder, rim - vec3(0.0f, kitchen.pan.depth, 0.0f), rim, kitchen.pan.radius, friction});
    for (const Aabb& box : solids) {
        const vec3 nearest = glm::clamp(rim, box.min, box.max);
        if (glm::length(nearest - rim) <= near_m) c.push_back({Collider::Kind::box, box.min, box.max, 0.0f, friction});
    }
    return c;
}

}  // namespace cave::training
