#include "cave/kinect/usb_topology.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace cave {

const char* to_string(UsbTransfer t) {
    switch (t) {
        case UsbTransfer::control: return "control";
        case UsbTransfer::isochronous: return "isochronous";
        case UsbTransfer::bulk: return "bulk";
        case UsbTransfer::interrupt: return "interrupt";
    }
    return "?";
}

std::string known_usb_device(std::uint16_t vendor, std::uint16_t product) {
    struct Known {
        std::uint16_t vendor, product;
        const char* name;
    };
    static const Known known[] = {
        {0x045E, 0x02AE, "Kinect v1 camera"},
        {0x045E, 0x02B0, "Kinect v1 motor"},
        {0x045E, 0x02AD, "Kinect v1 audio"},
        {0x045E, 0x02C2, "Kinect for Windows camera"},
        {0x045E, 0x02D8, "Kinect v2"},
        {0x057E, 0x0306, "Wii remote (USB Bluetooth)"},
        {0x1D27, 0x0600, "PrimeSense / Xtion depth camera"},
        {0x1D27, 0x0601, "PrimeSense / Xtion depth camera"},
        {0x045E, 0x028E, "Xbox 360 controller"},
        {0x0955, 0x7003, "NVIDIA 3D Vision IR emitter"},
    };
    for (const Known& k : known)
        if (k.vendor == vendor && k.product == product) return k.name;
    return "";
}

double periodic_bytes_per_second(const UsbEndpoint& e, double speed_mbps) {
    if (e.transfer != UsbTransfer::isochronous && e.transfer != UsbTransfer::interrupt) return 0.0;
    const int interval = std::clamp<int>(e.interval, 1, 255);
    const double bytes = static_cast<double>(e.max_packet) * std::max<int>(1, e.transactions);
    double period_s;
    if (speed_mbps >= 480.0) {
        period_s = 125e-6 * std::ldexp(1.0, std::min(interval, 16) - 1);  // 2^(bInterval-1) microframes
    } else if (e.transfer == UsbTransfer::isochronous) {
        period_s = 1e-3 * std::ldexp(1.0, std::min(interval, 16) - 1);  // full speed: 2^(bInterval-1) frames
    } else {
        period_s = 1e-3 * interval;  // full/low-speed interrupt: bInterval frames
    }
    return bytes / period_s;
}

double device_periodic_bytes_per_second(const UsbDeviceInfo& d) {
    std::map<std::pair<int, int>, double> per_alt;  // (interface, alt) -> bytes/s
    for (const UsbEndpoint& e : d.endpoints) per_alt[{e.interface, e.alt_setting}] += periodic_bytes_per_second(e, d.speed_mbps);
    std::map<int, double> per_interface;
    for (const auto& [key, bps] : per_alt) per_interface[key.first] = std::max(per_interface[key.first], bps);
    double total = 0;
    for (const auto& [i, bps] : per_interface) total += bps;
    return total;
}

namespace {

double periodic_budget(double speed_mbps) {
    if (speed_mbps >= 5000.0) return 0.9 * speed_mbps * 1e6 * 0.8 / 8.0;  // 8b/10b (USB 3.0) coding, 90 % periodic
    if (speed_mbps >= 480.0) return 0.8 * speed_mbps * 1e6 / 8.0;  // 80 % of each microframe
    return 0.9 * speed_mbps * 1e6 / 8.0;  // 90 % of each frame
}

std::string describe(const UsbDeviceInfo& d) {
    char id[16];
    std::snprintf(id, sizeof id, "%04x:%04x", d.vendor, d.product);
    std::string name = d.name.empty() ? known_usb_device(d.vendor, d.product) : d.name;
    return (name.empty() ? std::string(id) : name + " (" + id + ")") + " at port " + d.port_path;
}

std::string mbps(double bytes_per_second) {
    char s[32];
    std::snprintf(s, sizeof s, "%.1f Mbit/s", bytes_per_second * 8.0 / 1e6);
    return s;
}

}  // namespace

UsbPlan plan_usb(const UsbTopology& t) {
    UsbPlan plan;
    std::map<int, UsbBusLoad> buses;
    for (std::size_t i = 0; i < t.devices.size(); ++i) {
        const UsbDeviceInfo& d = t.devices[i];
        UsbBusLoad& b = buses[d.bus];
        b.bus = d.bus;
        const bool root = d.hub && d.port_path.find('-') == std::string::npos;
        if (root) b.speed_mbps = d.speed_mbps;
        b.devices.push_back(i);
        b.periodic_bps += device_periodic_bytes_per_second(d);
    }
    for (auto& [n, b] : buses) {
        if (b.speed_mbps <= 0)
            for (std::size_t i : b.devices) b.speed_mbps = std::max(b.speed_mbps, t.devices[i].speed_mbps);
        b.periodic_budget_bps = periodic_budget(b.speed_mbps);
        std::stable_sort(b.devices.begin(), b.devices.end(), [&](std::size_t x, std::size_t y) {
            return device_periodic_bytes_per_second(t.devices[x]) > device_periodic_bytes_per_second(t.devices[y]);
        });
        plan.buses.push_back(b);
    }
    // Over-committed buses: move their biggest claims to buses of the same speed with room,
    // largest first, until what stays fits.
    std::vector<double> load;
    for (const UsbBusLoad& b : plan.buses) load.push_back(b.periodic_bps);
    for (std::size_t k = 0; k < plan.buses.size(); ++k) {
        const UsbBusLoad& b = plan.buses[k];
        if (!b.over()) continue;
        char line[256];
        std::snprintf(line, sizeof line, "bus %d (%.0f Mbit/s) is over its periodic budget: %s claimed of %s (%.0f %%)", b.bus, b.speed_mbps,
                      mbps(b.periodic_bps).c_str(), mbps(b.periodic_budget_bps).c_str(), 100.0 * b.share());
        plan.warnings.push_back(line);
        for (std::size_t i : b.devices) {
            if (load[k] <= b.periodic_budget_bps) break;
            const UsbDeviceInfo& d = t.devices[i];
            const double claim = device_periodic_bytes_per_second(d);
            if (claim <= 0) break;
            std::optional<std::size_t> target;
            for (std::size_t m = 0; m < plan.buses.size(); ++m) {
                const UsbBusLoad& o = plan.buses[m];
                if (m == k || o.speed_mbps != b.speed_mbps) continue;  // a USB 2.0 device lands on a USB 2.0 bus
                if (load[m] + claim <= o.periodic_budget_bps && (!target || load[m] < load[*target])) target = m;
            }
            if (target) {
                load[k] -= claim;
                load[*target] += claim;
                plan.suggestions.push_back("move " + describe(d) + " (" + mbps(claim) + ") to a port of bus " +
                                           std::to_string(plan.buses[*target].bus) + " (" +
                                           mbps(plan.buses[*target].periodic_budget_bps - load[*target] + claim) + " free)");
            } else {
                plan.suggestions.push_back("no other bus has room for " + describe(d) + " (" + mbps(claim) +
                                           "): add a USB controller (a PCIe card is a bus of its own) or use fewer devices at once");
                load[k] -= claim;  // counted as handled: one suggestion per device
            }
        }
    }
    return plan;
}

Json usb_topology_json(const UsbTopology& t) {
    Json devices = Json::array();
    for (const UsbDeviceInfo& d : t.devices) {
        char vid[8], pid[8];
        std::snprintf(vid, sizeof vid, "%04x", d.vendor);
        std::snprintf(pid, sizeof pid, "%04x", d.product);
        Json endpoints = Json::array();
        for (const UsbEndpoint& e : d.endpoints) {
            char address[8];
            std::snprintf(address, sizeof address, "0x%02x", e.address);
            endpoints.push_back({{"interface", e.interface},
                                 {"alt", e.alt_setting},
                                 {"address", address},
                                 {"transfer", to_string(e.transfer)},
                                 {"max_packet", e.max_packet},
                                 {"transactions", e.transactions},
                                 {"interval", e.interval}});
        }
        devices.push_back({{"bus", d.bus},
                           {"port_path", d.port_path},
                           {"vendor", vid},
                           {"product", pid},
                           {"name", d.name},
                           {"speed_mbps", d.speed_mbps},
                           {"hub", d.hub},
                           {"endpoints", endpoints}});
    }
    return {{"format", "cave-usb-topology 1"}, {"devices", devices}};
}

namespace {

std::uint16_t hex16(const ConfigNode& n) {
    const std::string s = n.as_string();
    char* end = nullptr;
    const unsigned long v = std::strtoul(s.c_str(), &end, 16);
    if (s.empty() || *end != '\0' || v > 0xFFFF) n.fail_expected("a 4-digit hex id such as \"045e\"");
    return static_cast<std::uint16_t>(v);
}

std::uint8_t small(const ConfigNode& n, std::uint32_t max) {
    const std::uint32_t v = n.as_uint32();
    if (v > max) n.fail("must be at most " + std::to_string(max));
    return static_cast<std::uint8_t>(v);
}

}  // namespace

UsbTopology parse_usb_topology(const ConfigNode& root) {
    root.expect_object();
    root.expect_only({"format", "devices"});
    UsbTopology t;
    for (const ConfigNode& d : root["devices"].expect_array().elements()) {
        d.expect_only({"bus", "port_path", "vendor", "product", "name", "speed_mbps", "hub", "endpoints"});
        UsbDeviceInfo info;
        info.bus = static_cast<int>(d.get<std::uint32_t>("bus"));
        info.port_path = d.get_or<std::string>("port_path", std::to_string(info.bus));
        info.vendor = hex16(d["vendor"]);
        info.product = hex16(d["product"]);
        info.name = d.get_or<std::string>("name", "");
        info.speed_mbps = d.get<double>("speed_mbps");
        if (!(info.speed_mbps > 0)) d["speed_mbps"].fail("must be positive (1.5, 12, 480, 5000, ...)");
        info.hub = d.get_or("hub", false);
        if (auto eps = d.find("endpoints")) {
            for (const ConfigNode& e : eps->expect_array().elements()) {
                e.expect_only({"interface", "alt", "address", "transfer", "max_packet", "transactions", "interval"});
                UsbEndpoint ep;
                ep.interface = small(e["interface"], 255);
                ep.alt_setting = static_cast<std::uint8_t>(e.find("alt") ? small(*e.find("alt"), 255) : 0);
                const std::string address = e.get_or<std::string>("address", "0x81");
                ep.address = static_cast<std::uint8_t>(std::strtoul(address.c_str(), nullptr, 16));
                const std::string transfer = e.get<std::string>("transfer");
                if (transfer == "control") ep.transfer = UsbTransfer::control;
                else if (transfer == "isochronous") ep.transfer = UsbTransfer::isochronous;
                else if (transfer == "bulk") ep.transfer = UsbTransfer::bulk;
                else if (transfer == "interrupt") ep.transfer = UsbTransfer::interrupt;
                else e["transfer"].fail_expected("control, isochronous, bulk or interrupt");
                const std::uint32_t mp = e.get<std::uint32_t>("max_packet");
                if (mp > 2047) e["max_packet"].fail("must be at most 2047 (wMaxPacketSize bits 0-10)");
                ep.max_packet = static_cast<std::uint16_t>(mp);
                ep.transactions = static_cast<std::uint8_t>(e.find("transactions") ? small(*e.find("transactions"), 48) : 1);
                if (ep.transactions == 0) e["transactions"].fail("must be at least 1");
                ep.interval = static_cast<std::uint8_t>(e.find("interval") ? small(*e.find("interval"), 255) : 1);
                info.endpoints.push_back(ep);
            }
        }
        t.devices.push_back(std::move(info));
    }
    return t;
}

UsbTopology load_usb_topology(const std::filesystem::path& path) {
    const JsonDocument doc = load_json_file(path);
    return parse_usb_topology(ConfigNode(doc));
}

}  // namespace cave
