#include "cave/kinect/kinect_motor.hpp"

#include <libusb.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cave {

std::optional<KinectLed> parse_kinect_led(const std::string& name) {
    if (name == "off") return KinectLed::off;
    if (name == "green") return KinectLed::green;
    if (name == "red") return KinectLed::red;
    if (name == "yellow") return KinectLed::yellow;
    if (name == "blink_green") return KinectLed::blink_green;
    if (name == "blink_red_yellow") return KinectLed::blink_red_yellow;
    return std::nullopt;
}

KinectControlRequest kinect_tilt_request(double degrees) {
    const double clamped = std::clamp(degrees, -double{kinect_max_tilt_deg}, double{kinect_max_tilt_deg});
    const auto value = static_cast<std::int16_t>(std::lround(clamped) * 2);  // whole degrees, sent doubled
    return {0x40, 0x31, static_cast<std::uint16_t>(value), 0, 0};
}

KinectControlRequest kinect_led_request(KinectLed led) { return {0x40, 0x06, static_cast<std::uint16_t>(led), 0, 0}; }

KinectControlRequest kinect_state_request() { return {0xC0, 0x32, 0, 0, 10}; }

std::optional<KinectMotorState> parse_kinect_state(std::span<const std::uint8_t> r, std::string& error) {
    if (r.size() != 10) {
        error = "a Kinect motor state report is 10 bytes, got " + std::to_string(r.size());
        return std::nullopt;
    }
    KinectMotorState s;
    for (int i = 0; i < 3; ++i)
        s.accel_counts[static_cast<std::size_t>(i)] =
            static_cast<std::int16_t>((r[static_cast<std::size_t>(2 + 2 * i)] << 8) | r[static_cast<std::size_t>(3 + 2 * i)]);
    const auto half_degrees = static_cast<std::int8_t>(r[8]);
    s.tilt_deg = half_degrees == -128 ? 0.0 : half_degrees / 2.0;  // -128: the angle is not known (moving)
    switch (r[9]) {
        case 0: s.status = KinectTiltStatus::stopped; break;
        case 1: s.status = KinectTiltStatus::at_limit; break;
        case 4: s.status = KinectTiltStatus::moving; break;
        default: s.status = KinectTiltStatus::unknown; break;
    }
    return s;
}

struct KinectMotor::Usb {
    libusb_context* ctx = nullptr;
    libusb_device_handle* handle = nullptr;
};

KinectMotor::KinectMotor(int index) : usb_(std::make_unique<Usb>()) {
    if (const int rc = libusb_init(&usb_->ctx); rc != 0) throw std::runtime_error(std::string("libusb cannot start: ") + libusb_error_name(rc));
    libusb_device** list = nullptr;
    const ssize_t n = libusb_get_device_list(usb_->ctx, &list);
    int seen = 0, rc = LIBUSB_ERROR_NO_DEVICE;
    for (ssize_t i = 0; i < n && !usb_->handle; ++i) {
        libusb_device_descriptor dd{};
        if (libusb_get_device_descriptor(list[i], &dd) != 0 || dd.idVendor != kinect_vendor || dd.idProduct != kinect_motor_product) continue;
        if (seen++ != index) continue;
        rc = libusb_open(list[i], &usb_->handle);
        if (rc == 0) {
            rc = libusb_claim_interface(usb_->handle, 0);
            if (rc != 0) libusb_close(usb_->handle), usb_->handle = nullptr;
        }
    }
    if (list) libusb_free_device_list(list, 1);
    if (usb_->handle) return;
    libusb_exit(usb_->ctx);
    usb_->ctx = nullptr;
    if (rc == LIBUSB_ERROR_ACCESS)
        throw std::runtime_error(
            "the Kinect motor (045e:02b0) is there but this user may not open it: install the udev rule in docs/depth.md "
            "(SUBSYSTEM==\"usb\", ATTR{idVendor}==\"045e\", ATTR{idProduct}==\"02b0\", MODE=\"0660\", GROUP=\"plugdev\")");
    if (rc == LIBUSB_ERROR_BUSY)
        throw std::runtime_error("the Kinect motor (045e:02b0) is busy: another program (libfreenect, a kernel driver) has claimed it");
    throw std::runtime_error(seen == 0 ? "no Kinect v1 motor (USB 045e:02b0) found: is the Kinect plugged in and powered (its own 12 V supply)?"
                                       : "Kinect motor " + std::to_string(index) + " not found (" + std::to_string(seen) + " present)");
}

KinectMotor::~KinectMotor() {
    if (usb_->handle) {
        libusb_release_interface(usb_->handle, 0);
        libusb_close(usb_->handle);
    }
    if (usb_->ctx) libusb_exit(usb_->ctx);
}

void KinectMotor::send(const KinectControlRequest& r, std::span<std::uint8_t> data) {
    const int rc = libusb_control_transfer(usb_->handle, r.request_type, r.request, r.value, r.index, data.data(), r.length, 1000);
    if (rc < 0) throw std::runtime_error(std::string("Kinect motor: control transfer failed: ") + libusb_error_name(rc));
    if (static_cast<std::uint16_t>(rc) != r.length)
        throw std::runtime_error("Kinect motor: " + std::to_string(rc) + " bytes instead of " + std::to_string(r.length));
}

void KinectMotor::tilt(double degrees) { send(kinect_tilt_request(degrees), {}); }
void KinectMotor::led(KinectLed led) { send(kinect_led_request(led), {}); }

KinectMotorState KinectMotor::state() {
    std::array<std::uint8_t, 10> buf{};
    send(kinect_state_request(), buf);
    std::string error;
    auto s = parse_kinect_state(buf, error);
    if (!s) throw std::runtime_error("Kinect motor: " + error);
    return *s;
}

}  // namespace cave
