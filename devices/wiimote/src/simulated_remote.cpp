#include "cave/wiimote/simulated_remote.hpp"

#include <algorithm>
#include <cmath>

namespace cave::wiimote {

namespace {

constexpr std::size_t eeprom_size = 0x1700;  // the readable user EEPROM (the dump's contiguous part)
constexpr std::uint8_t err_ok = 0, err_no_extension = 7, err_no_memory = 8;

std::uint32_t address_of(std::span<const std::uint8_t> r) { return static_cast<std::uint32_t>((r[2] << 16) | (r[3] << 8) | r[4]); }

}  // namespace

quat aim_orientation(vec3 direction) {
    // Body y along the direction, body z as close to world up as the direction allows.
    const vec3 y = glm::normalize(direction);
    vec3 x = glm::cross(y, vec3(0, 1, 0));
    if (glm::length(x) < 1e-6f) x = vec3(1, 0, 0);
    x = glm::normalize(x);
    const vec3 z = glm::cross(x, y);
    return glm::quat_cast(mat3(x, y, z));
}

SimulatedRemote::SimulatedRemote(SimulatedRemoteOptions options, RemoteScript script)
    : options_(std::move(options)), script_(std::move(script)), rng_(Pcg32::from_seed(options_.seed)) {
    eeprom_.assign(eeprom_size, 0);
    const auto head = reference_eeprom_head();
    std::copy(head.begin(), head.end(), eeprom_.begin());
    accel_cal_ = *decode_accel_calibration(std::span(eeprom_).subspan(eeprom_accel_calibration, 10));
    nunchuk_cal_.zero = {512, 508, 520};
    nunchuk_cal_.one_g = {716, 712, 724};
    nunchuk_cal_.x_min = 35, nunchuk_cal_.x_centre = 126, nunchuk_cal_.x_max = 222;
    nunchuk_cal_.y_min = 32, nunchuk_cal_.y_centre = 130, nunchuk_cal_.y_max = 225;
    extension_ = options_.nunchuk;
    battery_ = options_.battery;
}

bool SimulatedRemote::ir_enabled() const { return (ir_enable_ & 0x04) && (ir_enable2_ & 0x04); }

std::uint8_t SimulatedRemote::ir_register(std::uint8_t offset) const {
    const auto it = registers_.find(0xB00000u + offset);
    return it == registers_.end() ? 0 : it->second;
}

void SimulatedRemote::queue(Nanoseconds due, std::vector<std::uint8_t> report) {
    auto it = std::upper_bound(pending_.begin(), pending_.end(), due, [](Nanoseconds t, const auto& p) { return t < p.first; });
    pending_.insert(it, {due, std::move(report)});
}

std::uint8_t SimulatedRemote::core_byte(std::size_t i) const {
    return static_cast<std::uint8_t>(i == 0 ? (last_buttons_ >> 8) : (last_buttons_ & 0xFF));
}

std::vector<std::uint8_t> SimulatedRemote::status_report() const {
    std::uint8_t flags = static_cast<std::uint8_t>(leds_ << 4);
    if (battery_ < 0x20) flags |= 0x01;
    if (extension_) flags |= 0x02;
    if (ir_enabled()) flags |= 0x08;
    return {in_status, core_byte(0), core_byte(1), flags, 0x00, 0x00, battery_};
}

void SimulatedRemote::receive(std::span<const std::uint8_t> r, Nanoseconds now) {
    if (!powered_ || r.empty()) return;
    ++outputs_;
    const std::size_t size = output_report_size(r[0]);
    if (size == 0 || r.size() < size) return;  // a real remote ignores what it cannot parse
    // Every output report carries the rumble bit; one without it stops the motor.
    if (!(r[1] & 0x01) && rumble_) ++rumble_missing_;
    rumble_ = r[1] & 0x01;
    switch (r[0]) {
        case out_leds: leds_ = static_cast<std::uint8_t>(r[1] >> 4); break;
        case out_reporting_mode:
            continuous_ = r[1] & 0x04;
            if (data_layout(r[2]) && r[2] <= in_buttons_accel_ir10_ext6) mode_ = r[2];
            if (next_data_ < 0 || next_data_ > now + options_.report_period) next_data_ = now + options_.reply_delay;
            break;
        case out_ir_enable: ir_enable_ = r[1]; break;
        case out_ir_enable_2: ir_enable2_ = r[1]; break;
        case out_status_request: queue(now + options_.reply_delay, status_report()); break;
        case out_write_memory: handle_write(r, now); break;
        case out_read_memory: handle_read(r, now); break;
        default: break;
    }
}

void SimulatedRemote::handle_write(std::span<const std::uint8_t> r, Nanoseconds now) {
    const bool registers = r[1] & 0x04;
    const std::uint32_t address = address_of(r);
    const std::uint8_t size = r[5];
    std::uint8_t error = err_ok;
    if (size == 0 || size > 16) {
        error = 0x03;
    } else if (!registers) {
        if (address + size > eeprom_size) error = err_no_memory;
        else
            for (std::uint8_t i = 0; i < size; ++i) eeprom_[address + i] = r[6u + i];
    } else if ((address >> 16) == 0xA4 && !extension_) {
        error = err_no_extension;
    } else {
        for (std::uint8_t i = 0; i < size; ++i) registers_[address + i] = r[6u + i];
    }
    if (options_.unanswered_writes > 0) {
        --options_.unanswered_writes;
        return;
    }
    queue(now + options_.ack_delay, {in_ack, core_byte(0), core_byte(1), out_write_memory, error});
}

void SimulatedRemote::handle_read(std::span<const std::uint8_t> r, Nanoseconds now) {
    const bool registers = r[1] & 0x04;
    const std::uint32_t address = address_of(r);
    const std::uint32_t size = static_cast<std::uint32_t>((r[5] << 8) | r[6]);
    const auto reply = [&](std::uint32_t at, std::uint32_t n, std::uint8_t error, const std::uint8_t* data, Nanoseconds due) {
        std::vector<std::uint8_t> rep(22, 0);
        rep[0] = in_read_data, rep[1] = core_byte(0), rep[2] = core_byte(1);
        rep[3] = static_cast<std::uint8_t>(((n - 1) << 4) | error);
        rep[4] = static_cast<std::uint8_t>(at >> 8), rep[5] = static_cast<std::uint8_t>(at);
        for (std::uint32_t i = 0; data && i < n; ++i) rep[6 + i] = data[i];
        queue(due, std::move(rep));
    };
    std::vector<std::uint8_t> bytes;
    std::uint8_t error = err_ok;
    if (size == 0) return;
    if (!registers) {
        if (address + size > eeprom_size) error = err_no_memory;
        else bytes.assign(eeprom_.begin() + address, eeprom_.begin() + address + size);
    } else if ((address >> 16) == 0xA4) {
        if (!extension_) {
            error = err_no_extension;
        } else {
            // An initialised Nunchuk answers with its id and calibration; before the init, zeros.
            const bool ready = registers_[reg_ext_init1] == 0x55 && registers_.count(reg_ext_init2) && registers_[reg_ext_init2] == 0x00;
            std::array<std::uint8_t, 256> ext{};
            if (ready) {
                const auto cal = encode_nunchuk_calibration(nunchuk_cal_);
                std::copy(cal.begin(), cal.end(), ext.begin() + 0x20);
                std::copy(cal.begin(), cal.end(), ext.begin() + 0x30);
                std::copy(nunchuk_id.begin(), nunchuk_id.end(), ext.begin() + 0xFA);
            }
            for (std::uint32_t i = 0; i < size; ++i) bytes.push_back(ext[(address + i) & 0xFF]);
        }
    } else {
        for (std::uint32_t i = 0; i < size; ++i) {
            const auto it = registers_.find(address + i);
            bytes.push_back(it == registers_.end() ? 0 : it->second);
        }
    }
    if (error != err_ok) {
        reply(address, 1, error, nullptr, now + options_.reply_delay);
        return;
    }
    for (std::uint32_t off = 0; off < size; off += 16) {
        const std::uint32_t n = std::min<std::uint32_t>(16, size - off);
        reply(address + off, n, err_ok, bytes.data() + off, now + options_.reply_delay + static_cast<Nanoseconds>(off / 16) * 1'000'000);
    }
}

std::vector<std::uint8_t> SimulatedRemote::data_report(std::uint8_t mode, const RemotePose& pose) {
    const DataLayout l = data_layout(mode).value_or(DataLayout{});
    std::vector<std::uint8_t> r(input_report_size(mode), 0);
    r[0] = mode;
    r[1] = static_cast<std::uint8_t>((pose.buttons & core_button_mask) >> 8);
    r[2] = static_cast<std::uint8_t>(pose.buttons & core_button_mask);
    const quat to_body = glm::inverse(pose.body_to_cave);
    if (l.accel) {
        // The accelerometer reads the up vector (at rest), in counts of the EEPROM's calibration.
        const vec3 up = to_body * vec3(0, 1, 0);
        const auto counts = [&](float g, std::uint16_t zero, std::uint16_t one) {
            const float c = static_cast<float>(zero) + g * static_cast<float>(one - zero) + (rng_.uniform_float() - 0.5f);
            return static_cast<std::uint16_t>(std::clamp(std::lround(c), 0L, 1023L));
        };
        const std::uint16_t x = counts(up.x, accel_cal_.zero.x, accel_cal_.one_g.x);
        const std::uint16_t y = counts(up.y, accel_cal_.zero.y, accel_cal_.one_g.y);
        const std::uint16_t z = counts(up.z, accel_cal_.zero.z, accel_cal_.one_g.z);
        r[l.accel_offset] = static_cast<std::uint8_t>(x >> 2);
        r[l.accel_offset + 1] = static_cast<std::uint8_t>(y >> 2);
        r[l.accel_offset + 2] = static_cast<std::uint8_t>(z >> 2);
        r[1] = static_cast<std::uint8_t>(r[1] | ((x & 0x3) << 5));
        r[2] = static_cast<std::uint8_t>(r[2] | (((y >> 1) & 0x1) << 5) | (((z >> 1) & 0x1) << 6));
    }
    if (l.ir_bytes) {
        std::fill(r.begin() + l.ir_offset, r.begin() + l.ir_offset + l.ir_bytes, 0xFF);
        const bool camera_on = ir_enabled() && ir_register(0x30) == 0x08 && ir_register(0x33) == ir_mode_for_report(mode);
        // Slot j tracks emitter j (the camera keeps a dot in its slot while it is seen).
        std::array<std::optional<IrPoint>, 4> slots{};
        for (std::size_t j = 0; camera_on && j < options_.emitters.size() && j < 4; ++j) {
            if (pose.occluded & (1u << j)) continue;
            const vec3 d = to_body * (options_.emitters[j] - pose.position);
            const auto px = options_.camera.project(d);
            if (!px) continue;
            const float n = options_.ir_noise_px;
            IrPoint p;
            p.x = static_cast<std::uint16_t>(std::clamp(std::lround(px->x + n * (2 * rng_.uniform_float() - 1)), 0L, 1022L));
            p.y = static_cast<std::uint16_t>(std::clamp(std::lround(px->y + n * (2 * rng_.uniform_float() - 1)), 0L, 766L));
            p.size = static_cast<std::uint8_t>(std::clamp(std::lround(6.0f / glm::length(d)), 1L, 15L));
            p.present = true;
            slots[j] = p;
        }
        std::uint8_t* ir = r.data() + l.ir_offset;
        if (l.ir_format == IrFormat::extended) {
            for (std::size_t j = 0; j < 4; ++j) {
                if (!slots[j]) continue;
                ir[3 * j] = static_cast<std::uint8_t>(slots[j]->x);
                ir[3 * j + 1] = static_cast<std::uint8_t>(slots[j]->y);
                ir[3 * j + 2] = static_cast<std::uint8_t>(((slots[j]->y >> 8) << 6) | ((slots[j]->x >> 8) << 4) | slots[j]->size);
            }
        } else if (l.ir_format == IrFormat::basic) {
            for (std::size_t pair = 0; pair < 2; ++pair) {
                std::uint8_t* p = ir + 5 * pair;
                const auto& a = slots[2 * pair];
                const auto& b = slots[2 * pair + 1];
                std::uint8_t hi = 0xFF;
                if (a) {
                    p[0] = static_cast<std::uint8_t>(a->x), p[1] = static_cast<std::uint8_t>(a->y);
                    hi = static_cast<std::uint8_t>((hi & 0x0F) | ((a->y >> 8) << 6) | ((a->x >> 8) << 4));
                }
                if (b) {
                    p[3] = static_cast<std::uint8_t>(b->x), p[4] = static_cast<std::uint8_t>(b->y);
                    hi = static_cast<std::uint8_t>((hi & 0xF0) | ((b->y >> 8) << 2) | (b->x >> 8));
                }
                p[2] = hi;
            }
        }
    }
    if (l.ext_bytes) {
        std::uint8_t* e = r.data() + l.ext_offset;
        if (extension_) {
            const auto stick = [](float v, std::uint8_t lo, std::uint8_t mid, std::uint8_t hi) {
                const float c =
                    v >= 0 ? static_cast<float>(mid) + v * static_cast<float>(hi - mid) : static_cast<float>(mid) + v * static_cast<float>(mid - lo);
                return static_cast<std::uint8_t>(std::clamp(std::lround(c), 0L, 255L));
            };
            const NunchukCalibration& c = nunchuk_cal_;
            e[0] = stick(std::clamp(pose.stick.x, -1.0f, 1.0f), c.x_min, c.x_centre, c.x_max);
            e[1] = stick(std::clamp(pose.stick.y, -1.0f, 1.0f), c.y_min, c.y_centre, c.y_max);
            // Held level in the other hand: 1 g on z.
            const Accel10 a{c.zero.x, c.zero.y, c.one_g.z};
            e[2] = static_cast<std::uint8_t>(a.x >> 2), e[3] = static_cast<std::uint8_t>(a.y >> 2), e[4] = static_cast<std::uint8_t>(a.z >> 2);
            e[5] = static_cast<std::uint8_t>(((a.z & 3) << 6) | ((a.y & 3) << 4) | ((a.x & 3) << 2) | (pose.c ? 0 : 0x02) | (pose.z ? 0 : 0x01));
        }
    }
    return r;
}

bool SimulatedRemote::next(Nanoseconds now, std::vector<std::uint8_t>& report, Nanoseconds& due) {
    if (!powered_) return false;
    const bool data_due = continuous_ && next_data_ >= 0 && next_data_ <= now;
    const bool reply_due = !pending_.empty() && pending_.front().first <= now;
    if (!data_due && !reply_due) return false;
    if (reply_due && (!data_due || pending_.front().first <= next_data_)) {
        due = pending_.front().first;
        report = std::move(pending_.front().second);
        pending_.pop_front();
        return true;
    }
    due = next_data_;
    const RemotePose pose = script_(ns_to_seconds(due));
    last_buttons_ = pose.buttons & core_button_mask;
    report = data_report(mode_, pose);
    next_data_ += options_.report_period;
    return true;
}

void SimulatedRemote::plug_extension(bool plugged, Nanoseconds now) {
    if (plugged == extension_) return;
    extension_ = plugged;
    if (!plugged) registers_.erase(registers_.lower_bound(0xA40000), registers_.lower_bound(0xA50000));
    // The remote tells the host with an unsolicited status report and stops its data
    // reports until the host sets the reporting mode again.
    continuous_ = false;
    queue(now + options_.reply_delay, status_report());
}

void SimulatedRemote::set_battery(std::uint8_t level, Nanoseconds now) {
    const bool was_low = battery_ < 0x20;
    battery_ = level;
    if ((battery_ < 0x20) != was_low) {
        continuous_ = false;
        queue(now + options_.reply_delay, status_report());
    }
}

void SimulatedRemote::set_powered(bool on) {
    if (on == powered_) return;
    powered_ = on;
    if (!on) {
        // Switching off loses the host's set-up: a reconnect starts from scratch.
        pending_.clear();
        registers_.clear();
        continuous_ = false, ir_enable_ = ir_enable2_ = 0, leds_ = 0, mode_ = 0x30, next_data_ = -1;
    }
}

bool SimulatedTransport::write(std::span<const std::uint8_t> report, std::string& error) {
    if (!remote_.powered()) {
        error = "the Wii remote is switched off or out of range";
        return false;
    }
    remote_.receive(report, time_);
    return true;
}

Received SimulatedTransport::read(std::span<std::uint8_t> buffer, Nanoseconds, std::string& error) {
    if (!remote_.powered()) {
        error = "the Wii remote is switched off or out of range";
        return {-1, time_};
    }
    Nanoseconds due = 0;
    if (!remote_.next(horizon_, buffer_, due)) return {0, horizon_};
    time_ = std::max(time_, due);
    const std::size_t n = std::min(buffer.size(), buffer_.size());
    std::copy_n(buffer_.begin(), n, buffer.begin());
    return {static_cast<int>(n), due};
}

void SimulatedTransport::advance_to(Nanoseconds now) {
    time_ = std::max(time_, horizon_);
    horizon_ = now;
}

}  // namespace cave::wiimote
