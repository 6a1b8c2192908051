// The real remote's EEPROM (shared/data/wiimote/eeprom.dump, from xwiimote): its
// accelerometer calibration decoded and checksum-verified, and the bytes our simulator
// answers with checked against it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cave/wiimote/calibration.hpp"
#include "test_paths.hpp"

using namespace cave::wiimote;

namespace {
std::vector<std::uint8_t> real_eeprom() {
    std::ifstream in(cave::test::shared_data("wiimote/eeprom.dump"));
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_eeprom_dump(ss.str(), "eeprom.dump");
}
}  // namespace

TEST(WiimoteCalibration, RealEepromDecodesWithAValidChecksum) {
    const auto e = real_eeprom();
    ASSERT_EQ(e.size(), 0x1700u);  // contiguous up to the first read error
    std::string why;
    const auto c = decode_accel_calibration(std::span(e).subspan(eeprom_accel_calibration, 10), &why);
    ASSERT_TRUE(c) << why;
    EXPECT_TRUE(c->from_device);
    EXPECT_EQ(c->zero.x, 531);
    EXPECT_EQ(c->zero.y, 520);
    EXPECT_EQ(c->zero.z, 536);
    EXPECT_EQ(c->one_g.x, 636);
    EXPECT_EQ(c->one_g.y, 628);
    EXPECT_EQ(c->one_g.z, 638);
    // The copy at 0x20 is the same.
    const auto copy = decode_accel_calibration(std::span(e).subspan(eeprom_accel_calibration_copy, 10));
    ASSERT_TRUE(copy);
    EXPECT_EQ(copy->zero.x, c->zero.x);
    // Resting face up: (0, 0, 1) g.
    const auto g = c->to_g({531, 520, 638});
    EXPECT_FLOAT_EQ(g[0], 0.0f);
    EXPECT_FLOAT_EQ(g[1], 0.0f);
    EXPECT_FLOAT_EQ(g[2], 1.0f);
}

TEST(WiimoteCalibration, TheSimulatorsEepromIsTheRealOne) {
    const auto e = real_eeprom();
    const auto head = reference_eeprom_head();
    ASSERT_EQ(head.size(), 0x2Au);
    EXPECT_TRUE(std::equal(head.begin(), head.end(), e.begin()));
}

TEST(WiimoteCalibration, ABadChecksumIsRefusedWithTheReason) {
    auto e = real_eeprom();
    e[eeprom_accel_calibration + 2] ^= 0x01;
    std::string why;
    EXPECT_FALSE(decode_accel_calibration(std::span(e).subspan(eeprom_accel_calibration, 10), &why));
    EXPECT_NE(why.find("checksum"), std::string::npos) << why;
    EXPECT_FALSE(decode_accel_calibration(std::span(e).subspan(0, 4), &why));
}

TEST(WiimoteCalibration, NunchukBlockRoundTripsAndChecksChecksums) {
    NunchukCalibration c;
    c.zero = {510, 505, 520};
    c.one_g = {714, 711, 723};
    c.x_min = 35, c.x_centre = 126, c.x_max = 222, c.y_min = 32, c.y_centre = 130, c.y_max = 225;
    auto block = encode_nunchuk_calibration(c);
    const auto back = decode_nunchuk_calibration(block);
    ASSERT_TRUE(back);
    EXPECT_EQ(back->zero.y, 505);
    EXPECT_EQ(back->one_g.z, 723);
    EXPECT_EQ(back->x_centre, 126);
    const auto s = back->stick(222, 32);
    EXPECT_FLOAT_EQ(s[0], 1.0f);
    EXPECT_FLOAT_EQ(s[1], -1.0f);
    EXPECT_FLOAT_EQ(back->stick(126, 130)[0], 0.0f);
    block[3] ^= 0x10;
    std::string why;
    EXPECT_FALSE(decode_nunchuk_calibration(block, &why));
    EXPECT_NE(why.find("checksum"), std::string::npos);
    // An all-zero block (many third-party Nunchuks) fails the checksum.
    EXPECT_FALSE(decode_nunchuk_calibration(std::array<std::uint8_t, 16>{}));
}

TEST(WiimoteCalibration, MalformedDumpNamesTheLine) {
    try {
        parse_eeprom_dump("0x00000000: 0x88 0x85\n0x00000002: 0x8b zz\n", "my.dump");
        FAIL() << "expected an error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("my.dump:2"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parse_eeprom_dump("0x00000010: 0x88\n", "gap.dump"), std::runtime_error);
}
