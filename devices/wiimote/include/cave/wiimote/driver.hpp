#pragma once
// The Wii remote driver: a protocol state machine over a Transport. It runs the handshake
// (status, accelerometer calibration from EEPROM, LEDs, the IR camera's init sequence,
// the Nunchuk's unencrypted init, identification and calibration, the reporting mode),
// waiting for each reply or ack with a timeout and retries, then decodes the data
// reports. An unsolicited status report (extension plugged or pulled, battery) is
// answered by re-initialising the extension and setting the reporting mode again, which
// the remote requires before it sends data again. Silence or a transport error: lost.
#include <cstdint>
#include <deque>
#include <stdexcept>
#include <utility>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/core/math.hpp"
#include "cave/wiimote/calibration.hpp"
#include "cave/wiimote/protocol.hpp"
#include "cave/wiimote/transport.hpp"

namespace cave::wiimote {

struct DriverConfig {
    std::uint8_t reporting_mode = in_buttons_accel_ir10_ext6;  // 0x30..0x37
    int ir_sensitivity = 3;  // 1..5
    std::uint8_t leds = 0x1;  // player 1
    Nanoseconds reply_timeout = 250'000'000;
    int attempts = 3;  // per request
    Nanoseconds data_timeout = 1'000'000'000;  // no report this long: lost
};

enum class DriverState : std::uint8_t { idle, handshake, streaming, lost };
const char* to_string(DriverState s);

// One decoded data report.
struct RemoteFrame {
    Nanoseconds time = 0;
    std::uint16_t buttons = 0;
    std::optional<Accel10> accel_raw;
    vec3 accel_g{0.0f};
    std::array<IrPoint, 4> ir{};
    IrFormat ir_format = IrFormat::none;
    bool nunchuk = false;  // a calibrated Nunchuk's data is below
    vec2 stick{0.0f};
    vec3 nunchuk_accel_g{0.0f};
    bool c = false, z = false;
};

struct DriverCounters {
    std::uint64_t reports = 0, data_reports = 0;
    std::uint64_t rejected = 0;  // malformed: too short, too long, unknown id
    std::uint64_t unsolicited_status = 0, retries = 0, error_acks = 0;
};

class Driver {
public:
    Driver(Transport& transport, DriverConfig config = {});

    // Starts (or restarts) the handshake.
    void start(Nanoseconds now);
    // One input report as it came; returns the decoded frame of a data report.
    std::optional<RemoteFrame> on_report(std::span<const std::uint8_t> report, Nanoseconds now);
    // Timeouts and retries; call after reading.
    void tick(Nanoseconds now);

    DriverState state() const { return state_; }
    const std::string& error() const { return error_; }  // why lost
    const std::vector<std::string>& warnings() const { return warnings_; }
    const StatusBits& status() const { return status_; }
    bool status_changed() { return std::exchange(status_changed_, false); }
    const AccelCalibration& accel_calibration() const { return accel_cal_; }
    const NunchukCalibration& nunchuk_calibration() const { return nunchuk_cal_; }
    bool nunchuk_ready() const { return nunchuk_ready_; }
    const DriverCounters& counters() const { return counters_; }
    void set_rumble(bool on, Nanoseconds now);

private:
    enum class Purpose : std::uint8_t { none, status, accel_calibration, accel_calibration_copy, ir_write, ext_init, ext_id, ext_calibration, mode };
    struct Request {
        std::vector<std::uint8_t> report;
        Purpose purpose = Purpose::none;
        enum class Wait : std::uint8_t { nothing, status, read, ack } wait = Wait::nothing;
        std::uint16_t size = 0;  // for reads
        std::string what;  // for messages: "write 0xb00030"
    };
    void queue_handshake_after_status();
    void queue_ir_init();
    void queue_extension_init();
    void queue_mode();
    void queue_write(Memory space, std::uint32_t address, std::vector<std::uint8_t> data, Purpose p);
    void queue_read(Memory space, std::uint32_t address, std::uint16_t size, Purpose p);
    // A read that follows the request being answered (a calibration copy, the Nunchuk's calibration).
    void read_next(Memory space, std::uint32_t address, std::uint16_t size, Purpose p);
    static Request read_request(Memory space, std::uint32_t address, std::uint16_t size, Purpose p, bool rumble);
    void pump(Nanoseconds now);
    void send(const Request& r, Nanoseconds now);
    void complete(Nanoseconds now);
    void fail(const std::string& why);
    void on_status(const StatusBits& s, Nanoseconds now);
    void on_read(const ReadReply& r, Nanoseconds now);
    void on_ack(const AckReply& a, Nanoseconds now);
    RemoteFrame decode(const Report& r, Nanoseconds now) const;
    bool rumble_bit() const { return rumble_; }

    Transport& transport_;
    DriverConfig config_;
    DriverState state_ = DriverState::idle;
    std::string error_;
    std::vector<std::string> warnings_;
    std::deque<Request> queue_;
    bool waiting_ = false;
    int attempt_ = 0;
    Nanoseconds deadline_ = 0, last_report_ = 0;
    std::vector<std::uint8_t> read_data_;
    StatusBits status_;
    bool have_status_ = false, status_changed_ = false, rumble_ = false;
    bool nunchuk_ready_ = false;
    AccelCalibration accel_cal_;
    NunchukCalibration nunchuk_cal_;
    DriverCounters counters_;
};

}  // namespace cave::wiimote
