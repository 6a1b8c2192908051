// The live half of the USB topology: libusb's device list and descriptors.
#include <libusb.h>

#include <stdexcept>

#include "cave/kinect/usb_topology.hpp"

namespace cave {

namespace {

double speed_of(int s) {
    switch (s) {
        case LIBUSB_SPEED_LOW: return 1.5;
        case LIBUSB_SPEED_FULL: return 12.0;
        case LIBUSB_SPEED_HIGH: return 480.0;
        case LIBUSB_SPEED_SUPER: return 5000.0;
        case LIBUSB_SPEED_SUPER_PLUS: return 10000.0;
        default: return 0.0;
    }
}

}  // namespace

UsbTopology enumerate_usb() {
    libusb_context* ctx = nullptr;
    if (const int rc = libusb_init(&ctx); rc != 0) throw std::runtime_error(std::string("libusb cannot start: ") + libusb_error_name(rc));
    UsbTopology t;
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(ctx, &list);
    for (ssize_t i = 0; i < n; ++i) {
        libusb_device* dev = list[i];
        UsbDeviceInfo d;
        d.bus = libusb_get_bus_number(dev);
        std::uint8_t ports[8];
        const int np = libusb_get_port_numbers(dev, ports, sizeof ports);
        d.port_path = std::to_string(d.bus);
        for (int p = 0; p < np; ++p) d.port_path += (p == 0 ? "-" : ".") + std::to_string(ports[p]);
        d.speed_mbps = speed_of(libusb_get_device_speed(dev));
        libusb_device_descriptor dd{};
        if (libusb_get_device_descriptor(dev, &dd) != 0) continue;
        d.vendor = dd.idVendor, d.product = dd.idProduct;
        d.hub = dd.bDeviceClass == LIBUSB_CLASS_HUB;
        libusb_config_descriptor* cfg = nullptr;
        if (libusb_get_active_config_descriptor(dev, &cfg) != 0 && libusb_get_config_descriptor(dev, 0, &cfg) != 0) cfg = nullptr;
        if (cfg) {
            for (int k = 0; k < cfg->bNumInterfaces; ++k) {
                const libusb_interface& itf = cfg->interface[k];
                for (int a = 0; a < itf.num_altsetting; ++a) {
                    const libusb_interface_descriptor& alt = itf.altsetting[a];
                    for (int e = 0; e < alt.bNumEndpoints; ++e) {
                        const libusb_endpoint_descriptor& ep = alt.endpoint[e];
                        UsbEndpoint out;
                        out.interface = alt.bInterfaceNumber, out.alt_setting = alt.bAlternateSetting, out.address = ep.bEndpointAddress;
                        out.transfer = static_cast<UsbTransfer>(ep.bmAttributes & 0x3);
                        out.max_packet = static_cast<std::uint16_t>(ep.wMaxPacketSize & 0x7FF);
                        out.transactions = static_cast<std::uint8_t>(((ep.wMaxPacketSize >> 11) & 0x3) + 1);
                        out.interval = ep.bInterval;
                        if (d.speed_mbps >= 5000.0) {
                            libusb_ss_endpoint_companion_descriptor* ss = nullptr;
                            if (libusb_get_ss_endpoint_companion_descriptor(ctx, &ep, &ss) == 0 && ss) {
                                const int mult = out.transfer == UsbTransfer::isochronous ? (ss->bmAttributes & 0x3) + 1 : 1;
                                out.transactions = static_cast<std::uint8_t>((ss->bMaxBurst + 1) * mult);
                                libusb_free_ss_endpoint_companion_descriptor(ss);
                            }
                        }
                        d.endpoints.push_back(out);
                    }
                }
            }
            libusb_free_config_descriptor(cfg);
        }
        // The product string needs the device opened, which permissions often refuse: then
        // the known name (or the ids) will do.
        if (dd.iProduct) {
            libusb_device_handle* h = nullptr;
            if (libusb_open(dev, &h) == 0) {
                unsigned char name[128];
                const int len = libusb_get_string_descriptor_ascii(h, dd.iProduct, name, sizeof name);
                if (len > 0) d.name.assign(reinterpret_cast<const char*>(name), static_cast<std::size_t>(len));
                libusb_close(h);
            }
        }
        if (d.name.empty()) d.name = known_usb_device(d.vendor, d.product);
        t.devices.push_back(std::move(d));
    }
    if (list) libusb_free_device_list(list, 1);
    libusb_exit(ctx);
    return t;
}

}  // namespace cave
