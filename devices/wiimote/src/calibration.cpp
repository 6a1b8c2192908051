#include "cave/wiimote/calibration.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace cave::wiimote {

namespace {

float axis_g(std::uint16_t v, std::uint16_t zero, std::uint16_t one) {
    const int span = static_cast<int>(one) - static_cast<int>(zero);
    return span == 0 ? 0.0f : static_cast<float>(static_cast<int>(v) - static_cast<int>(zero)) / static_cast<float>(span);
}

std::array<float, 3> accel_to_g(const Accel10& a, const Accel10& zero, const Accel10& one) {
    return {axis_g(a.x, zero.x, one.x), axis_g(a.y, zero.y, one.y), axis_g(a.z, zero.z, one.z)};
}

std::uint8_t checksum(std::span<const std::uint8_t> bytes, std::uint8_t seed) {
    unsigned sum = seed;
    for (std::uint8_t b : bytes) sum += b;
    return static_cast<std::uint8_t>(sum & 0xFF);
}

Accel10 with_low_bits(const std::uint8_t* high, std::uint8_t low) {
    return {static_cast<std::uint16_t>((high[0] << 2) | ((low >> 4) & 0x3)), static_cast<std::uint16_t>((high[1] << 2) | ((low >> 2) & 0x3)),
            static_cast<std::uint16_t>((high[2] << 2) | (low & 0x3))};
}

constexpr std::uint8_t reference_head[0x2A] = {
    0x88, 0x85, 0x8b, 0x8b, 0x8a, 0x97, 0x3f, 0x30, 0x8c, 0x39, 0xcd,  // IR camera calibration
    0x88, 0x85, 0x8b, 0x8b, 0x8a, 0x97, 0x3f, 0x30, 0x8c, 0x39, 0xcd,  // its copy
    0x84, 0x82, 0x86, 0x30, 0x9f, 0x9d, 0x9f, 0x02, 0x40, 0x2e,  // accelerometer (0x16)
    0x84, 0x82, 0x86, 0x30, 0x9f, 0x9d, 0x9f, 0x02, 0x40, 0x2e,  // its copy (0x20)
};

}  // namespace

std::array<float, 3> AccelCalibration::to_g(const Accel10& a) const { return accel_to_g(a, zero, one_g); }

std::optional<AccelCalibration> decode_accel_calibration(std::span<const std::uint8_t> b, std::string* why) {
    if (b.size() < 10) {
        if (why) *why = "accelerometer calibration needs 10 bytes, got " + std::to_string(b.size());
        return std::nullopt;
    }
    const std::uint8_t expect = checksum(b.first(9), 0x55);
    if (b[9] != expect) {
        if (why) *why = "accelerometer calibration checksum is " + to_hex(b.subspan(9, 1)) + ", expected " + to_hex(std::span(&expect, 1));
        return std::nullopt;
    }
    AccelCalibration c;
    c.zero = with_low_bits(&b[0], b[3]);
    c.one_g = with_low_bits(&b[4], b[7]);
    if (c.one_g.x <= c.zero.x || c.one_g.y <= c.zero.y || c.one_g.z <= c.zero.z) {
        if (why) *why = "accelerometer calibration has 1 g at or below 0 g";
        return std::nullopt;
    }
    c.from_device = true;
    return c;
}

std::array<float, 2> NunchukCalibration::stick(std::uint8_t x, std::uint8_t y) const {
    const auto axis = [](std::uint8_t v, std::uint8_t lo, std::uint8_t mid, std::uint8_t hi) {
        const float d = static_cast<float>(v) - static_cast<float>(mid);
        const float range = d >= 0 ? static_cast<float>(hi) - static_cast<float>(mid) : static_cast<float>(mid) - static_cast<float>(lo);
        return range <= 0 ? 0.0f : std::clamp(d / range, -1.0f, 1.0f);
    };
    return {axis(x, x_min, x_centre, x_max), axis(y, y_min, y_centre, y_max)};
}

std::array<float, 3> NunchukCalibration::to_g(const Accel10& a) const { return accel_to_g(a, zero, one_g); }

std::optional<NunchukCalibration> decode_nunchuk_calibration(std::span<const std::uint8_t> b, std::string* why) {
    if (b.size() < 16) {
        if (why) *why = "Nunchuk calibration needs 16 bytes, got " + std::to_string(b.size());
        return std::nullopt;
    }
    if (b[14] != checksum(b.first(14), 0x55) || b[15] != checksum(b.first(14), 0xAA)) {
        if (why) *why = "Nunchuk calibration checksum mismatch";
        return std::nullopt;
    }
    NunchukCalibration c;
    c.zero = with_low_bits(&b[0], b[3]);
    c.one_g = with_low_bits(&b[4], b[7]);
    c.x_max = b[8], c.x_min = b[9], c.x_centre = b[10];
    c.y_max = b[11], c.y_min = b[12], c.y_centre = b[13];
    if (!(c.x_min < c.x_centre && c.x_centre < c.x_max && c.y_min < c.y_centre && c.y_centre < c.y_max)) {
        if (why) *why = "Nunchuk stick calibration is not min < centre < max";
        return std::nullopt;
    }
    c.from_device = true;
    return c;
}

std::array<std::uint8_t, 16> encode_nunchuk_calibration(const NunchukCalibration& c) {
    const auto high_low = [](const Accel10& a, std::uint8_t* out) {
        out[0] = static_cast<std::uint8_t>(a.x >> 2);
        out[1] = static_cast<std::uint8_t>(a.y >> 2);
        out[2] = static_cast<std::uint8_t>(a.z >> 2);
        out[3] = static_cast<std::uint8_t>(((a.x & 3) << 4) | ((a.y & 3) << 2) | (a.z & 3));
    };
    std::array<std::uint8_t, 16> b{};
    high_low(c.zero, &b[0]);
    high_low(c.one_g, &b[4]);
    b[8] = c.x_max, b[9] = c.x_min, b[10] = c.x_centre;
    b[11] = c.y_max, b[12] = c.y_min, b[13] = c.y_centre;
    b[14] = checksum(std::span(b).first(14), 0x55);
    b[15] = checksum(std::span(b).first(14), 0xAA);
    return b;
}

std::vector<std::uint8_t> parse_eeprom_dump(const std::string& text, const std::string& source_name) {
    std::vector<std::uint8_t> bytes;
    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.rfind("0x", 0) != 0) continue;  // prose
        const auto colon = line.find(':');
        if (colon == std::string::npos) continue;
        char* end = nullptr;
        const unsigned long address = std::strtoul(line.c_str(), &end, 16);
        if (end != line.c_str() + colon) throw std::runtime_error(source_name + ":" + std::to_string(line_no) + ": malformed address");
        if (line.find("read error") != std::string::npos) break;  // the readable part ends here
        if (address != bytes.size())
            throw std::runtime_error(source_name + ":" + std::to_string(line_no) + ": address " + line.substr(0, colon) +
                                     " does not continue the dump at " + std::to_string(bytes.size()));
        std::istringstream values(line.substr(colon + 1));
        std::string token;
        while (values >> token) {
            if (token.rfind("0x", 0) != 0)
                throw std::runtime_error(source_name + ":" + std::to_string(line_no) + ": '" + token + "' is not a 0x byte");
            const unsigned long v = std::strtoul(token.c_str(), &end, 16);
            if (*end != '\0' || v > 0xFF) throw std::runtime_error(source_name + ":" + std::to_string(line_no) + ": '" + token + "' is not a byte");
            bytes.push_back(static_cast<std::uint8_t>(v));
        }
    }
    return bytes;
}

std::span<const std::uint8_t> reference_eeprom_head() { return reference_head; }

}  // namespace cave::wiimote
