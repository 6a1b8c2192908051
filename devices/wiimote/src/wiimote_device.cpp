#include "cave/wiimote/wiimote_device.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/config.hpp"

namespace cave::wiimote {

namespace {

enum Stream : std::uint16_t { s_hid, s_buttons, s_accel, s_ir, s_aim, s_aim_raw, s_stick, s_nunchuk, s_status, stream_count };

class WiimoteDevice final : public Device {
public:
    WiimoteDevice(WiimoteConfig config, TransportOpener open, bool polled)
        : config_(std::move(config)), open_(std::move(open)), polled_(polled), solver_(config_.aim) {}

    std::string id() const override { return config_.id; }
    bool threaded() const override { return !polled_; }
    std::vector<StreamInfo> streams() const override {
        return {{"hid", SampleKind::raw_bytes, 100.0, ""},
                {"buttons",
                 SampleKind::buttons,
                 100.0,
                 "",
                 {"2", "1", "B", "A", "Minus", "", "", "Home", "Left", "Right", "Down", "Up", "Plus"},
                 "button"},
                {"accel", SampleKind::vector, 100.0, "g", {"x", "y", "z"}},
                {"ir", SampleKind::ir_dots, 100.0, "px"},
                {"aim", SampleKind::pose, 100.0, "m"},
                {"aim_raw", SampleKind::pose, 100.0, "m"},
                {"stick", SampleKind::axes, 100.0, "", {"x", "y"}},
                {"nunchuk", SampleKind::buttons, 100.0, "", {"C", "Z"}},
                {"status", SampleKind::axes, 0.0, "", {"battery", "battery_low", "extension", "nunchuk"}}};
    }

    bool connect(std::string& error) override {
        transport_ = open_(error);
        if (!transport_) return false;
        driver_ = std::make_unique<Driver>(*transport_, config_.driver);
        started_ = false;
        solver_.reset();
        for (auto& f : filters_) f = OneEuroFilter(config_.aim_filter);
        return true;
    }

    void disconnect() override {
        driver_.reset();
        transport_.reset();
    }

    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds timeout) override {
        if (!driver_) return {ReadStatus::lost, "not connected"};
        transport_->advance_to(now);
        if (!started_) {
            driver_->start(now);
            started_ = true;
        }
        std::uint8_t buffer[64];
        Nanoseconds wait = timeout;
        for (int n = 0; n < 4096; ++n) {
            std::string error;
            const Received r = transport_->read(buffer, wait, error);
            if (r.size < 0) return {ReadStatus::lost, error};
            if (r.size == 0) break;
            wait = 0;  // drain what is there, then hand back
            const Nanoseconds t = r.time >= 0 ? r.time : now;
            handle(sink, std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(r.size)), t);
            driver_->tick(t);
            if (driver_->state() == DriverState::lost) break;
        }
        driver_->tick(now);
        if (driver_->state() == DriverState::lost) return {ReadStatus::lost, driver_->error()};
        return {};
    }

private:
    void emit(SampleSink& sink, Stream s, Sample& sample, Nanoseconds t) {
        if (polled_) {
            sample.host_time = t;
            sample.sequence = sequence_[s]++;
            sink.emit_recorded(s, sample);
        } else {
            sink.emit(s, sample);
        }
    }

    void emit_pose(SampleSink& sink, Stream s, const AimEstimate& e, float confidence, Nanoseconds t) {
        Sample p;
        const quat q = e.pose_orientation();
        p.data.pose = {{e.origin.x, e.origin.y, e.origin.z}, {q.x, q.y, q.z, q.w}, confidence};
        emit(sink, s, p, t);
    }

    void handle(SampleSink& sink, std::span<const std::uint8_t> bytes, Nanoseconds t) {
        Sample raw;
        raw.set_raw_bytes(bytes);
        emit(sink, s_hid, raw, t);
        const std::optional<RemoteFrame> frame = driver_->on_report(bytes, t);
        if (driver_->status_changed()) {
            const StatusBits& st = driver_->status();
            Sample s;
            s.data.axes.count = 4;
            s.data.axes.value[0] = std::min(1.0f, static_cast<float>(st.battery) / 200.0f);
            s.data.axes.value[1] = st.battery_low ? 1.0f : 0.0f;
            s.data.axes.value[2] = st.extension ? 1.0f : 0.0f;
            s.data.axes.value[3] = driver_->nunchuk_ready() ? 1.0f : 0.0f;
            emit(sink, s_status, s, t);
        }
        if (!frame) return;
        Sample b;
        b.data.buttons = frame->buttons;
        emit(sink, s_buttons, b, t);
        if (frame->accel_raw) {
            Sample a;
            a.data.vector = {frame->accel_g.x, frame->accel_g.y, frame->accel_g.z};
            emit(sink, s_accel, a, t);
        }
        if (frame->ir_format != IrFormat::none) {
            Sample ir;
            IrDot dots[4];
            std::uint8_t n = 0;
            for (const IrPoint& p : frame->ir)
                if (p.present) dots[n++] = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.size)};
            ir.data.ir.count = n;
            std::copy_n(dots, n, ir.data.ir.dot);
            emit(sink, s_ir, ir, t);
            aim(sink, std::span<const IrDot>(dots, n), frame->accel_raw ? std::optional<vec3>(frame->accel_g) : std::nullopt, t);
        }
        if (frame->nunchuk) {
            Sample st;
            st.data.axes.count = 2;
            st.data.axes.value[0] = frame->stick.x;
            st.data.axes.value[1] = frame->stick.y;
            emit(sink, s_stick, st, t);
            Sample nb;
            nb.data.buttons = (frame->c ? 1u : 0u) | (frame->z ? 2u : 0u);
            emit(sink, s_nunchuk, nb, t);
        }
    }

    void aim(SampleSink& sink, std::span<const IrDot> dots, std::optional<vec3> accel, Nanoseconds t) {
        const AimEstimate e = solver_.solve(dots, accel);
        const AimEstimate& held = e.valid ? e : solver_.last();
        const float confidence = !e.valid ? 0.0f : e.dots_used >= 2 ? 1.0f : 0.6f;
        emit_pose(sink, s_aim_raw, held, confidence, t);
        AimEstimate smooth = held;
        if (held.valid) {
            const double ts = ns_to_seconds(t);
            vec3 d(0.0f);
            for (int k = 0; k < 3; ++k) d[k] = static_cast<float>(filters_[k].filter(static_cast<double>(held.direction[k]), ts));
            if (glm::length(d) > 1e-6f) {
                d = glm::normalize(d);
                smooth.body_to_cave = shortest_arc(held.direction, d) * held.body_to_cave;
                smooth.direction = d;
            }
        }
        emit_pose(sink, s_aim, smooth, confidence, t);
    }

    WiimoteConfig config_;
    TransportOpener open_;
    bool polled_;
    std::unique_ptr<Transport> transport_;
    std::unique_ptr<Driver> driver_;
    bool started_ = false;
    AimSolver solver_;
    OneEuroFilter filters_[3];
    std::uint32_t sequence_[stream_count] = {};
};

}  // namespace

WiimoteConfig default_wiimote_config() {
    WiimoteConfig c;
    // A 0.8 m x 0.5 m rectangle of emitters on the centre wall (z = -1.25) around where
    // the fires burn: from the trainee's hip the camera's 42 x 32 degrees see all four
    // when aiming at the middle and two or more across most of a sweep.
    c.aim.emitters = {{-0.4f, 0.8f, -1.25f}, {0.4f, 0.8f, -1.25f}, {-0.4f, 1.3f, -1.25f}, {0.4f, 1.3f, -1.25f}};
    c.aim.remote_position = {0.2f, 1.1f, 0.0f};
    return c;
}

WiimoteConfig load_wiimote_config(const std::string& path) {
    const JsonDocument doc = load_json_file(path);
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "emitters", "remote_position", "camera", "ir_sensitivity", "reporting_mode", "hid_path", "filter", "id"});
    WiimoteConfig c = default_wiimote_config();
    c.id = root.get_or<std::string>("id", c.id);
    c.hid_path = root.get_or<std::string>("hid_path", "");
    if (auto e = root.find("emitters")) {
        c.aim.emitters.clear();
        for (const ConfigNode& n : e->elements()) c.aim.emitters.push_back(n.as_vec3());
        if (c.aim.emitters.empty()) e->fail("needs at least one emitter");
        if (c.aim.emitters.size() > 8) e->fail("at most 8 emitters (the camera tracks 4 at a time)");
    }
    c.aim.remote_position = root.get_or<vec3>("remote_position", c.aim.remote_position);
    if (auto cam = root.find("camera")) {
        cam->expect_only({"hfov_deg", "cx", "cy"});
        c.aim.camera.hfov_deg = cam->get_or<float>("hfov_deg", c.aim.camera.hfov_deg);
        if (!(c.aim.camera.hfov_deg > 5.0f && c.aim.camera.hfov_deg < 120.0f)) (*cam)["hfov_deg"].fail("expected degrees between 5 and 120");
        c.aim.camera.cx = cam->get_or<float>("cx", c.aim.camera.cx);
        c.aim.camera.cy = cam->get_or<float>("cy", c.aim.camera.cy);
    }
    if (auto s = root.find("ir_sensitivity")) {
        c.driver.ir_sensitivity = static_cast<int>(s->as_int());
        if (c.driver.ir_sensitivity < 1 || c.driver.ir_sensitivity > 5) s->fail("expected a level 1..5");
    }
    if (auto m = root.find("reporting_mode")) {
        const std::string text = m->as_string();
        char* end = nullptr;
        const unsigned long v = std::strtoul(text.c_str(), &end, 16);
        if (text.empty() || *end != '\0' || v < 0x30 || v > 0x37) m->fail("expected a reporting mode \"0x30\"..\"0x37\"");
        c.driver.reporting_mode = static_cast<std::uint8_t>(v);
    }
    if (auto f = root.find("filter")) {
        f->expect_only({"min_cutoff", "beta", "d_cutoff"});
        c.aim_filter.min_cutoff = f->get_or<double>("min_cutoff", c.aim_filter.min_cutoff);
        c.aim_filter.beta = f->get_or<double>("beta", c.aim_filter.beta);
        c.aim_filter.d_cutoff = f->get_or<double>("d_cutoff", c.aim_filter.d_cutoff);
        if (c.aim_filter.min_cutoff <= 0) (*f)["min_cutoff"].fail("expected a positive frequency (Hz)");
        if (c.aim_filter.d_cutoff <= 0) (*f)["d_cutoff"].fail("expected a positive frequency (Hz)");
        if (c.aim_filter.beta < 0) (*f)["beta"].fail("expected beta >= 0");
    }
    return c;
}

std::unique_ptr<Device> make_wiimote_device(WiimoteConfig config, TransportOpener open, bool polled) {
    return std::make_unique<WiimoteDevice>(std::move(config), std::move(open), polled);
}

std::unique_ptr<Device> make_simulated_wiimote(WiimoteConfig config, std::shared_ptr<SimulatedRemote> remote) {
    auto open = [remote](std::string& error) -> std::unique_ptr<Transport> {
        if (!remote->powered()) {
            error = "the simulated Wii remote is switched off";
            return nullptr;
        }
        return std::make_unique<SimulatedTransport>(*remote);
    };
    return make_wiimote_device(std::move(config), std::move(open), true);
}

RemoteScript demo_extinguisher_script(const WiimoteConfig& config) {
    const vec3 origin = config.aim.remote_position;
    const vec3 target{0.0f, 1.05f, -1.25f};
    return [origin, target](double s) {
        constexpr double pi = 3.14159265358979323846;
        RemotePose p;
        p.position = origin;
        // Sweep across the base of the fire, left and right, a little up and down.
        const vec3 aim_at =
            target + vec3(static_cast<float>(0.35 * std::sin(2 * pi * 0.4 * s)), static_cast<float>(0.1 * std::sin(2 * pi * 0.23 * s)), 0.0f);
        p.body_to_cave = aim_orientation(aim_at - origin);
        const double phase = std::fmod(s, 6.0);
        if (phase > 2.0 && phase < 4.5) p.buttons |= button_b;  // the lever
        if (std::fmod(s, 10.0) < 1.5) p.stick = {0.0f, 0.8f};  // a few steps forward
        p.occluded = std::fmod(s, 5.0) > 3.5 ? 0x2 : 0x0;  // the arm hides emitter 1
        return p;
    };
}

std::shared_ptr<SimulatedRemote> make_demo_remote(const WiimoteConfig& config, std::uint64_t seed) {
    SimulatedRemoteOptions o;
    o.emitters = config.aim.emitters;
    o.camera = config.aim.camera;
    o.seed = seed;
    return std::make_shared<SimulatedRemote>(o, demo_extinguisher_script(config));
}

}  // namespace cave::wiimote
