#include "cave/training/pass_detector.hpp"

#include <algorithm>
#include <cmath>

namespace cave::training {

void PassDetector::update(const PassFrame& f, double dt) {
    if (!f.holding) return;
    PassResult& r = result_;
    if (f.pin_pulled && !r.pull) r.pull = f.time;
    if (f.lever && !f.pin_pulled && !r.squeezed_before_pull) r.squeezed_before_pull = f.time;

    const bool on_base = f.aim.kind == AgentHit::base;
    if (r.pull && !r.aim) {
        if (on_base) {
            if (!base_since_) base_since_ = f.time;
            if (f.time - *base_since_ >= settings_.aim_hold_s - 1e-9) r.aim = *base_since_;
        } else {
            base_since_.reset();
        }
    }
    if (f.discharging && !r.squeeze) r.squeeze = f.time;
    if (f.discharging) {
        r.discharge_s += dt;
        if (on_base) r.aim_on_base_s += dt;
    }

    // Where the aim crosses the vertical plane through the fire's centre, across the view.
    lateral_.reset();
    if (f.fire.empty()) return;
    // Across the fire as it was when the agent first came: the burning cells' bounds
    // shrink as they are knocked down, which must not look like a sweep.
    if (f.discharging && !reference_) reference_ = f.fire.centre();
    const vec3 c = reference_ ? *reference_ : f.fire.centre();
    vec3 to_fire(c.x - f.nozzle.x, 0.0f, c.z - f.nozzle.z);
    const float distance = glm::length(to_fire);
    if (distance < 0.1f) return;
    to_fire /= distance;
    if (f.discharging) {
        r.standoff_sum += static_cast<double>(distance) * dt;
        r.standoff_s += dt;
    }
    const float along = glm::dot(f.aim_direction, to_fire);
    if (along < 0.2f) return;  // aiming away from the fire
    const vec3 q = f.nozzle + f.aim_direction * (distance / along);
    if (q.y - f.fire.min.y > settings_.low_aim_band_m) return;  // over the flames
    const vec3 side(-to_fire.z, 0.0f, to_fire.x);
    const float x = glm::dot(q - c, side);
    lateral_ = x;
    if (!f.discharging || r.sweep) return;
    const float width = std::max(f.fire.max.x - f.fire.min.x, f.fire.max.z - f.fire.min.z);
    const float amplitude = std::max(settings_.sweep_amplitude_m, settings_.sweep_fraction * width);
    if (!extreme_set_) {  // where the sweep starts
        extreme_ = x;
        extreme_set_ = true;
        return;
    }
    if (direction_ == 0) {  // the first swing sets the direction
        if (std::abs(x - extreme_) >= amplitude) direction_ = x > extreme_ ? 1 : -1, extreme_ = x;
        return;
    }
    // Follow the swing to its extreme; coming back `amplitude` from it is a reversal.
    if ((direction_ > 0 && x > extreme_) || (direction_ < 0 && x < extreme_)) {
        extreme_ = x;
    } else if (std::abs(x - extreme_) >= amplitude) {
        ++reversals_;
        direction_ = -direction_;
        extreme_ = x;
        if (reversals_ >= 2) r.sweep = f.time;
    }
}

}  // namespace cave::training
