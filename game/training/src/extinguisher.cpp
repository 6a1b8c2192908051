#include "cave/training/extinguisher.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cave/core/hash.hpp"

namespace cave::training {

namespace {
struct NamedSpec {
    const char* name;
    ExtinguisherSpec spec;
};
// agent, kg, s, muzzle m/s, drag 1/s, share of g, cone half angle deg, cooling, lifetime s, particles/s
const NamedSpec known_specs[] = {
    {"powder-6kg", {"powder", 6.0f, 12.0f, 12.0f, 2.0f, 0.35f, 7.0f, 1.0f, 1.6f, 500.0f}},
    // CO2 leaves as a fast, short cloud that hardly falls and cools little: fine on class B, poor on A.
    {"co2-5kg", {"co2", 5.0f, 15.0f, 9.0f, 3.0f, 0.1f, 12.0f, 0.3f, 1.6f, 500.0f}},
    // Jets: reach far, fall with all of g, cool a lot (foam also smothers liquids; modelled alike).
    {"water-9l", {"water", 9.0f, 60.0f, 11.0f, 0.6f, 1.0f, 3.0f, 2.5f, 1.6f, 500.0f}},
    {"foam-9l", {"foam", 9.0f, 60.0f, 11.0f, 0.6f, 1.0f, 3.0f, 2.5f, 1.6f, 500.0f}},
    // Class F: a potassium salt solution through a lance, a slow, soft spray that settles on
    // burning oil (it must not splash it) and turns its top into soap (oil_pan.hpp).
    {"wet-chemical-6l", {"wet_chemical", 6.0f, 30.0f, 8.0f, 1.5f, 0.5f, 10.0f, 2.0f, 1.6f, 400.0f}},
};
}  // namespace

ExtinguisherSpec extinguisher_spec(const std::string& name) {
    for (const NamedSpec& k : known_specs)
        if (name == k.name || (name == "powder" && k.spec.agent == "powder")) {
            ExtinguisherSpec spec = k.spec;
            spec.name = k.name;
            return spec;
        }
    std::string names;
    for (const NamedSpec& k : known_specs) names += (names.empty() ? "" : ", ") + std::string(k.name);
    throw std::invalid_argument("unknown extinguisher '" + name + "' (there are: " + names + ")");
}

float Extinguisher::discharge(bool lever, float dt) {
    discharging_ = lever && pin_pulled_ && !failed_ && remaining_kg_ > 0.0;
    if (!discharging_) return 0.0f;
    const double kg = std::min(remaining_kg_, static_cast<double>(spec_.capacity_kg / spec_.discharge_s * dt));
    remaining_kg_ -= kg;
    return static_cast<float>(kg);
}

AgentSpray::AgentSpray(const ExtinguisherSpec& spec, std::uint64_t seed)
    : spec_(spec), rng_(Pcg32::from_seed(seed)), particle_kg_(static_cast<double>(spec.capacity_kg / spec.discharge_s / spec.particles_per_s)) {}

void AgentSpray::emit(float kg, vec3 nozzle, vec3 direction) {
    pending_kg_ += static_cast<double>(kg);
    const vec3 d = glm::normalize(direction);
    // Two axes across the nozzle, for the cone.
    const vec3 helper = std::abs(d.y) < 0.9f ? vec3(0, 1, 0) : vec3(1, 0, 0);
    const vec3 a = glm::normalize(glm::cross(d, helper));
    const vec3 b = glm::cross(d, a);
    const float tan_cone = std::tan(glm::radians(spec_.cone_half_angle_deg));
    while (pending_kg_ >= particle_kg_) {
        pending_kg_ -= particle_kg_;
        // Uniform over the cone's disc, speeds within +-15 %.
        const float r = tan_cone * std::sqrt(rng_.uniform_float());
        const float phi = 6.2831853f * rng_.uniform_float();
        const vec3 dir = glm::normalize(d + a * (r * std::cos(phi)) + b * (r * std::sin(phi)));
        const float speed = spec_.muzzle_speed * (0.85f + 0.3f * rng_.uniform_float());
        position_.push_back(nozzle);
        velocity_.push_back(dir * speed);
        mass_.push_back(static_cast<float>(particle_kg_));
        age_.push_back(0.0f);
        floor_.push_back(-1e9f);
        account_.used += particle_kg_;
    }
}

void AgentSpray::enable_prediction(std::shared_ptr<const predict::TrajectoryModel> model, PredictionPolicy policy, float dt) {
    predictor_ = std::make_unique<ParticlePredictor>(std::move(model), policy, dt);
    track_.assign(position_.size(), ParticleTrack{});
    for (std::size_t i = 0; i < position_.size(); ++i) track_[i].track = ParticleTrack::simulated_to_the_end;  // already under way
}

void AgentSpray::move_particle(std::size_t to, std::size_t from) {
    position_[to] = position_[from];
    velocity_[to] = velocity_[from];
    mass_[to] = mass_[from];
    age_[to] = age_[from];
    floor_[to] = floor_[from];
}

void AgentSpray::keep_first(std::size_t n) {
    position_.resize(n);
    velocity_.resize(n);
    mass_.resize(n);
    age_.resize(n);
    floor_.resize(n);
}

void AgentSpray::count_hit(AgentHit hit, float kg) {
    switch (hit) {
        case AgentHit::base: account_.on_base += static_cast<double>(kg); break;
        case AgentHit::tip: account_.on_tips += static_cast<double>(kg); break;
        case AgentHit::fuel: account_.on_fuel += static_cast<double>(kg); break;
        case AgentHit::none: break;
    }
}

void AgentSpray::step(float dt, float kg, vec3 nozzle, vec3 direction, float floor_y, FireField& fire) {
    if (predictor_) {
        step_predicted(dt, kg, nozzle, direction, floor_y, fire);
        return;
    }
    const std::size_t before = position_.size();
    if (kg > 0.0f) emit(kg, nozzle, direction);
    for (std::size_t i = before; i < position_.size(); ++i) floor_[i] = floor_y;
    const vec3 gravity(0, -9.81f * spec_.gravity_scale, 0);
    const float keep = std::exp(-spec_.drag_per_s * dt);
    std::size_t out = 0;
    for (std::size_t i = 0; i < position_.size(); ++i) {
        velocity_[i] = velocity_[i] * keep + gravity * dt;
        position_[i] += velocity_[i] * dt;
        age_[i] += dt;
        const AgentHit hit = fire.apply_agent(position_[i], mass_[i], spec_.cooling_per_kg_m2);
        bool gone = hit != AgentHit::none || age_[i] > spec_.particle_lifetime_s || position_[i].y < floor_[i];
        count_hit(hit, mass_[i]);
        if (gone) continue;
        move_particle(out, i);
        ++out;
    }
    keep_first(out);
}

// step() with prediction on: the same physics for the simulated particles, the curve for
// the predicted ones (which, by the predictor's test, cannot reach the fire: not asked).
void AgentSpray::step_predicted(float dt, float kg, vec3 nozzle, vec3 direction, float floor_y, FireField& fire) {
    const std::size_t before = position_.size();
    if (kg > 0.0f) emit(kg, nozzle, direction);
    track_.resize(position_.size());
    for (std::size_t i = before; i < position_.size(); ++i) {
        floor_[i] = floor_y;
        track_[i] = ParticleTrack{};
        track_[i].start = position_[i];
    }
    const std::span<const Aabb> matters = fire.agent_reach();
    const vec3 gravity(0, -9.81f * spec_.gravity_scale, 0);
    const float keep = std::exp(-spec_.drag_per_s * dt);
    std::size_t out = 0;
    for (std::size_t i = 0; i < position_.size(); ++i) {
        ParticleTrack& track = track_[i];
        AgentHit hit = AgentHit::none;
        if (track.predicted()) {
            // On the curve (or, near the head, handed back to the simulation from the next step).
            predictor_->predicted_step(track, position_[i], velocity_[i], head_);
        } else {
            velocity_[i] = velocity_[i] * keep + gravity * dt;
            position_[i] += velocity_[i] * dt;
            hit = fire.apply_agent(position_[i], mass_[i], spec_.cooling_per_kg_m2);
            predictor_->after_simulated_step(track, position_[i], matters, head_);
        }
        age_[i] += dt;
        const bool gone = hit != AgentHit::none || age_[i] > spec_.particle_lifetime_s || position_[i].y < floor_[i];
        count_hit(hit, mass_[i]);
        if (gone) {
            predictor_->release(track);
            continue;
        }
        move_particle(out, i);
        track_[out] = track;
        ++out;
    }
    keep_first(out);
    track_.resize(out);
}

std::uint64_t AgentSpray::state_hash() const {
    StateHasher h;
    h.span(std::span<const vec3>(position_)).span(std::span<const vec3>(velocity_)).value(account_.used).value(account_.on_base);
    if (predictor_) hash_counts(h, predictor_->counts());  // what was predicted, even once every particle has gone
    return h.digest();
}

}  // namespace cave::training
