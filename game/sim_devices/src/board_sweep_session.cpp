#include "cave/sim_devices/board_sweep_session.hpp"

#include <cmath>
#include <stdexcept>

#include "cave/hal/device_hub.hpp"
#include "cave/hal/periodic_device.hpp"
#include "cave/record/replay.hpp"
#include "cave/sim_devices/depth_calibration.hpp"

namespace cave {

const TrackedBoardPose& BoardSweepScript::at(double t) const {
    const auto k = static_cast<std::size_t>(std::floor(std::max(0.0, t) / hold_s));
    return poses.at(k % poses.size());
}

BoardSweepScript make_board_sweep_script(std::uint64_t seed, const CameraPose& camera, std::uint32_t count, double hold_s) {
    BoardSweepScript script;
    script.hold_s = hold_s;
    const SimulatedSweep simulated;  // the same camera model and volume as calibrate-depth --simulate
    script.poses = sweep_board_poses(count, seed, script.board, camera, simulated.intrinsics, 640, 480, simulated.volume);
    if (script.poses.empty()) throw std::runtime_error("no board pose fits the camera's view inside the CAVE");
    return script;
}

Sample board_pose_sample(const TrackedBoardPose& pose) {
    Sample s;
    s.kind = SampleKind::pose;
    const quat q = glm::normalize(glm::quat_cast(glm::transpose(pose.rotation)));
    s.data.pose = {{pose.centre.x, pose.centre.y, pose.centre.z}, {q.x, q.y, q.z, q.w}, 1.0f};
    return s;
}

TrackedBoardPose board_pose_of(const Sample& s) {
    const auto& p = s.data.pose;
    const quat q = glm::normalize(quat(p.orientation[3], p.orientation[0], p.orientation[1], p.orientation[2]));
    return {vec3(p.position[0], p.position[1], p.position[2]), glm::transpose(glm::mat3_cast(q))};
}

namespace {

class SimulatedBoardTracker final : public PeriodicDevice {
public:
    SimulatedBoardTracker(std::string id, std::shared_ptr<const BoardSweepScript> script)
        : PeriodicDevice(std::move(id), 60.0), script_(std::move(script)) {}
    std::vector<StreamInfo> streams() const override { return {{"pose", SampleKind::pose, 60.0, "m"}}; }

private:
    void produce(SampleSink& sink, Nanoseconds t, Nanoseconds since) override {
        Sample s = board_pose_sample(script_->at(ns_to_seconds(since)));
        s.device_time = since;
        emit_at(sink, 0, s, t);
    }
    std::shared_ptr<const BoardSweepScript> script_;
};

// The tracker's two reports around a frame agree: the board did not move in between.
bool board_still(const TrackedBoardPose& a, const TrackedBoardPose& b, const RecordedSweepOptions& o) {
    if (glm::distance(a.centre, b.centre) > o.still_m) return false;
    const mat3 turn = glm::transpose(a.rotation) * b.rotation;
    const float cos_angle = std::clamp(0.5f * (turn[0][0] + turn[1][1] + turn[2][2] - 1.0f), -1.0f, 1.0f);
    return std::acos(cos_angle) <= glm::radians(o.still_deg);
}

}  // namespace

std::unique_ptr<Device> make_simulated_board_tracker(const std::string& id, std::shared_ptr<const BoardSweepScript> script) {
    return std::make_unique<SimulatedBoardTracker>(id, std::move(script));
}

RecordedSweep collect_recorded_sweep(std::shared_ptr<const McapReader> recording, const std::string& file, const RecordedSweepOptions& o) {
    ManualTimeSource clock;
    DeviceHub hub(clock);
    for (auto& d : replay_devices(recording)) hub.add(std::move(d));
    int depth_stream = -1, pose_stream = -1;
    for (std::size_t i = 0; i < hub.streams().size(); ++i) {
        const HubStream& s = hub.streams()[i];
        if (s.device == o.camera && s.info.kind == SampleKind::depth_frame) depth_stream = static_cast<int>(i);
        if (s.device == o.tracker && s.info.kind == SampleKind::pose) pose_stream = static_cast<int>(i);
    }
    if (depth_stream < 0) throw std::runtime_error(file + ": no " + o.camera + "/depth stream (the depth camera to calibrate)");
    if (pose_stream < 0) throw std::runtime_error(file + ": no " + o.tracker + "/pose stream (the tracker's reports of the board)");

    RecordedSweep out;
    const TrackerToCamera extrinsics = tracker_to_camera(o.camera_pose);
    DepthFrame pending;  // the last frame, waiting for the tracker's next report
    Nanoseconds pending_time = -1, previous_time = -1;
    TrackedBoardPose previous{};
    // Held out by stillness period (one pose of the board), not by frame: frames of a held-out
    // pose never reach the table, so the test is on board poses the table has not seen.
    std::uint32_t period = 0;
    bool in_period = false;
    hub.start();
    auto on_sample = [&](const Sample& s) {
        if (s.stream == depth_stream) {
            const DepthFrame& f = hub.depth_pool().frame(s.data.depth);
            if (out.frames++ == 0) out.intrinsics = f.intrinsics;
            pending.width = f.width, pending.height = f.height, pending.intrinsics = f.intrinsics;
            pending.depth_mm.assign(f.depth_mm.begin(), f.depth_mm.end());
            pending_time = s.host_time;
        } else if (s.stream == pose_stream) {
            const TrackedBoardPose now = board_pose_of(s);
            ++out.poses;
            if (pending_time >= 0 && previous_time >= 0 && previous_time <= pending_time && pending_time <= s.host_time) {
                if (ns_to_seconds(s.host_time - previous_time) <= o.max_gap_s && board_still(previous, now, o)) {
                    if (!in_period) ++period, in_period = true;
                    const auto seen = observe_corners(corners_in_camera(checkerboard_corners(o.board, now), extrinsics), pending);
                    auto& into = o.hold_out_every && period % o.hold_out_every == 0 ? out.held_out : out.observations;
                    into.insert(into.end(), seen.begin(), seen.end());
                    ++out.frames_paired;
                } else {
                    ++out.frames_moving;
                    in_period = false;
                }
                pending_time = -1;
            }
            previous = now, previous_time = s.host_time;
        }
    };
    for (Nanoseconds t = 0; !hub.all_finished(); t += 10'000'000) {
        clock.set(t);
        hub.poll(t);
        hub.drain(on_sample);
    }
    hub.stop();
    if (out.frames == 0) throw std::runtime_error(file + ": " + o.camera + "/depth holds no frame");
    if (out.frames_paired == 0)
        throw std::runtime_error(file + ": none of the " + std::to_string(out.frames) +
                                 " frames was taken while the tracker saw the board stand still (" + std::to_string(out.poses) + " tracker reports)");
    return out;
}

}  // namespace cave
