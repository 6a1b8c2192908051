#pragma once
// The real Kinect frames of shared/data/depth/skeltrack (Igalia's Skeltrack test data:
// 640x480 uint16 mm, background removed, one person 0.9-1.5 m away), and a way to stand
// that person farther off: every other pixel at twice the depth is the same person at
// twice the distance, which can then be placed anywhere in a frame.
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "cave/depth/pixel_formats.hpp"
#include "test_paths.hpp"

namespace cave::test {

inline const std::vector<std::string>& skeltrack_names() {
    static const std::vector<std::string> names{"depth-data-1028894671", "depth-data-1038901490", "depth-data-1045879925",
                                                "depth-data-1051883281", "depth-data-1058893191", "depth-data-1064898470"};
    return names;
}

inline std::vector<std::uint16_t> load_skeltrack(const std::string& name) {
    std::ifstream f(shared_data("depth/skeltrack/" + name), std::ios::binary);
    const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
    std::vector<std::uint16_t> mm(640 * 480);
    const DepthDecodeResult r = decode_depth(DepthPixelFormat::u16mm, bytes, 640, 480, mm);
    EXPECT_TRUE(r.ok) << name << ": " << r.error;
    return mm;
}

// Draws `person` (a 640x480 frame) at half size and twice the depth into `frame`, its
// top-left at (left, top); nearer readings win where two people overlap.
inline void place_twice_as_far(const std::vector<std::uint16_t>& person, std::vector<std::uint16_t>& frame, int left, int top) {
    for (int v = 0; v < 240; ++v) {
        for (int u = 0; u < 320; ++u) {
            const int x = left + u, y = top + v;
            if (x < 0 || y < 0 || x >= 640 || y >= 480) continue;
            const std::uint16_t d = person[static_cast<std::size_t>(2 * v) * 640 + static_cast<std::size_t>(2 * u)];
            if (!d) continue;
            std::uint16_t& out = frame[static_cast<std::size_t>(y) * 640 + static_cast<std::size_t>(x)];
            const auto far = static_cast<std::uint16_t>(2 * d);
            if (!out || far < out) out = far;
        }
    }
}

}  // namespace cave::test
