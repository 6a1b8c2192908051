#include "cave/console/console_device.hpp"

#include <algorithm>
#include <deque>

namespace cave {

namespace {

class ConsoleDevice final : public Device {
public:
    explicit ConsoleDevice(std::shared_ptr<ConsoleChannel> channel) : channel_(std::move(channel)) {}
    std::string id() const override { return console_device_id; }
    std::vector<StreamInfo> streams() const override { return {{"actions", SampleKind::gpio_event, 0, "", console_actions(), "-"}}; }
    bool connect(std::string&) override { return true; }
    void disconnect() override {}
    bool threaded() const override { return false; }  // polled on the session's thread, step by step

    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds) override {
        // Last step's presses end now; a line released now is pressed again one step later
        // at the earliest (a press is a step down after a step up).
        std::vector<std::uint32_t> released;
        for (const std::uint32_t line : down_) {
            edge(sink, now, line, false);
            released.push_back(line);
        }
        down_.clear();
        for (std::string& a : channel_->take_actions()) waiting_.push_back(std::move(a));
        const auto& names = console_actions();
        for (auto it = waiting_.begin(); it != waiting_.end();) {
            const auto line = static_cast<std::uint32_t>(std::find(names.begin(), names.end(), *it) - names.begin());
            if (line >= names.size()) {
                it = waiting_.erase(it);  // not an action (the server lets none through)
            } else if (std::count(released.begin(), released.end(), line) || std::count(down_.begin(), down_.end(), line)) {
                ++it;  // the same action again: next step
            } else {
                edge(sink, now, line, true);
                down_.push_back(line);
                it = waiting_.erase(it);
            }
        }
        return {};
    }

private:
    static void edge(SampleSink& sink, Nanoseconds now, std::uint32_t line, bool down) {
        Sample s;
        s.device_time = now;
        s.data.gpio = {line, static_cast<std::uint8_t>(down ? 1 : 0)};
        sink.emit(0, s);
    }

    std::shared_ptr<ConsoleChannel> channel_;
    std::deque<std::string> waiting_;  // taken from the channel, not yet pressed (the same action twice in a row)
    std::vector<std::uint32_t> down_;
};

}  // namespace

std::unique_ptr<Device> make_console_device(std::shared_ptr<ConsoleChannel> channel) { return std::make_unique<ConsoleDevice>(std::move(channel)); }

}  // namespace cave
