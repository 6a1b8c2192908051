#include "cave/play/instructor_keys.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cave/glfw_input/glfw_devices.hpp"

namespace cave {

namespace {

constexpr Nanoseconds press_ns = 100'000'000;

std::uint32_t key_index(const std::string& name) {
    const auto& names = keyboard_key_names();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::invalid_argument("no key '" + name + "' (F1 .. F12, A .. Z, 0 .. 9, Space, ...)");
    return static_cast<std::uint32_t>(it - names.begin());
}

class ScriptedKeyboard final : public Device {
public:
    explicit ScriptedKeyboard(std::vector<ScriptedKey> keys) {
        for (const ScriptedKey& k : keys) {
            const auto at = static_cast<Nanoseconds>(std::llround(k.at_s * 1e9));
            const std::uint32_t line = key_index(k.key);
            edges_.push_back({at, line, true});
            edges_.push_back({at + press_ns, line, false});
        }
        std::stable_sort(edges_.begin(), edges_.end(), [](const Edge& a, const Edge& b) { return a.at < b.at; });
    }
    std::string id() const override { return "keyboard"; }
    std::vector<StreamInfo> streams() const override { return {{"keys", SampleKind::gpio_event, 0, "", keyboard_key_names(), "-"}}; }
    bool connect(std::string&) override {
        next_ = 0;
        return true;
    }
    void disconnect() override {}
    bool threaded() const override { return false; }
    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds) override {
        for (; next_ < edges_.size() && edges_[next_].at <= now; ++next_) {
            Sample s;
            s.device_time = edges_[next_].at;
            s.data.gpio = {edges_[next_].line, static_cast<std::uint8_t>(edges_[next_].down ? 1 : 0)};
            sink.emit(0, s);
        }
        return {};
    }

private:
    struct Edge {
        Nanoseconds at;
        std::uint32_t line;
        bool down;
    };
    std::vector<Edge> edges_;
    std::size_t next_ = 0;
};

}  // namespace

std::vector<ScriptedKey> parse_key_script(const std::string& text) {
    std::vector<ScriptedKey> keys;
    std::stringstream list(text);
    for (std::string item; std::getline(list, item, ',');) {
        if (item.empty()) continue;
        const auto at = item.find('@');
        if (at == std::string::npos || at == 0) throw std::invalid_argument("'" + item + "': expected KEY@SECONDS, e.g. F3@40");
        ScriptedKey k;
        k.key = item.substr(0, at);
        try {
            std::size_t used = 0;
            k.at_s = std::stod(item.substr(at + 1), &used);
            if (used != item.size() - at - 1 || !(k.at_s >= 0)) throw std::invalid_argument("");
        } catch (const std::exception&) {
            throw std::invalid_argument("'" + item + "': the time after @ must be seconds >= 0");
        }
        (void)key_index(k.key);
        keys.push_back(k);
    }
    return keys;
}

std::unique_ptr<Device> make_scripted_keyboard(std::vector<ScriptedKey> keys) { return std::make_unique<ScriptedKeyboard>(std::move(keys)); }

}  // namespace cave
