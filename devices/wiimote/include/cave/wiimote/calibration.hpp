#pragma once
// Calibration the remote keeps in its EEPROM (accelerometer at 0x16, a copy at 0x20) and
// the Nunchuk in its registers (0xA40020), each with a checksum; and the text dump format
// xwiimote writes an EEPROM in (shared/data/wiimote/eeprom.dump).
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cave/wiimote/protocol.hpp"

namespace cave::wiimote {

struct AccelCalibration {
    Accel10 zero{512, 512, 512};  // counts at 0 g
    Accel10 one_g{612, 612, 612};  // counts at +1 g on each axis
    bool from_device = false;  // false: the nominal values above
    // Counts to g along each axis.
    std::array<float, 3> to_g(const Accel10& a) const;
};

// The 10-byte block: X0 Y0 Z0 [low bits] XG YG ZG [low bits] <volume/motor> checksum, the
// low-bit bytes holding X in bits 5:4, Y in 3:2, Z in 1:0; checksum = (sum of the first 9
// bytes + 0x55) & 0xFF. nullopt (with why) when the checksum fails or 1 g is not above 0 g.
std::optional<AccelCalibration> decode_accel_calibration(std::span<const std::uint8_t> block10, std::string* why = nullptr);

struct NunchukCalibration {
    Accel10 zero{512, 512, 512}, one_g{716, 716, 716};
    std::uint8_t x_min = 30, x_centre = 128, x_max = 226, y_min = 30, y_centre = 128, y_max = 226;
    bool from_device = false;
    std::array<float, 2> stick(std::uint8_t x, std::uint8_t y) const;  // each in [-1, 1]
    std::array<float, 3> to_g(const Accel10& a) const;
};
// The 16-byte block at 0xA40020: 0 g (3 bytes + low bits), 1 g (3 + low bits), stick X
// max/min/centre, Y max/min/centre, then two checksums (sum + 0x55, sum + 0xAA).
std::optional<NunchukCalibration> decode_nunchuk_calibration(std::span<const std::uint8_t> block16, std::string* why = nullptr);
// The inverse (with valid checksums), for the simulator.
std::array<std::uint8_t, 16> encode_nunchuk_calibration(const NunchukCalibration& c);

// The extension identifier at 0xA400FA once initialised unencrypted.
inline constexpr std::array<std::uint8_t, 6> nunchuk_id{0x00, 0x00, 0xA4, 0x20, 0x00, 0x00};

// Parses xwiimote's EEPROM dump ("0x00000010: 0x97 0x3f ... " lines; "(read error N)"
// entries and prose lines end the readable part). Returns the contiguous bytes from 0.
// Throws std::runtime_error naming the file and line on a malformed line.
std::vector<std::uint8_t> parse_eeprom_dump(const std::string& text, const std::string& source_name);

// The first 0x2A bytes of a real remote's EEPROM (IR camera calibration twice, then the
// accelerometer calibration twice), copied from shared/data/wiimote/eeprom.dump (xwiimote,
// MIT-style licence); a test checks them against that file. The simulator answers EEPROM
// reads with them, so simulated sessions calibrate exactly as that remote would.
std::span<const std::uint8_t> reference_eeprom_head();

}  // namespace cave::wiimote
