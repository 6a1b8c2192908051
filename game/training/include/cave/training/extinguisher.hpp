#pragma once
// The hand-held extinguisher: its agent, charge and discharge, the safety pin and lever,
// and the spray it throws -- agent particles leaving the nozzle in a cone, falling under
// gravity against air drag, and giving their agent to the fire field where they meet it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/core/rng.hpp"
#include "cave/training/fire_field.hpp"
#include "cave/training/particle_prediction.hpp"

namespace cave::training {

struct ExtinguisherSpec {
    std::string agent = "powder";  // ABC dry powder
    float capacity_kg = 6.0f;  // a 6 kg powder extinguisher ...
    float discharge_s = 12.0f;  // ... empties in about 12 s (EN 3: at least 9 s)
    float muzzle_speed = 12.0f;  // m/s at the nozzle
    float drag_per_s = 2.0f;  // linear air drag on the powder cloud (range ~ speed / drag)
    // Fine powder rides the air jet and settles slowly: the cloud falls with a fraction of g
    // (CO2 hardly falls, a water jet with all of it).
    float gravity_scale = 0.35f;
    float cone_half_angle_deg = 7.0f;
    // Heat a kg/m^2 of agent takes. ABC powder on solids also melts into a crust over the
    // embers; counted here as cooling (water cools far more).
    float cooling_per_kg_m2 = 1.0f;
    float particle_lifetime_s = 1.6f;
    float particles_per_s = 500.0f;
    std::string name;  // the catalogue's ("powder-6kg"); empty for one made by hand
};
// The defaults above, and the others by name: "powder-6kg", "co2-5kg", "water-9l", "foam-9l",
// "wet-chemical-6l" (class F).
ExtinguisherSpec extinguisher_spec(const std::string& name);  // throws std::invalid_argument

// Where the agent went, in kg.
struct AgentAccount {
    double used = 0;  // left the nozzle
    double on_base = 0;  // reached the base of the flames
    double on_tips = 0;  // passed through the flame tips
    double on_fuel = 0;  // on fuel that was not burning (cooling embers, or nothing)
    double wasted() const { return used - on_base - on_tips - on_fuel; }
};

class AgentSpray {
public:
    AgentSpray(const ExtinguisherSpec& spec, std::uint64_t seed);
    // Emits `kg` of agent this step from `nozzle` along `direction`, then moves every
    // particle by `dt` and hands those that meet the fire to it. `floor_y`: particles
    // below it have landed (wasted, unless on fuel).
    void step(float dt, float kg, vec3 nozzle, vec3 direction, float floor_y, FireField& fire);
    const AgentAccount& account() const { return account_; }
    std::size_t size() const { return position_.size(); }
    std::span<const vec3> positions() const { return position_; }
    std::span<const float> ages() const { return age_; }
    std::uint64_t state_hash() const;

    // Physics prediction (particle_prediction.hpp): particles whose rest cannot reach the
    // fire's surfaces nor come near the head follow the model's curve after their first
    // samples. The model must be this spray's physics at `dt` (stream_effect matches
    // water-9l and foam-9l at 10 ms).
    void enable_prediction(std::shared_ptr<const predict::TrajectoryModel> model, PredictionPolicy policy, float dt);
    const ParticlePredictor* predictor() const { return predictor_.get(); }
    void set_head(vec3 head) { head_ = head; }

private:
    void emit(float kg, vec3 nozzle, vec3 direction);
    void step_predicted(float dt, float kg, vec3 nozzle, vec3 direction, float floor_y, FireField& fire);
    void move_particle(std::size_t to, std::size_t from);  // the per-particle arrays (not the tracks)
    void keep_first(std::size_t n);
    void count_hit(AgentHit hit, float kg);
    ExtinguisherSpec spec_;
    Pcg32 rng_;
    double particle_kg_;
    double pending_kg_ = 0;  // emitted agent not yet a whole particle
    std::vector<vec3> position_, velocity_;
    std::vector<float> mass_, age_, floor_;
    AgentAccount account_;
    std::unique_ptr<ParticlePredictor> predictor_;
    std::vector<ParticleTrack> track_;  // per particle, while prediction is on
    vec3 head_{0.0f};
};

// The extinguisher's state: what the lever does depends on the pin, the charge and a
// fault the instructor may set.
class Extinguisher {
public:
    explicit Extinguisher(ExtinguisherSpec spec) : spec_(std::move(spec)), remaining_kg_(spec_.capacity_kg) {}
    const ExtinguisherSpec& spec() const { return spec_; }
    void pull_pin() { pin_pulled_ = true; }
    bool pin_pulled() const { return pin_pulled_; }
    void set_failed(bool failed) { failed_ = failed; }
    bool failed() const { return failed_; }
    double remaining_kg() const { return remaining_kg_; }
    // The agent leaving the nozzle this step while the lever is squeezed (0 with the pin
    // in -- the lever is locked -- when failed or empty).
    float discharge(bool lever, float dt);
    bool discharging() const { return discharging_; }

private:
    ExtinguisherSpec spec_;
    double remaining_kg_;
    bool pin_pulled_ = false, failed_ = false, discharging_ = false;
};

}  // namespace cave::training
