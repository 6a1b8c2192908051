#include "cave/training/flare_droplets.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/hash.hpp"

namespace cave::training {

namespace {

Aabb bounds_of(const Collider& c) {
    Aabb b;
    switch (c.kind) {
        case Collider::Kind::box: b.add(c.a), b.add(c.b); break;
        case Collider::Kind::sphere: b.add(c.a - vec3(c.radius)), b.add(c.a + vec3(c.radius)); break;
        case Collider::Kind::capsule:
        case Collider::Kind::cylinder:
            b.add(c.a - vec3(c.radius)), b.add(c.a + vec3(c.radius));
            b.add(c.b - vec3(c.radius)), b.add(c.b + vec3(c.radius));
            break;
        case Collider::Kind::plane: break;
    }
    return b;
}

}  // namespace

FlareDroplets::FlareDroplets(predict::BallisticEffect physics, std::vector<Collider> solids) : physics_(physics) {
    for (Collider& c : solids)
        if (c.kind != Collider::Kind::plane) {
            solid_bounds_.push_back(bounds_of(c));
            solids_.push_back(c);
        }
}

float FlareDroplets::lifetime_s() const { return physics_.dt * static_cast<float>(physics_.samples); }

void FlareDroplets::burst(vec3 origin, const FlareBurst& burst, Pcg32& rng) {
    if (position_.empty()) {
        origin_ = origin;
        relative_bounds_.clear();  // what the predictor tests, in the droplets' own frame
        for (const Aabb& b : solid_bounds_) relative_bounds_.push_back({b.min - origin_, b.max - origin_});
    }
    const vec3 from = origin - origin_;
    const float cos_max = std::cos(glm::radians(burst.cone_half_angle_deg));
    for (std::size_t i = 0; i < burst.droplets; ++i) {
        // Uniform over the cone's cap of the sphere, about +y.
        const float c = 1.0f - (1.0f - cos_max) * rng.uniform_float(), s = std::sqrt(std::max(0.0f, 1.0f - c * c));
        const float phi = 6.2831853f * rng.uniform_float();
        const float speed = burst.speed_lo + (burst.speed_hi - burst.speed_lo) * rng.uniform_float();
        position_.push_back(from);
        velocity_.push_back(vec3(s * std::cos(phi), c, s * std::sin(phi)) * speed);
        age_.push_back(0.0f);
        if (predictor_) {
            ParticleTrack t;
            t.start = from;
            // A burst away from the first one is not on the model's floor: simulated.
            if (glm::length(from) > 1e-4f) t.track = ParticleTrack::simulated_to_the_end;
            track_.push_back(t);
        }
    }
}

void FlareDroplets::collide(vec3& p, vec3& v) const {
    for (const Collider& c : solids_) {
        const vec3 world = origin_ + p, out = push_out(c, world, 0.003f);
        if (out == world) continue;
        // A bounce as on the floor: the normal speed reversed and kept at the restitution,
        // the tangential one at the friction.
        const vec3 n = glm::normalize(out - world);
        const float vn = glm::dot(v, n);
        if (vn < 0.0f) v = (v - vn * n) * physics_.friction - vn * physics_.restitution * n;
        p = out - origin_;
    }
}

void FlareDroplets::step() {
    const float keep = std::exp(-physics_.drag_per_s * physics_.dt), life = lifetime_s();
    const vec3 head = head_ - origin_;  // the predictor works in the droplets' frame, as the tracks do
    std::size_t out = 0;
    for (std::size_t i = 0; i < position_.size(); ++i) {
        if (predictor_ && track_[i].predicted()) {
            predictor_->predicted_step(track_[i], position_[i], velocity_[i], head);
            // At a bounce the curve may dip a little under the floor, which is known.
            position_[i].y = std::max(position_[i].y, -physics_.floor_below);
        } else {
            predict::advance_particle(physics_, keep, position_[i], velocity_[i]);
            collide(position_[i], velocity_[i]);
            if (predictor_) predictor_->after_simulated_step(track_[i], position_[i], relative_bounds_, head);
        }
        age_[i] += physics_.dt;
        if (age_[i] >= life - 1e-6f) {
            if (predictor_) predictor_->release(track_[i]);
            continue;
        }
        position_[out] = position_[i];
        velocity_[out] = velocity_[i];
        age_[out] = age_[i];
        if (predictor_) track_[out] = track_[i];
        ++out;
    }
    position_.resize(out);
    velocity_.resize(out);
    age_.resize(out);
    if (predictor_) track_.resize(out);
}

void FlareDroplets::enable_prediction(std::shared_ptr<const predict::TrajectoryModel> model, PredictionPolicy policy) {
    predictor_ = std::make_unique<ParticlePredictor>(std::move(model), policy, physics_.dt);
    track_.assign(position_.size(), ParticleTrack{});
    for (ParticleTrack& t : track_) t.track = ParticleTrack::simulated_to_the_end;  // already under way
}

std::uint64_t FlareDroplets::state_hash() const {
    StateHasher h;
    h.value(origin_).span(std::span<const vec3>(position_)).span(std::span<const vec3>(velocity_));
    if (predictor_) hash_counts(h, predictor_->counts());
    return h.digest();
}

}  // namespace cave::training
