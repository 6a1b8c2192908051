// libFuzzer: arbitrary bytes as what a VRPN server sends over TCP (tools/fuzz): its cookie,
// then messages framed, described and read as one tracker's position reports, as the device
// reads them.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "cave/tracker/vrpn.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::span<const std::uint8_t> bytes(data, size);
    if (bytes.size() < cave::vrpn::cookie_size || !cave::vrpn::check_cookie(bytes.first(cave::vrpn::cookie_size)).empty()) return 0;
    bytes = bytes.subspan(cave::vrpn::cookie_size);
    cave::vrpn::TrackerStream stream("Tracker0", 0);
    for (;;) {
        cave::vrpn::Message m;
        std::size_t used = 0;
        std::string error;
        if (cave::vrpn::next_message(bytes, m, used, error) != cave::vrpn::FrameStatus::ok) return 0;
        std::optional<cave::vrpn::TrackerPose> pose;
        if (!stream.handle(m, pose, error)) return 0;
        if (pose) {
            const cave::quat q(static_cast<float>(pose->quaternion[3]), static_cast<float>(pose->quaternion[0]),
                               static_cast<float>(pose->quaternion[1]), static_cast<float>(pose->quaternion[2]));
            (void)cave::room_pose_sample(cave::vec3(0.0f), q, 1.0f, {});
        }
        bytes = bytes.subspan(used);
    }
}
