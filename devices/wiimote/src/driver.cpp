#include "cave/wiimote/driver.hpp"

#include <cstdio>

namespace cave::wiimote {

namespace {
std::string hex24(std::uint32_t a) {
    char b[16];
    std::snprintf(b, sizeof b, "0x%06x", a);
    return b;
}
}  // namespace

const char* to_string(DriverState s) {
    switch (s) {
        case DriverState::idle: return "idle";
        case DriverState::handshake: return "handshake";
        case DriverState::streaming: return "streaming";
        case DriverState::lost: return "lost";
    }
    return "?";
}

Driver::Driver(Transport& transport, DriverConfig config) : transport_(transport), config_(config) {
    if (!data_layout(config_.reporting_mode) || config_.reporting_mode > in_buttons_accel_ir10_ext6)
        throw std::invalid_argument("Wii remote reporting mode must be 0x30..0x37, got " + std::to_string(config_.reporting_mode));
    (void)ir_sensitivity(config_.ir_sensitivity);  // validates 1..5
}

void Driver::start(Nanoseconds now) {
    queue_.clear();
    waiting_ = false;
    error_.clear();
    warnings_.clear();
    have_status_ = false;
    nunchuk_ready_ = false;
    state_ = DriverState::handshake;
    last_report_ = now;
    Request r;
    r.report = make_status_request(rumble_);
    r.purpose = Purpose::status;
    r.wait = Request::Wait::status;
    r.what = "status request";
    queue_.push_back(std::move(r));
    pump(now);
}

void Driver::queue_write(Memory space, std::uint32_t address, std::vector<std::uint8_t> data, Purpose p) {
    Request r;
    r.report = make_write(space, address, data, rumble_);
    r.purpose = p;
    r.wait = Request::Wait::ack;
    r.what = "write to " + hex24(address);
    queue_.push_back(std::move(r));
}

Driver::Request Driver::read_request(Memory space, std::uint32_t address, std::uint16_t size, Purpose p, bool rumble) {
    Request r;
    r.report = make_read(space, address, size, rumble);
    r.purpose = p;
    r.wait = Request::Wait::read;
    r.size = size;
    r.what = "read of " + hex24(address);
    return r;
}

void Driver::queue_read(Memory space, std::uint32_t address, std::uint16_t size, Purpose p) {
    queue_.push_back(read_request(space, address, size, p, rumble_));
}

void Driver::read_next(Memory space, std::uint32_t address, std::uint16_t size, Purpose p) {
    queue_.insert(queue_.begin() + 1, read_request(space, address, size, p, rumble_));
}

void Driver::queue_mode() {
    Request r;
    r.report = make_reporting_mode(config_.reporting_mode, true, rumble_);
    r.purpose = Purpose::mode;
    queue_.push_back(std::move(r));
}

void Driver::queue_ir_init() {
    // WiiBrew's sequence: both enables, control 0x08, the two sensitivity blocks, the mode
    // that matches the data report, control 0x08 again -- each write acked.
    queue_.push_back({make_ir_enable(out_ir_enable, true, rumble_), Purpose::none, Request::Wait::nothing, 0, "IR enable"});
    queue_.push_back({make_ir_enable(out_ir_enable_2, true, rumble_), Purpose::none, Request::Wait::nothing, 0, "IR enable 2"});
    const IrSensitivity s = ir_sensitivity(config_.ir_sensitivity);
    queue_write(Memory::registers, reg_ir_control, {0x08}, Purpose::ir_write);
    queue_write(Memory::registers, reg_ir_block1, {s.block1.begin(), s.block1.end()}, Purpose::ir_write);
    queue_write(Memory::registers, reg_ir_block2, {s.block2.begin(), s.block2.end()}, Purpose::ir_write);
    queue_write(Memory::registers, reg_ir_mode, {ir_mode_for_report(config_.reporting_mode)}, Purpose::ir_write);
    queue_write(Memory::registers, reg_ir_control, {0x08}, Purpose::ir_write);
}

void Driver::queue_extension_init() {
    nunchuk_ready_ = false;
    // The "new way": unencrypted, works for every extension.
    queue_write(Memory::registers, reg_ext_init1, {0x55}, Purpose::ext_init);
    queue_write(Memory::registers, reg_ext_init2, {0x00}, Purpose::ext_init);
    queue_read(Memory::registers, reg_ext_id, 6, Purpose::ext_id);
}

void Driver::queue_handshake_after_status() {
    queue_read(Memory::eeprom, eeprom_accel_calibration, 10, Purpose::accel_calibration);
    queue_.push_back({make_leds(config_.leds, rumble_), Purpose::none, Request::Wait::nothing, 0, "LEDs"});
    if (ir_mode_for_report(config_.reporting_mode)) queue_ir_init();
    if (status_.extension) queue_extension_init();
    queue_mode();
}

void Driver::send(const Request& r, Nanoseconds now) {
    std::string why;
    if (!transport_.write(r.report, why)) return fail("cannot send the " + r.what + ": " + why);
    if (r.wait != Request::Wait::nothing) {
        waiting_ = true;
        deadline_ = now + config_.reply_timeout;
        read_data_.clear();
    }
}

void Driver::pump(Nanoseconds now) {
    while (state_ != DriverState::lost && !waiting_ && !queue_.empty()) {
        attempt_ = 1;
        send(queue_.front(), now);
        if (!waiting_ && state_ != DriverState::lost) queue_.pop_front();
    }
    if (state_ == DriverState::handshake && !waiting_ && queue_.empty()) {
        state_ = DriverState::streaming;
        last_report_ = now;
    }
}

void Driver::complete(Nanoseconds now) {
    waiting_ = false;
    queue_.pop_front();
    pump(now);
}

void Driver::fail(const std::string& why) {
    state_ = DriverState::lost;
    error_ = why;
    waiting_ = false;
    queue_.clear();
}

void Driver::set_rumble(bool on, Nanoseconds now) {
    rumble_ = on;
    std::string why;
    if (!transport_.write(make_rumble(on), why)) fail("cannot send rumble: " + why);
    (void)now;
}

void Driver::on_status(const StatusBits& s, Nanoseconds now) {
    const bool extension_changed = have_status_ && s.extension != status_.extension;
    if (s.battery_low && !status_.battery_low) warnings_.push_back("battery low");
    status_ = s;
    have_status_ = true;
    status_changed_ = true;
    if (waiting_ && queue_.front().wait == Request::Wait::status) {
        queue_handshake_after_status();
        return complete(now);
    }
    // Unsolicited: the remote stops its data reports until the mode is set again.
    ++counters_.unsolicited_status;
    if (extension_changed) {
        if (s.extension) queue_extension_init();
        else nunchuk_ready_ = false;
    }
    queue_mode();
    if (state_ == DriverState::streaming) state_ = DriverState::handshake;
    pump(now);
}

void Driver::on_read(const ReadReply& r, Nanoseconds now) {
    if (!waiting_ || queue_.front().wait != Request::Wait::read) return;  // a stray reply
    const Request& req = queue_.front();
    if (r.error != 0) {
        const Purpose p = req.purpose;
        const std::string what = req.what;
        if (p == Purpose::accel_calibration) {
            read_next(Memory::eeprom, eeprom_accel_calibration_copy, 10, Purpose::accel_calibration_copy);
        } else if (p == Purpose::ext_id || p == Purpose::ext_calibration) {
            warnings_.push_back("extension did not answer the " + what + " (error " + std::to_string(r.error) + "); no Nunchuk");
        } else {
            warnings_.push_back(what + " failed with error " + std::to_string(r.error));
        }
        return complete(now);
    }
    for (std::uint8_t i = 0; i < r.size && read_data_.size() < req.size; ++i) read_data_.push_back(r.data[i]);
    if (read_data_.size() < req.size) return;  // more 16-byte replies to come
    std::string why;
    switch (req.purpose) {
        case Purpose::accel_calibration:
        case Purpose::accel_calibration_copy:
            if (auto c = decode_accel_calibration(read_data_, &why)) {
                accel_cal_ = *c;
            } else if (req.purpose == Purpose::accel_calibration) {
                warnings_.push_back(why + "; trying the copy at 0x20");
                read_next(Memory::eeprom, eeprom_accel_calibration_copy, 10, Purpose::accel_calibration_copy);
            } else {
                warnings_.push_back(why + "; using nominal accelerometer calibration");
            }
            break;
        case Purpose::ext_id:
            if (std::equal(nunchuk_id.begin(), nunchuk_id.end(), read_data_.begin())) {
                read_next(Memory::registers, reg_ext_calibration, 16, Purpose::ext_calibration);
            } else {
                warnings_.push_back("extension " + to_hex(read_data_) + " is not a Nunchuk; ignored");
            }
            break;
        case Purpose::ext_calibration:
            if (auto c = decode_nunchuk_calibration(read_data_, &why)) {
                nunchuk_cal_ = *c;
            } else {
                warnings_.push_back(why + "; using nominal Nunchuk calibration");  // common on third-party Nunchuks
                nunchuk_cal_ = NunchukCalibration{};
            }
            nunchuk_ready_ = true;
            break;
        default: break;
    }
    complete(now);
}

void Driver::on_ack(const AckReply& a, Nanoseconds now) {
    if (a.error != 0) ++counters_.error_acks;
    if (!waiting_ || queue_.front().wait != Request::Wait::ack || a.report != out_write_memory) return;
    const Request& req = queue_.front();
    if (a.error != 0) {
        if (req.purpose == Purpose::ext_init) {
            // The extension went away (error 7) between the status report and the init.
            warnings_.push_back("extension init refused (error " + std::to_string(a.error) + "); no Nunchuk");
            while (queue_.size() > 1 && (queue_[1].purpose == Purpose::ext_init || queue_[1].purpose == Purpose::ext_id))
                queue_.erase(queue_.begin() + 1);
        } else {
            return fail("IR camera init: the " + req.what + " was refused (error " + std::to_string(a.error) + ")");
        }
    }
    complete(now);
}

RemoteFrame Driver::decode(const Report& r, Nanoseconds now) const {
    RemoteFrame f;
    f.time = now;
    f.buttons = r.buttons;
    if (r.accel) {
        f.accel_raw = r.accel;
        const auto g = accel_cal_.to_g(*r.accel);
        f.accel_g = {g[0], g[1], g[2]};
    }
    f.ir = r.ir;
    f.ir_format = r.ir_format;
    if (nunchuk_ready_ && r.ext_size >= 6) {
        const NunchukRaw n = decode_nunchuk(std::span<const std::uint8_t, 6>(r.ext.data(), 6));
        const auto s = nunchuk_cal_.stick(n.stick_x, n.stick_y);
        const auto g = nunchuk_cal_.to_g(n.accel);
        f.nunchuk = true;
        f.stick = {s[0], s[1]};
        f.nunchuk_accel_g = {g[0], g[1], g[2]};
        f.c = n.c, f.z = n.z;
    }
    return f;
}

std::optional<RemoteFrame> Driver::on_report(std::span<const std::uint8_t> bytes, Nanoseconds now) {
    const ParseResult p = parse_input_report(bytes);
    if (!p.ok) {
        ++counters_.rejected;
        return std::nullopt;
    }
    ++counters_.reports;
    last_report_ = now;
    const Report& r = p.report;
    if (state_ == DriverState::lost || state_ == DriverState::idle) return std::nullopt;
    if (r.status) on_status(*r.status, now);
    else if (r.read) on_read(*r.read, now);
    else if (r.ack) on_ack(*r.ack, now);
    else if (r.is_data()) {
        ++counters_.data_reports;
        return decode(r, now);
    }
    return std::nullopt;
}

void Driver::tick(Nanoseconds now) {
    if (state_ == DriverState::lost || state_ == DriverState::idle) return;
    if (waiting_ && now > deadline_) {
        if (attempt_ < config_.attempts) {
            ++attempt_;
            ++counters_.retries;
            const Request& r = queue_.front();
            std::string why;
            if (!transport_.write(r.report, why)) return fail("cannot send the " + r.what + ": " + why);
            deadline_ = now + config_.reply_timeout;
            read_data_.clear();
        } else {
            return fail("no reply to the " + queue_.front().what + " after " + std::to_string(config_.attempts) + " tries");
        }
    }
    if (state_ == DriverState::streaming && now - last_report_ > config_.data_timeout)
        fail("no report from the Wii remote for " + std::to_string(ns_to_seconds(now - last_report_)).substr(0, 4) + " s");
}

}  // namespace cave::wiimote
