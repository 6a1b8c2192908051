#pragma once
// ART DTrack (DTrack2 / DTRACK3) output: one UDP datagram of ASCII lines per tracking
// frame, e.g.
//   fr 21753
//   ts 39596.024831
//   6dcal 1
//   6d 1 [0 1.000][326.848 -8.977 -9.060][-0.657386 0.752891 0.024185 ... 0.993316]
// -- per standard body [id quality][x y z (mm, room frame)][b0..b8: the rotation matrix,
// column by column]. Older DTrack writes three Euler angles after x y z in the middle
// block; they are read and ignored (the matrix says the same). Lines of other kinds
// (3d markers, Flysticks, hands) are skipped, as the protocol asks of readers.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/hal/device.hpp"

namespace cave {

struct DTrackBody {
    int id = 0;
    float quality = 0.0f;  // 0..1; bodies not tracked are not listed
    vec3 position_mm{0.0f};  // room frame
    mat3 rotation{1.0f};  // body -> room
};

struct DTrackFrame {
    std::uint32_t frame = 0;  // "fr"
    double timestamp = -1.0;  // "ts", seconds of the day; -1 when not sent
    std::vector<DTrackBody> bodies;
};

// False with `error` naming the line (1-based) and what is wrong; `frame` then holds what
// came before it.
bool parse_dtrack(std::string_view datagram, DTrackFrame& frame, std::string& error);

struct DTrackOptions {
    std::uint16_t port = 5000;  // where DTrack sends its output
    int body = 0;  // the standard body to stream
    // The room frame as DTrack was calibrated: z up (its default) or y up. The CAVE's
    // frame is y up, x to the right, z towards the open side: z-up (x, y, z) is (x, z, -y).
    bool z_up = true;
    vec3 offset_m{0.0f};  // the room origin in CAVE coordinates
};

// content/devices/dtrack.json: {"port": 5000, "body": 0, "up": "z" | "y",
// "offset": [x, y, z]}. Every field optional; ConfigErrors name the file and field.
DTrackOptions load_dtrack_config(const std::filesystem::path& path);

// The body's pose in the CAVE frame from a room-frame body.
Sample dtrack_pose_sample(const DTrackBody& body, const DTrackOptions& options);

// `id`.pose: the body's pose (position m, orientation, confidence = quality) for every
// datagram that lists it. Listens on UDP `options.port` (all interfaces); datagrams that
// do not parse are counted and reported once in the log, never a crash.
std::unique_ptr<Device> make_dtrack_tracker(const std::string& id, const DTrackOptions& options);

}  // namespace cave
