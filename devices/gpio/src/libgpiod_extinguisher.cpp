// The extinguisher on a real GPIO chip through libgpiod 1.6 (the v1 character device
// uAPI). Active-low is the kernel's job: the lines are requested with
// GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW, so values and edge types arrive as logical levels
// (active = squeezed, pulled, lifted) and nothing here inverts again.
#include <gpiod.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "cave/gpio/extinguisher_lines.hpp"
#include "cave/gpio/gpio_extinguisher.hpp"

namespace cave {

namespace {

constexpr const char* consumer = "cave";

Nanoseconds to_ns(const timespec& ts) { return static_cast<Nanoseconds>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec; }

Nanoseconds clock_now(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return to_ns(ts);
}

std::string open_error(const std::string& chip, int err) {
    const std::string head = "GPIO chip '" + chip + "': ";
    switch (err) {
        case ENOENT:
            return head +
                   "no such chip (gpiodetect lists the chips; set \"chip\" in the GPIO config to a name such as "
                   "gpiochip0, a number, a /dev path or a label)";
        case EACCES:
        case EPERM:
            return head +
                   "permission denied opening it (install the udev rule in docs/gpio.md that gives the gpio group "
                   "/dev/gpiochip*, and add this user to that group)";
        case ENOTTY:
        case ENODEV:
        case EINVAL: return head + "not a GPIO chip (" + std::strerror(err) + ")";
        default: return head + "cannot open it: " + (err ? std::strerror(err) : "unknown error");
    }
}

int request_flags(const GpioConfig& config, bool active_low) {
    int flags = active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
    switch (config.bias) {
        case GpioBias::as_is: break;
        case GpioBias::disable: flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE; break;
        case GpioBias::pull_up: flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP; break;
        case GpioBias::pull_down: flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN; break;
    }
    return flags;
}

class LibgpiodExtinguisher final : public Device {
public:
    explicit LibgpiodExtinguisher(const GpioConfig& config) : config_(config), lines_(config) { gpiod_line_bulk_init(&bulk_); }
    ~LibgpiodExtinguisher() override { disconnect(); }
    LibgpiodExtinguisher(const LibgpiodExtinguisher&) = delete;
    LibgpiodExtinguisher& operator=(const LibgpiodExtinguisher&) = delete;

    std::string id() const override { return gpio_extinguisher_id; }
    std::vector<StreamInfo> streams() const override { return lines_.streams(); }

    bool connect(std::string& error) override {
        disconnect();
        errno = 0;
        chip_ = gpiod_chip_open_lookup(config_.chip.c_str());
        if (!chip_) {
            error = open_error(config_.chip, errno);
            return false;
        }
        error = request_lines();
        if (!error.empty()) {
            disconnect();
            return false;
        }
        clock_known_ = false;
        event_clock_ = CLOCK_MONOTONIC;
        return true;
    }

    void disconnect() override {
        if (!chip_) return;
        if (gpiod_line_bulk_num_lines(&bulk_) > 0) gpiod_line_release_bulk(&bulk_);
        gpiod_line_bulk_init(&bulk_);
        gpiod_chip_close(chip_);
        chip_ = nullptr;
    }

    ReadResult read(SampleSink& sink, Nanoseconds, Nanoseconds timeout) override {
        if (!chip_) return {ReadStatus::lost, chip_label() + ": not connected"};
        emit_ready(sink);  // the lines already active at connect
        Nanoseconds wait = std::max<Nanoseconds>(timeout, 0);
        if (const Nanoseconds due = lines_.next_deadline(); due != ExtinguisherLines::none)
            wait = std::clamp<Nanoseconds>(due - clock_now(event_clock_), 0, wait);
        timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
        gpiod_line_bulk ready;
        gpiod_line_bulk_init(&ready);
        const int rc = gpiod_line_event_wait_bulk(&bulk_, &ts, &ready);
        if (rc < 0 && errno != EINTR) return lost(errno, "waiting for line events failed");
        if (rc > 0) {
            for (unsigned i = 0; i < gpiod_line_bulk_num_lines(&ready); ++i) {
                gpiod_line* line = gpiod_line_bulk_get_line(&ready, i);
                gpiod_line_event events[16];
                const int n = gpiod_line_event_read_multiple(line, events, 16);
                if (n < 0) {
                    const int err = errno;
                    return lost(err, "reading line " + std::to_string(gpiod_line_offset(line)) + " failed");
                }
                const int stream = lines_.stream_of_offset(gpiod_line_offset(line));
                for (int k = 0; k < n; ++k) {
                    const gpiod_line_event& ev = events[k];
                    const Nanoseconds t = to_ns(ev.ts);
                    if (!clock_known_) pick_event_clock(t);
                    lines_.raw_edge(static_cast<std::size_t>(stream), t, ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE);
                }
            }
        }
        lines_.flush(clock_now(event_clock_));
        emit_ready(sink);
        return {};
    }

private:
    std::string chip_label() const {
        std::string label = "GPIO chip '" + config_.chip + "'";
        if (chip_) {
            const char* name = gpiod_chip_name(chip_);
            if (name && config_.chip != name) label += " (" + std::string(name) + ")";
        }
        return label;
    }

    ReadResult lost(int err, const std::string& what) const {
        return {ReadStatus::lost, chip_label() + ": " + what + ": " + std::strerror(err) + " (was the chip removed?)"};
    }

    // Requests every line for both-edge events and reads where they are now; "" or why not.
    std::string request_lines() {
        const unsigned count = gpiod_chip_num_lines(chip_);
        bool levels[3] = {};  // lever, pin, hose: at most three lines
        std::size_t n = 0;
        for (const GpioLineSpec& spec : lines_.lines()) {
            const std::string which = chip_label() + ": the " + spec.name + " line (offset " + std::to_string(spec.offset) + ")";
            if (spec.offset >= count) return which + " is not on this chip, which has " + std::to_string(count) + " lines (gpioinfo lists them)";
            gpiod_line* line = gpiod_chip_get_line(chip_, spec.offset);
            if (!line) return which + ": " + std::strerror(errno);
            if (gpiod_line_request_both_edges_events_flags(line, consumer, request_flags(config_, spec.active_low)) < 0) {
                const int err = errno;
                if (err == EBUSY) return which + " is in use by another program (gpioinfo names its consumer)";
                std::string why = which + ": requesting edge events failed: " + std::strerror(err);
                if (err == EINVAL && config_.bias != GpioBias::as_is) why += " (bias settings need Linux 5.5 or later)";
                return why;
            }
            gpiod_line_bulk_add(&bulk_, line);
            const int value = gpiod_line_get_value(line);
            if (value < 0) return which + ": reading its level failed: " + std::strerror(errno);
            if (n < std::size(levels)) levels[n++] = value == 1;
        }
        lines_.reset(std::span<const bool>(levels, n), clock_now(CLOCK_MONOTONIC));
        return {};
    }

    // Linux 5.7 and later stamp line events with CLOCK_MONOTONIC, earlier kernels with
    // CLOCK_REALTIME; the debounce deadlines must be on the events' clock.
    void pick_event_clock(Nanoseconds t) {
        const Nanoseconds mono = clock_now(CLOCK_MONOTONIC), real = clock_now(CLOCK_REALTIME);
        event_clock_ = std::llabs(t - real) < std::llabs(t - mono) ? CLOCK_REALTIME : CLOCK_MONOTONIC;
        clock_known_ = true;
    }

    void emit_ready(SampleSink& sink) {
        lines_.take([&](std::uint16_t stream, Sample& s, Nanoseconds) { sink.emit(stream, s); });
    }

    GpioConfig config_;
    ExtinguisherLines lines_;
    gpiod_chip* chip_ = nullptr;
    gpiod_line_bulk bulk_{};
    clockid_t event_clock_ = CLOCK_MONOTONIC;
    bool clock_known_ = false;
};

}  // namespace

std::unique_ptr<Device> make_gpio_extinguisher(const GpioConfig& config) { return std::make_unique<LibgpiodExtinguisher>(config); }

}  // namespace cave
