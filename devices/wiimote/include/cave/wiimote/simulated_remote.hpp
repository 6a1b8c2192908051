#pragma once
// A simulated Wii remote (+ Nunchuk): the remote's side of the protocol, byte for byte.
// It answers the host's output reports as a real remote does -- status reports, EEPROM and
// register reads in 16-byte replies with their error codes, an ack after every write --
// with configurable delays, and sends the data reports of the mode the host set, made from
// a scripted timeline: the extinguisher's pose (the configured IR emitters projected
// through the IR camera model), buttons, Nunchuk stick and buttons. Its EEPROM is the real
// remote's (calibration.hpp), so the driver calibrates exactly as it would on that remote.
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <span>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/core/math.hpp"
#include "cave/core/rng.hpp"
#include "cave/wiimote/aim.hpp"
#include "cave/wiimote/calibration.hpp"
#include "cave/wiimote/transport.hpp"

namespace cave::wiimote {

// Where the extinguisher is and what the trainee presses at a moment of the script.
struct RemotePose {
    vec3 position{0.2f, 1.2f, 0.0f};
    quat body_to_cave{1, 0, 0, 0};
    std::uint16_t buttons = 0;  // core button mask (protocol.hpp)
    vec2 stick{0.0f};  // Nunchuk stick, each in [-1, 1]
    bool c = false, z = false;  // Nunchuk buttons pressed
    std::uint8_t occluded = 0;  // bit j: emitter j hidden from the camera (a hand, smoke)
};
using RemoteScript = std::function<RemotePose(double seconds)>;

// An orientation that aims the remote's +y along `direction` with its button face up.
quat aim_orientation(vec3 direction);

struct SimulatedRemoteOptions {
    std::vector<vec3> emitters;  // CAVE frame
    IrCamera camera;
    bool nunchuk = true;  // plugged at power-up
    // A Wii remote Plus (-TR). Its protocol is the same; it differs in listening only on the
    // interrupt channel, which is all a Transport writes to (hid_write), so nothing here changes.
    bool tr = false;
    Nanoseconds reply_delay = 2'000'000;  // status and read replies
    Nanoseconds ack_delay = 4'000'000;  // the ack after a write (the remote is slow here)
    Nanoseconds report_period = 10'000'000;  // 100 Hz data reports
    std::uint8_t battery = 0xC0;
    float ir_noise_px = 0.4f;  // camera jitter (uniform, +-)
    int unanswered_writes = 0;  // the first N memory writes get no ack (a lossy link)
    std::uint64_t seed = 1;
};

class SimulatedRemote {
public:
    SimulatedRemote(SimulatedRemoteOptions options, RemoteScript script);

    // The host sent an output report at `now`.
    void receive(std::span<const std::uint8_t> report, Nanoseconds now);
    // The oldest input report due at or before `now`; false when none is.
    bool next(Nanoseconds now, std::vector<std::uint8_t>& report, Nanoseconds& due);

    // Events a test (or a demo) makes happen.
    void plug_extension(bool plugged, Nanoseconds now);  // sends an unsolicited 0x20
    void set_battery(std::uint8_t level, Nanoseconds now);
    void set_powered(bool on);  // off: silent, writes go nowhere
    bool powered() const { return powered_; }

    // What the host set, for the tests.
    std::uint8_t leds() const { return leds_; }
    bool rumble() const { return rumble_; }
    std::uint8_t reporting_mode() const { return mode_; }
    bool continuous() const { return continuous_; }
    bool ir_enabled() const;
    std::uint8_t ir_register(std::uint8_t offset) const;
    std::size_t outputs_received() const { return outputs_; }
    std::size_t rumble_bits_missing() const { return rumble_missing_; }
    const AccelCalibration& accel_calibration() const { return accel_cal_; }
    const NunchukCalibration& nunchuk_calibration() const { return nunchuk_cal_; }
    // The report bytes for a pose, as the remote would send in `mode` (0x30..0x37).
    std::vector<std::uint8_t> data_report(std::uint8_t mode, const RemotePose& pose);

private:
    void queue(Nanoseconds due, std::vector<std::uint8_t> report);
    std::vector<std::uint8_t> status_report() const;
    void handle_write(std::span<const std::uint8_t> r, Nanoseconds now);
    void handle_read(std::span<const std::uint8_t> r, Nanoseconds now);
    std::uint8_t core_byte(std::size_t i) const;

    SimulatedRemoteOptions options_;
    RemoteScript script_;
    Pcg32 rng_;
    std::vector<std::uint8_t> eeprom_;
    std::map<std::uint32_t, std::uint8_t> registers_;
    AccelCalibration accel_cal_;
    NunchukCalibration nunchuk_cal_;
    std::deque<std::pair<Nanoseconds, std::vector<std::uint8_t>>> pending_;  // replies, by due time
    bool powered_ = true, extension_ = true, rumble_ = false, continuous_ = false;
    std::uint8_t leds_ = 0, mode_ = 0x30, battery_ = 0xC0, ir_enable_ = 0, ir_enable2_ = 0;
    Nanoseconds next_data_ = -1;
    std::uint16_t last_buttons_ = 0;
    std::size_t outputs_ = 0, rumble_missing_ = 0;
};

// The simulated remote as a transport on the simulation clock.
class SimulatedTransport final : public Transport {
public:
    explicit SimulatedTransport(SimulatedRemote& remote) : remote_(remote) {}
    bool write(std::span<const std::uint8_t> report, std::string& error) override;
    Received read(std::span<std::uint8_t> buffer, Nanoseconds timeout, std::string& error) override;
    void advance_to(Nanoseconds now) override;
    std::string describe() const override { return "simulated Wii remote"; }
    Nanoseconds time() const { return time_; }

private:
    SimulatedRemote& remote_;
    Nanoseconds time_ = 0, horizon_ = 0;
    std::vector<std::uint8_t> buffer_;
};

}  // namespace cave::wiimote
