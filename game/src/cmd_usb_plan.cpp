// cave usb-plan: the machine's USB buses, what each device's periodic endpoints claim of
// them, and which devices to move when a bus is over-committed (the paper's sec. 5.1).
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cave/kinect/kinect_motor.hpp"
#include "cave/kinect/usb_topology.hpp"
#include "cli.hpp"
#include "commands.hpp"

namespace cave {

namespace {

constexpr const char* usb_plan_usage = R"(usage: cave usb-plan [--from FILE] [--save FILE] [--json]

Lists the USB buses (libusb), the devices on each with their speed and the isochronous and
interrupt bandwidth their descriptors claim (per interface its most demanding alternate
setting: what it uses when it streams), each bus's load against its periodic budget (80 %
of a USB 2.0 bus, 90 % of a full-speed one), and warns when a bus is over-committed --
the jitter and lost frames the paper saw with a Kinect v1 (~246 Mbit/s of a USB 2.0 bus's
384) sharing a bus -- with which device to move to which bus.

options:
  --from FILE   plan a saved descriptor set instead of this machine's (--save writes one)
  --save FILE   write the topology as JSON (to plan it elsewhere, or keep with a report)
  --json        {"buses": [{"bus", "speed_mbps", "budget_mbps", "claimed_mbps", "share",
                "over", "devices": [{"port_path", "id", "name", "speed_mbps", "claimed_mbps"}]}],
                "warnings": [...], "suggestions": [...]}
exit status: 0 when every bus fits, 3 when one is over-committed, 1 when the topology
cannot be read.
)";

constexpr const char* kinect_motor_usage = R"(usage: cave kinect-motor [--tilt DEG] [--led COLOR] [--state]

The Kinect v1's motor device (USB 045e:02b0) through libusb: tilt the camera (-31..31
degrees), set the LED (off, green, red, yellow, blink_green, blink_red_yellow), print the
motor's state (tilt angle, status, accelerometer in g). Needs the udev rule of
docs/depth.md to run without root.
)";

double to_mbps(double bytes_per_second) { return bytes_per_second * 8.0 / 1e6; }

}  // namespace

int cmd_usb_plan(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"from", "save"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << usb_plan_usage;
        return 0;
    }
    UsbTopology topology;
    try {
        topology = args.value("from") ? load_usb_topology(*args.value("from")) : enumerate_usb();
    } catch (const std::exception& e) {
        std::cerr << "cave usb-plan: " << e.what() << "\n";
        return 1;
    }
    if (auto save = args.value("save")) {
        std::ofstream f(*save);
        f << usb_topology_json(topology).dump(2) << "\n";
        if (!f) {
            std::cerr << "cave usb-plan: " << *save << ": cannot write\n";
            return 1;
        }
    }
    const UsbPlan plan = plan_usb(topology);
    bool over = false;
    Json out = {{"buses", Json::array()}, {"warnings", plan.warnings}, {"suggestions", plan.suggestions}};
    for (const UsbBusLoad& b : plan.buses) {
        over = over || b.over();
        Json devices = Json::array();
        if (!args.flag("json"))
            std::printf("bus %d: %.0f Mbit/s, periodic %.1f of %.1f Mbit/s (%.0f %%)%s\n", b.bus, b.speed_mbps, to_mbps(b.periodic_bps),
                        to_mbps(b.periodic_budget_bps), 100.0 * b.share(), b.over() ? "  OVER" : "");
        for (std::size_t i : b.devices) {
            const UsbDeviceInfo& d = topology.devices[i];
            char id[16];
            std::snprintf(id, sizeof id, "%04x:%04x", d.vendor, d.product);
            const double claim = device_periodic_bytes_per_second(d);
            devices.push_back({{"port_path", d.port_path}, {"id", id}, {"name", d.name}, {"speed_mbps", d.speed_mbps}, {"claimed_mbps", to_mbps(claim)}});
            if (!args.flag("json"))
                std::printf("  %-10s %s %-32s %7.1f Mbit/s device  %7.1f Mbit/s periodic\n", d.port_path.c_str(), id, d.name.c_str(), d.speed_mbps, to_mbps(claim));
        }
        out["buses"].push_back({{"bus", b.bus}, {"speed_mbps", b.speed_mbps}, {"budget_mbps", to_mbps(b.periodic_budget_bps)},
                                {"claimed_mbps", to_mbps(b.periodic_bps)}, {"share", b.share()}, {"over", b.over()}, {"devices", devices}});
    }
    if (args.flag("json")) {
        std::cout << out.dump(2) << "\n";
    } else {
        if (plan.buses.empty()) std::printf("no USB buses found (libusb sees none on this machine)\n");
        for (const std::string& w : plan.warnings) std::printf("warning: %s\n", w.c_str());
        for (const std::string& s : plan.suggestions) std::printf("suggestion: %s\n", s.c_str());
    }
    return over ? 3 : 0;
}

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
                        s.status == KinectTiltStatus::stopped ? "stopped" : s.status == KinectTiltStatus::moving ? "moving"
                                                                          : s.status == KinectTiltStatus::at_limit ? "at its limit" : "unknown",
                        g[0], g[1], g[2]);
        }
    } catch (const std::runtime_error& e) {
        std::cerr << "cave kinect-motor: " << e.what() << "\n";
        return 1;
    }
    return 0;
}

}  // namespace cave
