// cave usb-plan: the machine's USB buses, what each device's periodic endpoints claim of
// them, and which devices to move when a bus is over-committed (the paper's sec. 5.1).
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cave/kinect/usb_topology.hpp"
#include "cave/options/args.hpp"
#include "cave/tools/tool_commands.hpp"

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
            devices.push_back(
                {{"port_path", d.port_path}, {"id", id}, {"name", d.name}, {"speed_mbps", d.speed_mbps}, {"claimed_mbps", to_mbps(claim)}});
            if (!args.flag("json"))
                std::printf("  %-10s %s %-32s %7.1f Mbit/s device  %7.1f Mbit/s periodic\n", d.port_path.c_str(), id, d.name.c_str(), d.speed_mbps,
                            to_mbps(claim));
        }
        out["buses"].push_back({{"bus", b.bus},
                                {"speed_mbps", b.speed_mbps},
                                {"budget_mbps", to_mbps(b.periodic_budget_bps)},
                                {"claimed_mbps", to_mbps(b.periodic_bps)},
                                {"share", b.share()},
                                {"over", b.over()},
                                {"devices", devices}});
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

}  // namespace cave
