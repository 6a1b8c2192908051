#pragma once
// Aiming at IR emitters: the Wii remote's IR camera sees up to four infrared emitters
// fixed in the CAVE; from where they appear the remote's orientation follows, and with it
// the extinguisher's aim ray in CAVE coordinates.
//
// Frames. The remote's body frame: x to the right, y forward (out of the IR camera), z up
// (out of the button face) -- the accelerometer's axes, which read the "up" vector, so a
// remote lying face up reads (0, 0, +1) g. The CAVE frame: y up, the centre wall at -z.
// Pixels: u grows to the right of the camera's view and v downward (image convention),
// principal point at the sensor centre; both calibrate-able.
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/hal/sample.hpp"

namespace cave::wiimote {

struct IrCamera {
    float width = 1024, height = 768;
    float hfov_deg = 42.0f;  // horizontal field of view
    float cx = 511.5f, cy = 383.5f;
    float focal() const;  // pixels
    // The pixel where a direction in the body frame lands; nullopt behind or outside the sensor.
    std::optional<vec2> project(vec3 direction_body) const;
    vec3 unproject(vec2 pixel) const;  // a unit direction in the body frame
};

struct AimConfig {
    std::vector<vec3> emitters;  // metres, CAVE frame
    vec3 remote_position{0.2f, 1.2f, 0.0f};  // where the extinguisher is held (the ray's origin)
    IrCamera camera;
    float gravity_weight = 0.05f;  // the accelerometer's say against the dots'
    float max_dot_error_deg = 4.0f;  // a dot farther than this from its emitter: a wrong match
};

struct AimEstimate {
    bool valid = false;
    quat body_to_cave{1, 0, 0, 0};  // the remote's orientation
    vec3 origin{0.0f};
    vec3 direction{0, 0, -1};  // unit, CAVE frame: the body's +y
    int dots_used = 0;
    float rms_error_deg = 0;  // how well the dots fit their emitters
    // The orientation as an engine pose: local -z along the aim, local +y the button face.
    quat pose_orientation() const;
};

// Rotation `r` maximising sum of w_i * dot(target_i, r * source_i) (Horn 1987, unit
// quaternions): the least-squares answer to Wahba's problem. Needs two non-parallel pairs.
quat solve_rotation(std::span<const vec3> source, std::span<const vec3> target, std::span<const float> weights);

// The least rotation that turns unit vector `from` onto `to` (identity when parallel).
quat shortest_arc(vec3 from, vec3 to);

class AimSolver {
public:
    explicit AimSolver(AimConfig config);
    const AimConfig& config() const { return config_; }
    // Dots in camera pixels (any slots, in any order), the accelerometer in g (body frame)
    // when known. Uses the previous estimate to keep the roll when a single dot is left and
    // to pick the match between dots and emitters. An invalid estimate when no dot is seen
    // or no match fits; the caller holds the last good one.
    AimEstimate solve(std::span<const IrDot> dots, std::optional<vec3> accel_g);
    const AimEstimate& last() const { return last_; }
    void reset() { last_ = {}; }

private:
    AimEstimate finish(quat r, std::span<const vec3> bodies, std::span<const int> match);  // and keeps it as last()
    AimConfig config_;
    AimEstimate last_;
};

}  // namespace cave::wiimote
