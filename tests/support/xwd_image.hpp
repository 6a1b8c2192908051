#pragma once
// A window's pixels as the X server has them: `xwd -id WIN -silent` (Debian's x11-apps)
// read into an RGBA image -- what a player sees, taken from outside the program.
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "cave/render/image.hpp"

namespace cave::test {

// ZPixmap, 24 or 32 bits per pixel, either byte order (X11's XWD file format, version 7).
inline ImageRgba8 capture_x_window(const std::string& window_id) {
    std::vector<std::uint8_t> bytes;
    if (FILE* p = popen(("xwd -silent -id " + window_id + " 2>/dev/null").c_str(), "r")) {
        std::uint8_t buf[1 << 16];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) bytes.insert(bytes.end(), buf, buf + n);
        pclose(p);
    }
    const auto card32 = [&](std::size_t index) {  // header fields are big-endian CARD32s
        const std::size_t at = index * 4;
        if (at + 4 > bytes.size()) throw std::runtime_error("xwd: the capture is shorter than its header (is x11-apps installed?)");
        return std::uint32_t{bytes[at]} << 24 | std::uint32_t{bytes[at + 1]} << 16 | std::uint32_t{bytes[at + 2]} << 8 | bytes[at + 3];
    };
    const std::uint32_t header = card32(0), version = card32(1), format = card32(2);
    const std::uint32_t width = card32(4), height = card32(5), byte_order = card32(7), bpp = card32(11), line = card32(12);
    const std::uint32_t colors = card32(19);
    if (version != 7 || format != 2 || (bpp != 32 && bpp != 24)) throw std::runtime_error("xwd: not a 24/32-bit ZPixmap capture");
    const std::size_t start = header + std::size_t{colors} * 12;
    if (start + std::size_t{line} * height > bytes.size()) throw std::runtime_error("xwd: the capture is truncated");
    ImageRgba8 image;
    image.width = width;
    image.height = height;
    image.pixels.resize(std::size_t{width} * height * 4);
    for (std::uint32_t y = 0; y < height; ++y)
        for (std::uint32_t x = 0; x < width; ++x) {
            const std::uint8_t* p = &bytes[start + std::size_t{y} * line + std::size_t{x} * (bpp / 8)];
            std::uint32_t v = 0;
            for (std::uint32_t b = 0; b < bpp / 8; ++b) v |= std::uint32_t{p[b]} << (byte_order == 0 ? 8 * b : 8 * (bpp / 8 - 1 - b));
            std::uint8_t* out = &image.pixels[(std::size_t{y} * width + x) * 4];
            out[0] = static_cast<std::uint8_t>(v >> 16), out[1] = static_cast<std::uint8_t>(v >> 8), out[2] = static_cast<std::uint8_t>(v),
            out[3] = 255;
        }
    return image;
}

}  // namespace cave::test
