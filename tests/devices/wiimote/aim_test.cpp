// Aiming: the rotation solver, the camera model, and the closed loop -- a scripted aim
// becomes the exact report bytes a remote would send (the simulated remote projects the
// emitters through the camera model), the driver decodes them, the solver recovers the
// aim ray -- within 1 degree RMS, also with an emitter hidden half the time.
#include <gtest/gtest.h>

#include <cmath>

#include "cave/core/rng.hpp"
#include "cave/hal/device_hub.hpp"
#include "cave/wiimote/aim.hpp"
#include "cave/wiimote/wiimote_device.hpp"

using namespace cave;
using namespace cave::wiimote;

namespace {

constexpr double pi = 3.14159265358979323846;

float angle_deg(vec3 a, vec3 b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 57.29578f; }

vec3 scripted_direction(const WiimoteConfig& c, double s) {
    const vec3 centre{0.0f, 1.05f, -1.25f};
    const vec3 d0 = glm::normalize(centre - c.aim.remote_position);
    const float yaw = static_cast<float>(0.30 * std::sin(2 * pi * 0.3 * s));  // +-17 degrees
    const float pitch = static_cast<float>(0.12 * std::sin(2 * pi * 0.17 * s));  // +-7 degrees
    return glm::angleAxis(yaw, vec3(0, 1, 0)) * glm::angleAxis(pitch, vec3(1, 0, 0)) * d0;
}

struct LoopResult {
    double raw_rms_deg = 0, smooth_rms_deg = 0;
    double lag_ms = 0;
    std::size_t samples = 0, single_dot = 0;
};

LoopResult closed_loop(bool occlude_half_the_time) {
    const WiimoteConfig config = default_wiimote_config();
    SimulatedRemoteOptions o;
    o.emitters = config.aim.emitters;
    o.camera = config.aim.camera;
    o.seed = 7;
    auto remote = std::make_shared<SimulatedRemote>(o, [&config, occlude_half_the_time](double s) {
        RemotePose p;
        p.position = config.aim.remote_position;
        p.body_to_cave = aim_orientation(scripted_direction(config, s));
        // Emitter 0 hidden for half of each second; for a tenth of each second three of
        // the four, so the single-dot path (the roll kept from before) is exercised too.
        if (occlude_half_the_time && std::fmod(s, 1.0) < 0.5) p.occluded = 0x1;
        if (occlude_half_the_time && std::fmod(s, 1.0) > 0.8 && std::fmod(s, 1.0) < 0.9) p.occluded = 0x7;
        return p;
    });
    ManualTimeSource clock;
    DeviceHub hub(clock);
    hub.add(make_simulated_wiimote(config, remote));
    hub.start();
    std::vector<std::pair<double, vec3>> raw, smooth;
    std::size_t single_dot = 0;
    for (Nanoseconds t = 0; t <= seconds_to_ns(12.0); t += 10'000'000) {
        clock.set(t);
        hub.poll(t);
        hub.drain([&](const Sample& s) {
            if (s.kind != SampleKind::pose || s.data.pose.confidence <= 0) return;
            const auto& q = s.data.pose.orientation;
            const vec3 dir = quat(q[3], q[0], q[1], q[2]) * vec3(0, 0, -1);
            const bool is_raw = hub.streams()[s.stream].info.name == "aim_raw";
            (is_raw ? raw : smooth).push_back({ns_to_seconds(s.host_time), dir});
            if (is_raw && s.data.pose.confidence < 1.0f) ++single_dot;
        });
    }
    hub.stop();
    LoopResult r;
    r.single_dot = single_dot;
    double sum = 0;
    for (const auto& [t, d] : raw) sum += std::pow(angle_deg(d, scripted_direction(config, t)), 2);
    r.samples = raw.size();
    r.raw_rms_deg = raw.empty() ? 1e9 : std::sqrt(sum / static_cast<double>(raw.size()));
    // The smoothed ray's lag: the delay of the script that it matches best.
    double best = 1e300;
    for (int lag = 0; lag <= 200; lag += 5) {
        double e = 0;
        for (const auto& [t, d] : smooth) e += std::pow(angle_deg(d, scripted_direction(config, t - lag * 1e-3)), 2);
        if (e < best) best = e, r.lag_ms = lag;
    }
    double ssum = 0;
    for (const auto& [t, d] : smooth) ssum += std::pow(angle_deg(d, scripted_direction(config, t)), 2);
    r.smooth_rms_deg = smooth.empty() ? 1e9 : std::sqrt(ssum / static_cast<double>(smooth.size()));
    return r;
}

}  // namespace

TEST(WiimoteAim, RotationSolverRecoversKnownRotations) {
    Pcg32 rng = Pcg32::from_seed(3);
    for (int trial = 0; trial < 50; ++trial) {
        const vec3 axis = glm::normalize(vec3(rng.uniform_float() - 0.5f, rng.uniform_float() - 0.5f, rng.uniform_float() - 0.5f));
        const quat truth = glm::angleAxis(static_cast<float>(rng.uniform(-3.0, 3.0)), axis);
        std::vector<vec3> src, dst;
        std::vector<float> w;
        for (int k = 0; k < 3; ++k) {
            const vec3 v = glm::normalize(vec3(rng.uniform_float() - 0.5f, rng.uniform_float() - 0.5f, rng.uniform_float() - 0.5f));
            src.push_back(v), dst.push_back(truth * v), w.push_back(1.0f);
        }
        const quat got = solve_rotation(src, dst, w);
        EXPECT_LT(angle_deg(got * vec3(0, 1, 0), truth * vec3(0, 1, 0)), 0.01f);
        EXPECT_LT(angle_deg(got * vec3(1, 0, 0), truth * vec3(1, 0, 0)), 0.01f);
    }
}

TEST(WiimoteAim, CameraModelRoundTripsAndKnowsItsFieldOfView) {
    const IrCamera cam;
    EXPECT_NEAR(cam.focal(), 512.0f / std::tan(21.0f * 0.0174533f), 0.01f);
    const vec3 d = glm::normalize(vec3(0.1f, 1.0f, -0.05f));
    const auto px = cam.project(d);
    ASSERT_TRUE(px);
    EXPECT_GT(px->x, cam.cx);  // to the right
    EXPECT_GT(px->y, cam.cy);  // below: v grows downward
    EXPECT_LT(angle_deg(cam.unproject(*px), d), 1e-3f);
    EXPECT_FALSE(cam.project(vec3(0, -1, 0)));  // behind
    EXPECT_FALSE(cam.project(glm::normalize(vec3(0.5f, 1.0f, 0.0f))));  // 26.6 degrees: outside 21
}

TEST(WiimoteAim, SolverFindsTheAimFromTwoDotsAndKeepsItWithOne) {
    const WiimoteConfig config = default_wiimote_config();
    AimSolver solver(config.aim);
    const vec3 dir = glm::normalize(vec3(0.0f, 1.0f, -1.25f) - config.aim.remote_position);
    const quat r = aim_orientation(dir);
    const auto dot_of = [&](std::size_t j) {
        const auto px = config.aim.camera.project(glm::inverse(r) * (config.aim.emitters[j] - config.aim.remote_position));
        return IrDot{px->x, px->y, 3};
    };
    const vec3 up_body = glm::inverse(r) * vec3(0, 1, 0);
    // Dots in the "wrong" slot order: the solver matches them to emitters itself.
    const IrDot two[2] = {dot_of(3), dot_of(0)};
    const AimEstimate e = solver.solve(two, up_body);
    ASSERT_TRUE(e.valid);
    EXPECT_EQ(e.dots_used, 2);
    EXPECT_LT(angle_deg(e.direction, dir), 0.05f);
    const IrDot one[1] = {dot_of(2)};
    const AimEstimate e1 = solver.solve(one, std::nullopt);
    ASSERT_TRUE(e1.valid);
    EXPECT_LT(angle_deg(e1.direction, dir), 0.05f);
    EXPECT_FALSE(solver.solve({}, up_body).valid);
}

TEST(WiimoteAim, ClosedLoopWithinOneDegreeRms) {
    const LoopResult r = closed_loop(false);
    EXPECT_GT(r.samples, 1000u);
    EXPECT_LT(r.raw_rms_deg, 1.0);
    std::printf("aim closed loop: raw %.3f deg RMS, smoothed %.3f deg RMS, smoothed lag %.0f ms\n", r.raw_rms_deg, r.smooth_rms_deg, r.lag_ms);
    RecordProperty("raw_rms_deg", std::to_string(r.raw_rms_deg));
    RecordProperty("smoothed_lag_ms", std::to_string(r.lag_ms));
}

TEST(WiimoteAim, ClosedLoopWithAnEmitterHiddenHalfTheTime) {
    const LoopResult r = closed_loop(true);
    EXPECT_GT(r.samples, 1000u);
    EXPECT_LT(r.raw_rms_deg, 1.0);
    EXPECT_GT(r.single_dot, 50u);
    std::printf("aim closed loop, emitter 0 hidden half the time: raw %.3f deg RMS (%zu single-dot estimates)\n", r.raw_rms_deg, r.single_dot);
}
