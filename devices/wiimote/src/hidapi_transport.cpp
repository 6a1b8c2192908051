// The Wii remote over hidapi's hidraw backend. Output reports go out with hid_write, report
// id first: on Bluetooth that is the interrupt channel, the only one a Wii remote Plus
// (-TR) listens to (hid_send_feature_report would use the control channel).
#include <hidapi.h>

#include <cwchar>
#include <mutex>

#include "cave/wiimote/protocol.hpp"
#include "cave/wiimote/wiimote_device.hpp"

namespace cave::wiimote {

namespace {

std::string narrow(const wchar_t* w) {
    if (!w) return "unknown error";
    std::string s;
    for (; *w; ++w) s += (*w < 128) ? static_cast<char>(*w) : '?';
    return s;
}

bool hid_ready(std::string& error) {
    static std::once_flag once;
    static int result = -1;
    std::call_once(once, [] { result = hid_init(); });
    if (result != 0) error = "hidapi could not start (hid_init failed)";
    return result == 0;
}

class HidapiTransport final : public Transport {
public:
    HidapiTransport(hid_device* handle, std::string path, std::string name) : handle_(handle), path_(std::move(path)), name_(std::move(name)) {}
    ~HidapiTransport() override { hid_close(handle_); }
    HidapiTransport(const HidapiTransport&) = delete;
    HidapiTransport& operator=(const HidapiTransport&) = delete;

    bool write(std::span<const std::uint8_t> report, std::string& error) override {
        if (hid_write(handle_, report.data(), report.size()) < 0) {
            error = "hid_write on " + path_ + ": " + narrow(hid_error(handle_));
            return false;
        }
        return true;
    }
    Received read(std::span<std::uint8_t> buffer, Nanoseconds timeout, std::string& error) override {
        const int ms = static_cast<int>(timeout / 1'000'000);
        const int n = hid_read_timeout(handle_, buffer.data(), buffer.size(), ms);
        if (n < 0) {
            error = "hid_read on " + path_ + ": " + narrow(hid_error(handle_));
            return {-1, -1};
        }
        return {n, -1};
    }
    std::string describe() const override { return name_ + " at " + path_; }

private:
    hid_device* handle_;
    std::string path_, name_;
};

}  // namespace

std::unique_ptr<Transport> open_hidapi_transport(const std::string& wanted_path, std::string& error) {
    if (!hid_ready(error)) return nullptr;
    hid_device_info* list = hid_enumerate(vendor_nintendo, 0);
    std::string path, name;
    for (hid_device_info* d = list; d; d = d->next) {
        if (d->product_id != product_rvl_cnt_01 && d->product_id != product_rvl_cnt_01_tr) continue;
        if (!wanted_path.empty() && wanted_path != d->path) continue;
        path = d->path;
        name = d->product_id == product_rvl_cnt_01_tr ? "Wii remote Plus (RVL-CNT-01-TR)" : "Wii remote (RVL-CNT-01)";
        break;
    }
    hid_free_enumeration(list);
    if (path.empty()) {
        error = wanted_path.empty() ? "no Wii remote found (HID vendor 0x057e, product 0x0306 or 0x0330): pair it with "
                                      "bluetoothctl and check /dev/hidraw* permissions (docs/wiimote.md)"
                                    : "no Wii remote at " + wanted_path;
        return nullptr;
    }
    hid_device* h = hid_open_path(path.c_str());
    if (!h) {
        error = "cannot open " + path + " (" + name +
                "): permission denied or in use by the kernel's hid-wiimote driver "
                "(docs/wiimote.md: udev rule, unbinding hid-wiimote)";
        return nullptr;
    }
    hid_set_nonblocking(h, 0);
    return std::make_unique<HidapiTransport>(h, path, name);
}

std::unique_ptr<Device> make_hidapi_wiimote(WiimoteConfig config) {
    const std::string path = config.hid_path;
    return make_wiimote_device(
        std::move(config), [path](std::string& error) { return open_hidapi_transport(path, error); }, false);
}

}  // namespace cave::wiimote
