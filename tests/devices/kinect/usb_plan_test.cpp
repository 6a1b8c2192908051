// The USB bandwidth planner on descriptor sets in the tool's own JSON (tests/data/usb):
// a CAVE PC whose Kinect shares a USB 2.0 bus with a webcam, and the same devices spread
// over two buses. And the Kinect motor's requests and state report.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cave/kinect/kinect_motor.hpp"
#include "cave/kinect/usb_topology.hpp"

using namespace cave;

namespace {

std::filesystem::path data(const std::string& name) { return std::filesystem::path(CAVE_SOURCE_DIR) / "tests/data/usb" / name; }

}  // namespace

TEST(UsbBandwidth, EndpointsByTheUsbTwoRules) {
    // High speed: bInterval 1 = every microframe; 2 x 960 bytes = the Kinect camera's endpoint.
    const UsbEndpoint kinect{0, 0, 0x81, UsbTransfer::isochronous, 960, 2, 1};
    EXPECT_DOUBLE_EQ(periodic_bytes_per_second(kinect, 480), 1920.0 * 8000.0);
    // bInterval 4 at high speed: every 2^3 microframes (1 ms).
    EXPECT_DOUBLE_EQ(periodic_bytes_per_second({0, 0, 0x81, UsbTransfer::interrupt, 64, 1, 4}, 480), 64000.0);
    // Full-speed interrupt: bInterval frames; full-speed isochronous: 2^(bInterval-1) frames.
    EXPECT_DOUBLE_EQ(periodic_bytes_per_second({0, 0, 0x81, UsbTransfer::interrupt, 32, 1, 4}, 12), 8000.0);
    EXPECT_DOUBLE_EQ(periodic_bytes_per_second({0, 0, 0x81, UsbTransfer::isochronous, 192, 1, 1}, 12), 192000.0);
    // Bulk and control reserve nothing.
    EXPECT_EQ(periodic_bytes_per_second({0, 0, 0x81, UsbTransfer::bulk, 512, 1, 0}, 480), 0.0);
    // A device's claim: per interface its most demanding alternate setting.
    UsbDeviceInfo webcam;
    webcam.speed_mbps = 480;
    webcam.endpoints = {{1, 0, 0x81, UsbTransfer::isochronous, 192, 1, 1}, {1, 11, 0x81, UsbTransfer::isochronous, 1024, 3, 1}};
    EXPECT_DOUBLE_EQ(device_periodic_bytes_per_second(webcam), 3072.0 * 8000.0);
}

TEST(UsbBandwidth, AKinectAndAWebcamOverCommitOneBus) {
    const UsbPlan plan = plan_usb(load_usb_topology(data("cave-pc-overcommitted.json")));
    ASSERT_EQ(plan.buses.size(), 3u);
    const UsbBusLoad& bus1 = plan.buses[0];
    EXPECT_EQ(bus1.bus, 1);
    EXPECT_DOUBLE_EQ(bus1.speed_mbps, 480);
    EXPECT_DOUBLE_EQ(bus1.periodic_budget_bps, 0.8 * 60e6);
    // The Kinect camera alone: 2 x 1920 bytes per microframe = 245.8 Mbit/s, 64 % of the budget.
    EXPECT_GT(bus1.share(), 1.0);
    EXPECT_TRUE(bus1.over());
    EXPECT_FALSE(plan.buses[1].over());
    ASSERT_EQ(plan.warnings.size(), 1u);
    EXPECT_NE(plan.warnings[0].find("bus 1 (480 Mbit/s) is over its periodic budget"), std::string::npos) << plan.warnings[0];
    ASSERT_GE(plan.suggestions.size(), 1u);
    // The biggest claim moves to the other USB 2.0 bus (never to the USB 3 bus, where a
    // USB 2.0 device does not go).
    EXPECT_NE(plan.suggestions[0].find("Xbox NUI Camera (045e:02ae) at port 1-1.1"), std::string::npos) << plan.suggestions[0];
    EXPECT_NE(plan.suggestions[0].find("to a port of bus 2"), std::string::npos) << plan.suggestions[0];
}

TEST(UsbBandwidth, SpreadOverTwoBusesItFitsAndTheJsonRoundTrips) {
    const UsbTopology t = load_usb_topology(data("cave-pc-fits.json"));
    const UsbPlan plan = plan_usb(t);
    EXPECT_TRUE(plan.warnings.empty());
    EXPECT_NEAR(plan.buses[0].share(), 1920.0 * 2 * 8000 / 48e6, 1e-9);
    const UsbTopology again = parse_usb_topology(ConfigNode(parse_json(usb_topology_json(t).dump(), "again.json")));
    ASSERT_EQ(again.devices.size(), t.devices.size());
    for (std::size_t i = 0; i < t.devices.size(); ++i) {
        EXPECT_EQ(again.devices[i].port_path, t.devices[i].port_path);
        EXPECT_DOUBLE_EQ(device_periodic_bytes_per_second(again.devices[i]), device_periodic_bytes_per_second(t.devices[i]));
    }
    EXPECT_EQ(known_usb_device(0x045E, 0x02AE), "Kinect v1 camera");
}

TEST(UsbBandwidth, BadDescriptorFilesNameTheField) {
    const auto error_of = [](const std::string& text) -> std::string {
        try {
            parse_usb_topology(ConfigNode(parse_json(text, "usb.json")));
        } catch (const ConfigError& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(error_of(R"({"devices": [{"bus": 1, "vendor": "xyz", "product": "0001", "speed_mbps": 480}]})").find("/devices/0/vendor"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"devices": [{"bus": 1, "vendor": "0001", "product": "0001", "speed_mbps": 0}]})").find("speed_mbps"), std::string::npos);
    EXPECT_NE(
        error_of(
            R"({"devices": [{"bus": 1, "vendor": "0001", "product": "0001", "speed_mbps": 12, "endpoints": [{"interface": 0, "transfer": "warp", "max_packet": 8}]}]})")
            .find("/devices/0/endpoints/0/transfer"),
        std::string::npos);
    EXPECT_NE(
        error_of(
            R"({"devices": [{"bus": 1, "vendor": "0001", "product": "0001", "speed_mbps": 12, "endpoints": [{"interface": 0, "transfer": "bulk", "max_packet": 4096}]}]})")
            .find("max_packet"),
        std::string::npos);
    EXPECT_NE(error_of(R"({"devices": [], "colour": 1})").find("colour"), std::string::npos);
}

TEST(KinectMotor, RequestsAsLibfreenectSendsThem) {
    const KinectControlRequest up = kinect_tilt_request(15);
    EXPECT_EQ(up.request_type, 0x40);
    EXPECT_EQ(up.request, 0x31);
    EXPECT_EQ(up.value, 30);  // degrees doubled
    EXPECT_EQ(kinect_tilt_request(-10).value, static_cast<std::uint16_t>(-20));
    EXPECT_EQ(kinect_tilt_request(90).value, 62);  // clamped to +31
    EXPECT_EQ(kinect_tilt_request(-90).value, static_cast<std::uint16_t>(-62));
    const KinectControlRequest led = kinect_led_request(KinectLed::blink_red_yellow);
    EXPECT_EQ(led.request, 0x06);
    EXPECT_EQ(led.value, 6);
    const KinectControlRequest state = kinect_state_request();
    EXPECT_EQ(state.request_type, 0xC0);
    EXPECT_EQ(state.request, 0x32);
    EXPECT_EQ(state.length, 10);
    EXPECT_EQ(parse_kinect_led("yellow"), KinectLed::yellow);
    EXPECT_FALSE(parse_kinect_led("purple").has_value());
}

TEST(KinectMotor, StateReportDecodes) {
    // Lying level: gravity along -y, 819 counts (1 g); tilted to -5 degrees (-10 half
    // degrees), stopped.
    const std::uint8_t level[10] = {0x00, 0x00, 0x00, 0x05, 0xFC, 0xCD, 0xFF, 0xF6, 0xF6, 0x00};
    std::string error;
    const auto s = parse_kinect_state(level, error);
    ASSERT_TRUE(s) << error;
    EXPECT_EQ(s->accel_counts[0], 5);
    EXPECT_EQ(s->accel_counts[1], -819);
    EXPECT_EQ(s->accel_counts[2], -10);
    EXPECT_NEAR(s->accel_g()[1], -1.0, 1e-9);
    EXPECT_DOUBLE_EQ(s->tilt_deg, -5.0);
    EXPECT_EQ(s->status, KinectTiltStatus::stopped);
    const std::uint8_t moving[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0x80, 0x04};
    EXPECT_EQ(parse_kinect_state(moving, error)->status, KinectTiltStatus::moving);
    EXPECT_FALSE(parse_kinect_state(std::span<const std::uint8_t>(level, 9), error).has_value());
    EXPECT_NE(error.find("10 bytes, got 9"), std::string::npos);
}

TEST(KinectMotor, OpensWhatIsThereAndSaysClearlyWhatIsNot) {
    // Without a Kinect (this machine, CI) the message says what to check; with one attached,
    // its state report reads back as a state.
    try {
        KinectMotor motor;
        const KinectMotorState s = motor.state();
        EXPECT_LE(std::abs(s.tilt_deg), 31.5);
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_TRUE(what.find("045e:02b0") != std::string::npos || what.find("libusb") != std::string::npos) << what;
    }
}
