#pragma once
// Where a tracker's room sits in the CAVE. Optical trackers report poses in the frame their
// room calibration set up: metres (or millimetres), y up (Motive's default, most VRPN
// servers) or z up (DTrack's default). The CAVE's frame is y up, x to the right, z towards
// the open side; a z-up (x, y, z) is (x, z, -y) in it. `offset` is the room origin in CAVE
// coordinates. Shared by every tracker of this module, read from each one's config the same way.
#include "cave/core/config.hpp"
#include "cave/core/math.hpp"
#include "cave/hal/sample.hpp"

namespace cave {

struct RoomFrame {
    bool z_up = false;
    vec3 offset_m{0.0f};
};

// The config's "up" ("y" or "z") and "offset" ([x, y, z] m), over `frame`'s defaults.
RoomFrame read_room_frame(const ConfigNode& root, RoomFrame frame);

// A pose sample in the CAVE frame from a room-frame position (m) and rotation (body -> room).
Sample room_pose_sample(vec3 position_m, const mat3& rotation, float confidence, const RoomFrame& frame);
// The same from a unit quaternion (x, y, z, w as trackers send it).
Sample room_pose_sample(vec3 position_m, quat orientation, float confidence, const RoomFrame& frame);

}  // namespace cave
