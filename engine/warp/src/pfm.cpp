// Portable Float Maps (correction_files.hpp): the warp files of MPCDI exports.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "cave/core/config.hpp"
#include "cave/warp/correction_files.hpp"

namespace cave {

namespace {

constexpr std::uint32_t max_side = 16384;

// A header token (PFM separates them with whitespace; the last is followed by one byte).
bool token(std::istream& in, std::string& out) {
    out.clear();
    char c = 0;
    while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {}
    if (!in) return false;
    do out += c;
    while (in.get(c) && !std::isspace(static_cast<unsigned char>(c)) && out.size() < 32);
    return true;
}

}  // namespace

FloatImage read_pfm(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw ConfigError(file.string(), "", "cannot open the float map");
    const auto fail = [&](const std::string& field, const std::string& why) -> FloatImage { throw ConfigError(file.string(), field, why); };
    std::string kind, w, h, scale;
    if (!token(in, kind) || (kind != "PF" && kind != "Pf")) return fail("header", "not a PFM file (it begins \"" + kind + "\", expected PF or Pf)");
    if (!token(in, w) || !token(in, h) || !token(in, scale)) return fail("header", "the header ends early");
    FloatImage img;
    img.channels = kind == "PF" ? 3 : 1;
    try {
        const unsigned long width = std::stoul(w), height = std::stoul(h);
        if (width == 0 || height == 0 || width > max_side || height > max_side) return fail("size", w + " x " + h + " (1 to 16384 each)");
        img.width = static_cast<std::uint32_t>(width);
        img.height = static_cast<std::uint32_t>(height);
    } catch (const std::exception&) {
        return fail("size", "\"" + w + " " + h + "\" is not a width and height");
    }
    double s = 0;
    try {
        s = std::stod(scale);
    } catch (const std::exception&) {
        return fail("scale", "\"" + scale + "\" is not a number");
    }
    if (s == 0 || !std::isfinite(s)) return fail("scale", "0 or not finite (its sign says the byte order)");
    const bool little = s < 0;
    const std::size_t count = std::size_t{img.width} * img.height * img.channels;
    std::vector<std::uint32_t> raw(count);
    in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(count * 4));
    if (static_cast<std::size_t>(in.gcount()) != count * 4)
        return fail("data", std::to_string(img.width) + " x " + std::to_string(img.height) + " x " + std::to_string(img.channels) + " floats need " +
                                std::to_string(count * 4) + " bytes, the file has " + std::to_string(in.gcount()));
    const bool swap = little != (std::endian::native == std::endian::little);
    img.values.resize(count);
    const std::size_t row = std::size_t{img.width} * img.channels;
    for (std::uint32_t y = 0; y < img.height; ++y)  // the file's first row is the bottom one
        for (std::size_t i = 0; i < row; ++i) {
            std::uint32_t v = raw[std::size_t{img.height - 1 - y} * row + i];
            if (swap) v = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
            img.values[std::size_t{y} * row + i] = std::bit_cast<float>(v);
        }
    return img;
}

void write_pfm(const std::filesystem::path& file, const FloatImage& img) {
    std::ofstream out(file, std::ios::binary);
    out << (img.channels == 3 ? "PF" : "Pf") << "\n"
        << img.width << " " << img.height << "\n"
        << (std::endian::native == std::endian::little ? "-1.0" : "1.0") << "\n";
    const std::size_t row = std::size_t{img.width} * img.channels;
    for (std::uint32_t y = img.height; y-- > 0;)
        out.write(reinterpret_cast<const char*>(&img.values[y * row]), static_cast<std::streamsize>(row * 4));
    if (!out) throw ConfigError(file.string(), "", "cannot write the float map");
}

}  // namespace cave
