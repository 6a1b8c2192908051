// libFuzzer: arbitrary bytes as a DTrack datagram (tools/fuzz): the parser must say what is
// wrong or read it, and every body it reads must turn into a pose without trouble.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "cave/tracker/dtrack.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    cave::DTrackFrame frame;
    std::string error;
    if (!cave::parse_dtrack(std::string_view(reinterpret_cast<const char*>(data), size), frame, error)) return 0;
    cave::DTrackOptions options;
    for (const cave::DTrackBody& b : frame.bodies) (void)cave::dtrack_pose_sample(b, options);
    return 0;
}
