// cave kinect-motor: the Kinect v1's tilt, LED and accelerometer over libusb.
#include <cstdio>
#include <iostream>

#include "cave/kinect/kinect_motor.hpp"
#include "cave/options/args.hpp"
#include "cave/tools/tool_commands.hpp"

namespace cave {

namespace {

constexpr const char* kinect_motor_usage = R"(usage: cave kinect-motor [--tilt DEG] [--led COLOR] [--state]

The Kinect v1's motor device (USB 045e:02b0) through libusb: tilt the camera (-31..31
degrees), set the LED (off, green, red, yellow, blink_green, blink_red_yellow), print the
motor's state (tilt angle, status, accelerometer in g). Needs the udev rule of
docs/depth.md to run without root.
)";

}  // namespace

int cmd_kinect_motor(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"tilt", "led"}, {"help", "state"}, 0});
    if (args.flag("help")) {
        std::cout << kinect_motor_usage;
        return 0;
    }
    std::optional<KinectLed> led;
    if (auto l = args.value("led")) {
        led = parse_kinect_led(*l);
        if (!led) throw cli::UsageError("--led expects off, green, red, yellow, blink_green or blink_red_yellow, got '" + *l + "'");
    }
    const double tilt = args.number_or("tilt", 0.0, -kinect_max_tilt_deg, kinect_max_tilt_deg);
    if (!args.value("tilt") && !led && !args.flag("state")) throw cli::UsageError("say what to do: --tilt DEG, --led COLOR or --state");
    try {
        KinectMotor motor;
        if (args.value("tilt")) motor.tilt(tilt);
        if (led) motor.led(*led);
        if (args.flag("state")) {
            const KinectMotorState s = motor.state();
            const auto g = s.accel_g();
            std::printf("tilt %.1f deg (%s), accelerometer (%.3f, %.3f, %.3f) g\n", s.tilt_deg,
                        s.status == KinectTiltStatus::stopped    ? "stopped"
                        : s.status == KinectTiltStatus::moving   ? "moving"
                        : s.status == KinectTiltStatus::at_limit ? "at its limit"
                                                                 : "unknown",
                        g[0], g[1], g[2]);
        }
    } catch (const std::runtime_error& e) {
        std::cerr << "cave kinect-motor: " << e.what() << "\n";
        return 1;
    }
    return 0;
}

}  // namespace cave
