#pragma once
// The Kinect v1's motor device (USB 045e:02b0): tilt (+-31 degrees), the LED and the
// accelerometer, all over vendor control transfers (as libfreenect's tilt.c documents
// them). The requests and the state report are pure code; KinectMotor sends them through
// libusb and says plainly why when it cannot (no such device, no permission -- see the udev
// rule in docs/depth.md -- or the device busy with another driver).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace cave {

inline constexpr std::uint16_t kinect_vendor = 0x045E, kinect_motor_product = 0x02B0;
inline constexpr int kinect_max_tilt_deg = 31;
inline constexpr double kinect_counts_per_g = 819.0;

struct KinectControlRequest {
    std::uint8_t request_type;  // 0x40 vendor out, 0xC0 vendor in
    std::uint8_t request;
    std::uint16_t value, index, length;
};

enum class KinectLed : std::uint8_t { off = 0, green = 1, red = 2, yellow = 3, blink_green = 4, blink_red_yellow = 6 };
std::optional<KinectLed> parse_kinect_led(const std::string& name);  // "off", "green", "red", "yellow", "blink_green", "blink_red_yellow"

// Tilt to `degrees`: clamped to +-31, rounded to whole degrees, sent doubled (wValue).
KinectControlRequest kinect_tilt_request(double degrees);
KinectControlRequest kinect_led_request(KinectLed led);
KinectControlRequest kinect_state_request();  // 10 bytes back

enum class KinectTiltStatus : std::uint8_t { stopped = 0, at_limit = 1, moving = 4, unknown = 255 };

struct KinectMotorState {
    std::array<std::int16_t, 3> accel_counts{};  // x, y, z; 819 counts per g
    double tilt_deg = 0;  // the motor's angle, half-degree steps
    KinectTiltStatus status = KinectTiltStatus::unknown;
    std::array<double, 3> accel_g() const {
        return {accel_counts[0] / kinect_counts_per_g, accel_counts[1] / kinect_counts_per_g, accel_counts[2] / kinect_counts_per_g};
    }
};

// The 10-byte state report; nullopt (with why) when it is not one.
std::optional<KinectMotorState> parse_kinect_state(std::span<const std::uint8_t> report, std::string& error);

class KinectMotor {
public:
    // Opens the first (or `index`-th) Kinect motor. Throws std::runtime_error with a message
    // a user can act on.
    explicit KinectMotor(int index = 0);
    ~KinectMotor();
    KinectMotor(const KinectMotor&) = delete;
    KinectMotor& operator=(const KinectMotor&) = delete;

    void tilt(double degrees);
    void led(KinectLed led);
    KinectMotorState state();

private:
    void send(const KinectControlRequest& r, std::span<std::uint8_t> data);
    struct Usb;
    std::unique_ptr<Usb> usb_;
};

}  // namespace cave
