#pragma once
// A depth-calibration session as the HAL records it: the depth camera's frames and a 6-DOF
// tracker's reports of the checkerboard held in its view (Avetisyan et al. sec. 3.1), as
// two device streams. Simulated, the board moves through a scripted sweep -- each pose held
// for a moment, as a person holding it would -- which the synthetic Kinect renders and the
// simulated tracker (`board.0`) reports; `cave calibrate-depth --recording` pairs each
// frame with the board pose the tracker gave when the board stood still, so a recording
// of real devices is calibrated by the same code.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cave/depth/calibration_sweep.hpp"
#include "cave/depth/correction_table.hpp"
#include "cave/hal/device.hpp"
#include "cave/record/mcap_reader.hpp"

namespace cave {

struct BoardSweepScript {
    Checkerboard board{9, 7, 0.08f};
    std::vector<TrackedBoardPose> poses;  // each held for hold_s, then the next; over and over
    double hold_s = 0.1;
    const TrackedBoardPose& at(double t) const;
};

// `count` poses of the 9 x 7 board inside the CAVE, in view of `camera`.
BoardSweepScript make_board_sweep_script(std::uint64_t seed, const CameraPose& camera, std::uint32_t count = 400, double hold_s = 0.1);

// The tracker's pose of the board: position the centre O, orientation the board's axes in
// the CAVE (R transposed: the paper's R turns the board square to the tracker).
Sample board_pose_sample(const TrackedBoardPose& pose);
TrackedBoardPose board_pose_of(const Sample& pose_sample);

// `id`.pose at 60 Hz: the script's board pose at the device's time.
std::unique_ptr<Device> make_simulated_board_tracker(const std::string& id, std::shared_ptr<const BoardSweepScript> script);

struct RecordedSweepOptions {
    std::string camera = "kinect.0";  // its depth stream: "<camera>/depth"
    std::string tracker = "board.0";  // its pose stream: "<tracker>/pose"
    CameraPose camera_pose = paper_kinect_mount();  // the camera in the tracker's (CAVE) frame
    Checkerboard board{9, 7, 0.08f};
    // A frame counts when the tracker's reports on either side of it (at most max_gap_s
    // apart) agree to still_m and still_deg: the board stood still while it was taken.
    double max_gap_s = 0.05;
    float still_m = 0.003f, still_deg = 0.5f;
    std::uint32_t hold_out_every = 5;  // every Nth still period (a board pose) is kept out of the table, to test it
};

struct RecordedSweep {
    std::vector<DepthObservation> observations, held_out;
    DepthIntrinsics intrinsics;  // the camera's, from its frames
    std::uint32_t frames = 0, frames_paired = 0, frames_moving = 0, poses = 0;
};

// Reads the recording's camera frames and tracker poses in time order and pairs them.
// Throws std::runtime_error naming the file when a stream is missing or no frame pairs.
RecordedSweep collect_recorded_sweep(std::shared_ptr<const McapReader> recording, const std::string& file, const RecordedSweepOptions& options);

}  // namespace cave
