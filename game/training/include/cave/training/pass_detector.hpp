#pragma once
// PASS, the extinguisher drill: Pull the pin, Aim at the base of the fire, Squeeze the
// lever, Sweep side to side. Each step is detected from what the devices said (the pin
// switch, the lever, the aim ray), with the session time it happened:
//  - pull: the pin came out;
//  - aim: after the pull, the aim ray stayed on the flames' base for `aim_hold_s`
//    (the time is when that began);
//  - squeeze: agent first left the nozzle (lever squeezed with the pin out). Squeezing the
//    locked lever with the pin in is the classic mistake: it is flagged, with its time;
//  - sweep: while discharging and aiming low (not over the flames), the aim crossed the
//    fire from side to side and back -- two reversals, each at least `sweep_amplitude_m`
//    (or `sweep_fraction` of the fire's width) from the last. The time is the second one.
// Besides, the stand-off (the nozzle's distance to the fire while discharging).
#include <optional>

#include "cave/core/math.hpp"
#include "cave/training/fire_field.hpp"

namespace cave::training {

struct PassSettings {
    double aim_hold_s = 0.3;
    float sweep_amplitude_m = 0.3f;
    float sweep_fraction = 0.3f;
    float low_aim_band_m = 0.5f;  // above the fire's base by more than this: aiming over it
};

struct PassFrame {
    double time = 0;  // session seconds at the end of the step
    bool holding = false;  // the trainee has the extinguisher
    bool pin_pulled = false;
    bool lever = false;  // squeezed (whether or not agent comes)
    bool discharging = false;  // agent is leaving the nozzle
    vec3 nozzle{0.0f};
    vec3 aim_direction{0, 0, -1};
    FireField::RayHit aim;  // what the aim ray meets
    Aabb fire;  // burning cells' bounds (empty: nothing burns)
};

struct PassResult {
    std::optional<double> pull, aim, squeeze, sweep;
    std::optional<double> squeezed_before_pull;  // the first squeeze of the locked lever
    bool in_order() const { return pull && aim && squeeze && sweep && *pull <= *aim && *aim <= *squeeze && *squeeze <= *sweep; }
    int steps_done() const { return int(bool(pull)) + int(bool(aim)) + int(bool(squeeze)) + int(bool(sweep)); }
    double discharge_s = 0;  // time the agent flowed
    double standoff_sum = 0;  // metres * seconds while discharging at a fire
    double standoff_s = 0;
    double aim_on_base_s = 0;  // while discharging
    std::optional<double> mean_standoff_m() const { return standoff_s > 0 ? std::optional<double>(standoff_sum / standoff_s) : std::nullopt; }
};

class PassDetector {
public:
    explicit PassDetector(PassSettings settings = {}) : settings_(settings) {}
    void update(const PassFrame& frame, double dt);
    const PassResult& result() const { return result_; }
    // The last lateral aim coordinate across the fire, metres (for plots); none when not aiming low at a fire.
    std::optional<float> lateral() const { return lateral_; }

private:
    PassSettings settings_;
    PassResult result_;
    std::optional<double> base_since_;
    // Sweep tracking.
    std::optional<float> lateral_;
    std::optional<vec3> reference_;
    float extreme_ = 0;
    int direction_ = 0;  // +1 moving right, -1 left, 0 unknown
    int reversals_ = 0;
    bool extreme_set_ = false;
};

}  // namespace cave::training
