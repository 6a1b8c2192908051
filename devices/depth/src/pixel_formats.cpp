#include "cave/depth/pixel_formats.hpp"

#include <array>
#include <cmath>

namespace cave {

const char* to_string(DepthPixelFormat f) {
    switch (f) {
        case DepthPixelFormat::u16mm: return "u16mm";
        case DepthPixelFormat::z16: return "z16";
        case DepthPixelFormat::y16: return "y16";
        case DepthPixelFormat::y10b: return "y10b";
    }
    return "?";
}

std::optional<DepthPixelFormat> parse_depth_pixel_format(std::string_view name) {
    for (DepthPixelFormat f : {DepthPixelFormat::u16mm, DepthPixelFormat::z16, DepthPixelFormat::y16, DepthPixelFormat::y10b})
        if (name == to_string(f)) return f;
    return std::nullopt;
}

std::string depth_pixel_format_names() { return "u16mm, z16, y16, y10b"; }

std::size_t packed_row_bytes(DepthPixelFormat f, std::uint32_t width) {
    if (f == DepthPixelFormat::y10b) return (static_cast<std::size_t>(width) * 10 + 7) / 8;
    return static_cast<std::size_t>(width) * 2;
}

std::uint16_t kinect_disparity_to_mm(std::uint32_t raw11, const KinectDisparityFit& fit) {
    if (raw11 >= 2047) return 0;
    const double mm = 1000.0 * fit.k1 * std::tan(static_cast<double>(raw11) / fit.k2 + fit.k3);
    if (!(mm > 0.0) || mm > fit.max_range_mm || mm > 65535.0) return 0;
    return static_cast<std::uint16_t>(std::lround(mm));
}

void unpack_y10b_row(const std::uint8_t* packed, std::uint32_t width, std::uint16_t* out) {
    // Groups of 4 pixels in 5 bytes, most significant bit first.
    std::uint32_t x = 0;
    for (; x + 4 <= width; x += 4, packed += 5) {
        const std::uint32_t b0 = packed[0], b1 = packed[1], b2 = packed[2], b3 = packed[3], b4 = packed[4];
        out[x + 0] = static_cast<std::uint16_t>((b0 << 2) | (b1 >> 6));
        out[x + 1] = static_cast<std::uint16_t>(((b1 & 0x3Fu) << 4) | (b2 >> 4));
        out[x + 2] = static_cast<std::uint16_t>(((b2 & 0x0Fu) << 6) | (b3 >> 2));
        out[x + 3] = static_cast<std::uint16_t>(((b3 & 0x03u) << 8) | b4);
    }
    // A width that is not a multiple of 4: the remaining pixels bit by bit.
    std::size_t bit = 0;
    for (; x < width; ++x) {
        std::uint32_t v = 0;
        for (int k = 0; k < 10; ++k, ++bit) v = (v << 1) | ((static_cast<std::uint32_t>(packed[bit / 8]) >> (7u - bit % 8u)) & 1u);
        out[x] = static_cast<std::uint16_t>(v);
    }
}

namespace {

std::string frame_description(DepthPixelFormat f, std::uint32_t w, std::uint32_t h, std::size_t stride) {
    return std::to_string(w) + "x" + std::to_string(h) + " " + to_string(f) + " (" + std::to_string(stride) + " bytes per row)";
}

// The 1024 possible y10b values in millimetres, built once per fit.
struct Y10bTable {
    KinectDisparityFit fit{};
    std::array<std::uint16_t, 1024> mm{};
    bool built = false;
};

const std::array<std::uint16_t, 1024>& y10b_table(const KinectDisparityFit& fit) {
    thread_local Y10bTable table;
    if (!table.built || table.fit.k1 != fit.k1 || table.fit.k2 != fit.k2 || table.fit.k3 != fit.k3 || table.fit.max_range_mm != fit.max_range_mm) {
        table.fit = fit;
        for (std::uint32_t v = 0; v < 1024; ++v) table.mm[v] = v == 1023 ? 0 : kinect_disparity_to_mm(2 * v + 1, fit);
        table.built = true;
    }
    return table.mm;
}

}  // namespace

DepthDecodeResult decode_depth(DepthPixelFormat format, std::span<const std::uint8_t> bytes, std::uint32_t width, std::uint32_t height,
                               std::span<std::uint16_t> out_mm, const DepthDecodeOptions& options) {
    DepthDecodeResult result;
    const std::size_t row_bytes = packed_row_bytes(format, width);
    const std::size_t stride = options.stride_bytes ? options.stride_bytes : row_bytes;
    if (width == 0 || height == 0) {
        result.error = "a depth frame needs a width and a height (got " + std::to_string(width) + "x" + std::to_string(height) + ")";
        return result;
    }
    if (stride < row_bytes) {
        result.error = "a row stride of " + std::to_string(stride) + " bytes is less than one " + std::to_string(width) + "-pixel " +
                       to_string(format) + " row (" + std::to_string(row_bytes) + " bytes)";
        return result;
    }
    if (out_mm.size() != static_cast<std::size_t>(width) * height) {
        result.error = "the output holds " + std::to_string(out_mm.size()) + " pixels, the frame has " +
                       std::to_string(static_cast<std::size_t>(width) * height);
        return result;
    }
    // The last row need not carry its padding (V4L2 sizeimage may stop at the pixels).
    const std::size_t needed = stride * (height - 1) + row_bytes;
    if (bytes.size() < needed || bytes.size() > stride * height) {
        result.error = "a " + frame_description(format, width, height, stride) + " frame is " +
                       (stride == row_bytes ? std::to_string(needed) : std::to_string(needed) + ".." + std::to_string(stride * height)) +
                       " bytes, got " + std::to_string(bytes.size()) + (bytes.size() < needed ? " (truncated)" : "");
        return result;
    }
    if ((format == DepthPixelFormat::z16 || format == DepthPixelFormat::y16) && !(options.units_mm > 0.0)) {
        result.error = std::string(to_string(format)) + ": units_mm must be positive";
        return result;
    }

    std::uint32_t valid = 0;
    for (std::uint32_t y = 0; y < height; ++y) {
        const std::uint8_t* in = bytes.data() + stride * y;
        std::uint16_t* out = out_mm.data() + static_cast<std::size_t>(width) * y;
        switch (format) {
            case DepthPixelFormat::y10b: {
                unpack_y10b_row(in, width, out);
                const auto& table = y10b_table(options.disparity);
                for (std::uint32_t x = 0; x < width; ++x) out[x] = table[out[x]];
                break;
            }
            case DepthPixelFormat::u16mm:
            case DepthPixelFormat::z16:
            case DepthPixelFormat::y16: {
                const bool millimetres = format == DepthPixelFormat::u16mm || options.units_mm == 1.0;
                for (std::uint32_t x = 0; x < width; ++x) {
                    const std::uint32_t v = static_cast<std::uint32_t>(in[2 * x]) | (static_cast<std::uint32_t>(in[2 * x + 1]) << 8);
                    if (millimetres) {
                        out[x] = static_cast<std::uint16_t>(v);
                    } else {
                        const double mm = std::round(v * options.units_mm);
                        out[x] = mm > 65535.0 ? 0 : static_cast<std::uint16_t>(mm);
                    }
                }
                break;
            }
        }
        for (std::uint32_t x = 0; x < width; ++x) valid += out[x] != 0;
    }
    result.ok = true;
    result.valid_pixels = valid;
    return result;
}

}  // namespace cave
