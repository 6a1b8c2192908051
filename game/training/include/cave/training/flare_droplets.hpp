#pragma once
// The burning oil a flare-up throws out of the pan (docs/fire.md, "The kitchen"; the
// prediction paper's "explosion"): droplets leaving the oil's surface upwards in a wide
// cone, falling against air drag, bouncing off the kitchen floor and off the solids near
// the stove, burning out after `lifetime`. Their physics is the flare effect's
// (predicted_effects.hpp), integrated relative to the burst's origin exactly as the
// prediction's training integrates it; with prediction on, droplets whose rest cannot meet
// a solid nor come near the head follow the trained model's curve (particle_prediction.hpp).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/core/rng.hpp"
#include "cave/physics/pbd.hpp"
#include "cave/physics_predict/ballistic.hpp"
#include "cave/training/particle_prediction.hpp"

namespace cave::training {

struct FlareBurst {
    std::size_t droplets = 300;
    float speed_lo = 2.0f, speed_hi = 6.0f;  // m/s (predict-check's test events)
    float cone_half_angle_deg = 55.0f;  // about straight up
};

class FlareDroplets {
public:
    // `physics`: the flare effect's; its floor lies `floor_below` under the burst's origin.
    // `solids`: what droplets bounce off besides the floor (boxes; planes are ignored).
    FlareDroplets(predict::BallisticEffect physics, std::vector<Collider> solids);

    // Throws `burst.droplets` droplets out of `origin` (the pan's oil). A second burst
    // while droplets fly adds to them from the same origin.
    void burst(vec3 origin, const FlareBurst& burst, Pcg32& rng);
    void step();  // one of the effect's steps (physics.dt)

    std::size_t size() const { return position_.size(); }
    vec3 position(std::size_t i) const { return origin_ + position_[i]; }
    std::span<const float> ages() const { return age_; }
    float lifetime_s() const;
    std::uint64_t state_hash() const;

    void enable_prediction(std::shared_ptr<const predict::TrajectoryModel> model, PredictionPolicy policy);
    const ParticlePredictor* predictor() const { return predictor_.get(); }
    void set_head(vec3 head) { head_ = head; }

private:
    void collide(vec3& p, vec3& v) const;  // relative to the origin
    predict::BallisticEffect physics_;
    std::vector<Collider> solids_;
    std::vector<Aabb> solid_bounds_, relative_bounds_;  // in the world; less the origin, for the predictor
    vec3 origin_{0.0f};
    std::vector<vec3> position_, velocity_;  // relative to origin_
    std::vector<float> age_;
    std::unique_ptr<ParticlePredictor> predictor_;
    std::vector<ParticleTrack> track_;
    vec3 head_{0.0f};
};

}  // namespace cave::training
