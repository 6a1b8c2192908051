#pragma once
// The simulated kinect.N of `cave record --simulate`: the synthetic depth camera (the
// engine rendering the CAVE and the trainee from `pose` -- kinect.0: the paper's mount -- with a Kinect v1's
// errors) driven by the simulation clock at 30 Hz, playing depth_session_at(). Its frames
// are 640x480 millimetres with the Kinect's nominal intrinsics; the device clock starts a
// second before it was connected, as the HAL's simulated camera's did.
#include <cstdint>
#include <memory>

#include "cave/depth/camera_pose.hpp"
#include "cave/hal/device.hpp"

namespace cave {

struct BoardSweepScript;

// With `board_sweep`, a calibration session instead: the empty CAVE and the checkerboard
// where the script holds it (what board.0, the simulated tracker, reports).
std::unique_ptr<Device> make_synthetic_kinect(const std::string& id, std::uint64_t seed, const CameraPose& pose,
                                              std::shared_ptr<const BoardSweepScript> board_sweep = nullptr);

}  // namespace cave
