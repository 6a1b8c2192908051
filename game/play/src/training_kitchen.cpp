// The kitchen's parts of the training game (docs/fire.md, "The kitchen"): the stove's
// switch, the fire blanket taken, laid and lifted, the pan of oil's heat balance, and what
// they do to the fire field, the smoke model and the trainee.
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cave/play/training_game.hpp"
#include "cave/training/predicted_effects.hpp"

namespace cave {

namespace {
constexpr float switch_reach_m = 1.3f;  // as far as a door or an extinguisher
constexpr double fireball_rise_m = 0.6;  // its centre above the pan
constexpr double fireball_gas_c = 600;  // inside it
constexpr double fireball_radiant_fraction = 0.35;
constexpr double pi = 3.14159265358979;

bool in_front(vec2 from, vec2 forward, vec2 at) {
    const vec2 d = at - from;
    const float len = glm::length(d);
    return len < 1e-3f || glm::dot(d / len, forward) > 0.3f;
}
}  // namespace

void TrainingGame::reset_kitchen() {
    oil_.reset();
    blanket_.reset();
    kitchen_log_ = {};
    stand_taken_.reset();
    pan_agent_kg_ = 0;
    if (!scenario_.kitchen) return;
    const training::KitchenSpec& k = *scenario_.kitchen;
    oil_.emplace(k.pan);
    power_on_ = k.power_on;
    // What the blanket drapes over: the solid boxes and walls near the pan, standing on the
    // stove's floor.
    std::vector<Aabb> solids;
    float floor_y = 0;
    for (std::size_t b = 0; b < building_.boxes().size(); ++b) {
        const training::Box3& box = building_.boxes()[b];
        if (box.name == k.stove) floor_y = box.min.y;
        if (building_.solid(b)) solids.push_back({box.min, box.max});
    }
    blanket_ = std::make_unique<training::FireBlanket>(k.blanket, training::kitchen_colliders(k, solids, floor_y));
    // Flare droplets bounce off the same solids (not the pan they leave, nor the floor:
    // their physics has it).
    kitchen_solids_.clear();
    for (const Collider& c : training::kitchen_colliders(k, solids, floor_y))
        if (c.kind == Collider::Kind::box) kitchen_solids_.push_back(c);
    kitchen_floor_y_ = floor_y;
    smoke_->set_oxygen_access(k.pan_surface, oil_->oxygen_access());
}

bool TrainingGame::interact_kitchen() {
    if (!oil_) return false;
    using State = training::FireBlanket::State;
    const training::KitchenSpec& k = *scenario_.kitchen;
    if (blanket_->state() == State::held) {
        blanket_->release();
        const double cover = blanket_->cover(k.pan.rim_centre, k.pan.radius);
        if (!kitchen_log_.blanket_laid_s) kitchen_log_.cover_when_laid = cover;
        kitchen_log_.blanket_laid_s = time_;
        char what[64];
        std::snprintf(what, sizeof what, "%.0f %% of the pan's rim covered", 100 * cover);
        event("blanket_laid", what);
        return true;
    }
    const vec2 here(position_.x, position_.z), isolator(k.isolator.x, k.isolator.z);
    if (glm::length(isolator - here) <= switch_reach_m && in_front(here, forward(), isolator)) {
        power_on_ = !power_on_;
        if (!power_on_ && !kitchen_log_.power_off_s) kitchen_log_.power_off_s = time_;
        event(power_on_ ? "power_on" : "power_off", "the stove");
        return true;
    }
    if (!holding_ && blanket_->in_reach(nozzle_)) {
        const bool from_holder = blanket_->state() == State::stowed;
        if (!from_holder && oil_->sealed() && !oil_->safe()) kitchen_log_.lifted_hot = true;
        blanket_->take(nozzle_, aim_direction_);
        if (from_holder) kitchen_log_.blanket_taken_s = time_;
        event(from_holder ? "blanket_taken" : "blanket_lifted", from_holder ? "from its holder" : "");
        return true;
    }
    return false;
}

void TrainingGame::step_kitchen(double dt) {
    const training::KitchenSpec& k = *scenario_.kitchen;
    blanket_->step(static_cast<float>(dt), nozzle_, aim_direction_);
    // The agent that reached the oil this step, by what is in the hand.
    const double on_pan = fire_.agent_on_surface(k.pan_surface);
    const double agent_kg = on_pan - pan_agent_kg_;
    pan_agent_kg_ = on_pan;
    if (agent_kg > 0 && !kitchen_log_.first_agent_s) kitchen_log_.first_agent_s = time_;
    const std::string& agent = extinguisher_.spec().agent;
    training::OilInputs in;
    in.power_on = power_on_;
    in.blanket_cover = blanket_->cover(k.pan.rim_centre, k.pan.radius);
    in.water_kg = holding_ && (agent == "water" || agent == "foam") ? agent_kg : 0.0;  // both water-based
    in.wet_chemical_kg = holding_ && agent == "wet_chemical" ? agent_kg : 0.0;
    in.burning = fire_.surface_burning(k.pan_surface);
    if (in.wet_chemical_kg > 0) {
        // Used right, wet chemical is laid on gently from the stand-off; from nearer, its jet
        // throws the burning oil about instead of settling on it.
        const vec3 rim = k.pan.rim_centre;
        const double d = glm::length(vec2(nozzle_.x - rim.x, nozzle_.z - rim.z));
        if (d < k.pan.splash_within_m) {
            if (!kitchen_log_.splash_s) {
                kitchen_log_.splash_s = time_;
                char what[96];
                std::snprintf(what, sizeof what, "wet chemical from %.1f m: too close, the burning oil splashes", d);
                event("splash", what);
                fire_.ignite_within(rim + vec3(0.0f, 0.3f, 0.0f), 0.5f);
            }
            in.wet_chemical_kg = 0;  // thrown about, not laid on
        }
    }
    const bool was_sealed = oil_->sealed();
    const training::OilEvent happened = oil_->step(dt, in);
    if (oil_->sealed() && !was_sealed && !kitchen_log_.covered_s) kitchen_log_.covered_s = time_;
    char what[96];
    switch (happened) {
        case training::OilEvent::none: break;
        case training::OilEvent::smothered:
            fire_.knock_down_surface(k.pan_surface);
            if (!kitchen_log_.smothered_s) kitchen_log_.smothered_s = time_;
            std::snprintf(what, sizeof what, "%s: the oil at %.0f C",
                          oil_->seal() >= training::OilPan::sealed_cover ? "under the soap layer" : "under the blanket", oil_->temperature_c());
            event("smothered", what);
            break;
        case training::OilEvent::rekindled:
        case training::OilEvent::reignited:
            fire_.ignite_surface(k.pan_surface);
            ++kitchen_log_.rekindles;
            std::snprintf(what, sizeof what,
                          happened == training::OilEvent::reignited ? "the oil reached %.0f C under the cover: the stove is still on"
                          : kitchen_log_.lifted_hot                 ? "the blanket came off with the oil at %.0f C: too soon"
                                                                    : "the oil at %.0f C, above its autoignition temperature, lit again",
                          oil_->temperature_c());
            event("rekindle", what);
            break;
        case training::OilEvent::flare_up:
            // The water sinks, boils at once and throws the burning oil up: a fireball that
            // lights what is around the stove.
            kitchen_log_.flare_up_s = time_;
            fire_.ignite_surface(k.pan_surface);
            fire_.ignite_within(k.pan.rim_centre + vec3(0.0f, static_cast<float>(fireball_rise_m), 0.0f),
                                static_cast<float>(k.pan.flare_up_radius_m));
            std::snprintf(what, sizeof what, "%s on burning oil at %.0f C", agent.c_str(), oil_->temperature_c());
            event("flare_up", what);
            throw_flare_droplets();
            break;
    }
    smoke_->set_oxygen_access(k.pan_surface, oil_->oxygen_access());
    smoke_->set_extra_hrr_kw(k.pan_surface, fireball_kw());
}

void TrainingGame::throw_flare_droplets() {
    const training::KitchenSpec& k = *scenario_.kitchen;
    training::PredictedEffect effect = training::flare_effect();
    const bool fits = std::abs(k.pan.rim_centre.y - kitchen_floor_y_ - effect.physics.floor_below) < 0.01f;
    if (!flare_) {
        // The effect's floor is where this kitchen's is (the model is trained for a rim
        // 0.97 m up); a pan elsewhere throws droplets on the simulation alone.
        effect.physics.floor_below = k.pan.rim_centre.y - kitchen_floor_y_;
        flare_.emplace(effect.physics, kitchen_solids_);
        if (auto model = prediction_model("flare"); model && fits) flare_->enable_prediction(std::move(model), scenario_.predicted->policy);
    }
    flare_->burst(k.pan.rim_centre, training::FlareBurst{}, flare_rng_);
}

double TrainingGame::fireball_kw() const {
    if (!oil_ || !kitchen_log_.flare_up_s) return 0;
    return oil_->fireball_kw(time_ - *kitchen_log_.flare_up_s);
}

void TrainingGame::fireball_at(vec3 head, double& radiant_kw_m2, double& temp_c) const {
    const double q = fireball_kw();
    if (q <= 0) return;
    // A point source at the fireball's centre (its radiant share over the sphere through
    // the head), and its hot gas for a head inside it.
    const glm::dvec3 centre = glm::dvec3(scenario_.kitchen->pan.rim_centre) + glm::dvec3(0, fireball_rise_m, 0);
    const double r = std::max(0.3, glm::length(glm::dvec3(head) - centre));
    radiant_kw_m2 += fireball_radiant_fraction * q / (4 * pi * r * r);
    if (r < oil_->spec().flare_up_radius_m) temp_c = std::max(temp_c, fireball_gas_c);
}

bool TrainingGame::fire_out() const { return fire_.out() && (!oil_ || oil_->safe()); }

}  // namespace cave
