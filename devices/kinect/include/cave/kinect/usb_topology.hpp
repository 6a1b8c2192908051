#pragma once
// USB buses, the devices on them, and what their periodic endpoints claim of each bus --
// the paper's open problem (sec. 5.1: "the USB bandwidth is exhausted when many devices
// share the computer": a Kinect v1 alone takes ~64 % of a USB 2.0 bus's periodic share).
//
// Periodic (isochronous and interrupt) transfers are reserved per (micro)frame: a USB 2.0
// host gives them at most 80 % of each 125 us microframe (USB 2.0 sec. 5.6.4), a
// full-speed one 90 % of each 1 ms frame; what does not fit is refused or, with some
// drivers, starved -- the jitter the paper saw. An interface's claim is its most demanding
// alternate setting (what it switches to when it streams).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cave/core/config.hpp"

namespace cave {

enum class UsbTransfer : std::uint8_t { control, isochronous, bulk, interrupt };
const char* to_string(UsbTransfer t);

struct UsbEndpoint {
    std::uint8_t interface = 0, alt_setting = 0;
    std::uint8_t address = 0;  // bit 7 set: IN
    UsbTransfer transfer = UsbTransfer::bulk;
    std::uint16_t max_packet = 0;  // wMaxPacketSize bits 0-10
    std::uint8_t transactions = 1;  // per (micro)frame: 1 + wMaxPacketSize bits 11-12 (high-speed), or SuperSpeed burst x mult
    std::uint8_t interval = 1;  // bInterval as in the descriptor
};

struct UsbDeviceInfo {
    int bus = 0;
    std::string port_path;  // "1-2.3": bus, then the ports from the root; "1" for a root hub
    std::uint16_t vendor = 0, product = 0;
    std::string name;  // the product string when readable, else a known name, else ""
    double speed_mbps = 0;  // 1.5, 12, 480, 5000, 10000; 0 unknown
    bool hub = false;
    std::vector<UsbEndpoint> endpoints;
};

struct UsbTopology {
    std::vector<UsbDeviceInfo> devices;
};

// Bytes per second an endpoint reserves on a bus of the device's speed; 0 for control and bulk.
double periodic_bytes_per_second(const UsbEndpoint& e, double device_speed_mbps);
// A device's claim: per interface, its most demanding alternate setting, summed.
double device_periodic_bytes_per_second(const UsbDeviceInfo& d);

struct UsbBusLoad {
    int bus = 0;
    double speed_mbps = 0;  // the root hub's
    double periodic_budget_bps = 0;  // bytes per second periodic transfers may use
    double periodic_bps = 0;  // what its devices claim
    std::vector<std::size_t> devices;  // indices into the topology, by claim, largest first
    double share() const { return periodic_budget_bps > 0 ? periodic_bps / periodic_budget_bps : 0.0; }
    bool over() const { return periodic_bps > periodic_budget_bps; }
};

struct UsbPlan {
    std::vector<UsbBusLoad> buses;
    std::vector<std::string> warnings;  // one per over-committed bus
    std::vector<std::string> suggestions;  // which device to move where
};

UsbPlan plan_usb(const UsbTopology& topology);

// The topology as JSON, as `cave usb-plan --save` writes it and --from reads it.
Json usb_topology_json(const UsbTopology& t);
UsbTopology parse_usb_topology(const ConfigNode& root);
UsbTopology load_usb_topology(const std::filesystem::path& path);

// The machine's USB devices through libusb (descriptors only: nothing is opened except
// to read product strings where permissions allow). Throws std::runtime_error when libusb
// cannot start (no USB on this machine).
UsbTopology enumerate_usb();

// Names for devices this project cares about: "Kinect v1 camera" (045e:02ae), ... or "".
std::string known_usb_device(std::uint16_t vendor, std::uint16_t product);

}  // namespace cave
