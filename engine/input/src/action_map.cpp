#include "cave/input/action_map.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/hash.hpp"

namespace cave {

ActionMap::ActionMap(ActionMapConfig config) : config_(std::move(config)) {
    axes_.resize(config_.axes.size());
    axis_values_.assign(config_.axes.size(), 0.0f);
    button_state_.resize(config_.buttons.size());
    head_.position = config_.head.position;
}

// "wiimote.0.button.B" against the streams: the longest "<device>.<stream or alias>"
// prefix wins, the rest names an element; an alias of "-" means "<device>.<element>".
int ActionMap::resolve(const std::string& channel, const std::vector<HubStream>& streams) {
    int best_stream = -1, best_element = -1;
    std::size_t best_length = 0;
    for (std::size_t i = 0; i < streams.size(); ++i) {
        const HubStream& s = streams[i];
        const std::string name = s.info.alias.empty() ? s.info.name : s.info.alias;
        const std::string prefix = name == "-" ? s.device : s.device + "." + name;
        int element = -1;
        if (channel == prefix) {
            if (!s.info.elements.empty() && s.info.kind != SampleKind::gpio_event) continue;  // needs an element
        } else if (channel.size() > prefix.size() + 1 && channel.compare(0, prefix.size(), prefix) == 0 && channel[prefix.size()] == '.') {
            const std::string rest = channel.substr(prefix.size() + 1);
            const auto it = std::find(s.info.elements.begin(), s.info.elements.end(), rest);
            if (it == s.info.elements.end()) continue;
            element = static_cast<int>(it - s.info.elements.begin());
        } else {
            continue;
        }
        if (prefix.size() >= best_length) {
            best_length = prefix.size();
            best_stream = static_cast<int>(i);
            best_element = element;
        }
    }
    if (best_stream < 0) {
        if (std::find(unbound_.begin(), unbound_.end(), channel) == unbound_.end()) unbound_.push_back(channel);
        return -1;
    }
    if (!is_bound(channel)) bound_channels_.push_back(channel);
    for (std::size_t k = 0; k < sources_.size(); ++k)
        if (sources_[k].stream == best_stream && sources_[k].element == best_element) return static_cast<int>(k);
    Source src{static_cast<std::uint16_t>(best_stream), best_element};
    src.relative = streams[static_cast<std::size_t>(best_stream)].info.relative;
    src.device = streams[static_cast<std::size_t>(best_stream)].device;
    sources_.push_back(src);
    sources_of_stream_.at(static_cast<std::size_t>(best_stream)).push_back(static_cast<int>(sources_.size() - 1));
    return static_cast<int>(sources_.size() - 1);
}

void ActionMap::bind(const std::vector<HubStream>& streams) {
    sources_.clear();
    unbound_.clear();
    bound_channels_.clear();
    active_device_.clear();
    sources_of_stream_.assign(streams.size(), {});
    for (std::size_t a = 0; a < config_.axes.size(); ++a) {
        axes_[a].bindings.clear();
        for (const AxisBinding& b : config_.axes[a].bindings) {
            ResolvedAxis::Binding r;
            r.scale = b.scale;
            if (!b.axis.empty()) r.analog = resolve(b.axis, streams);
            if (!b.positive.empty()) r.positive = resolve(b.positive, streams);
            if (!b.negative.empty()) r.negative = resolve(b.negative, streams);
            if (r.analog >= 0 || r.positive >= 0 || r.negative >= 0) axes_[a].bindings.push_back(r);
        }
    }
    for (std::size_t b = 0; b < config_.buttons.size(); ++b) {
        button_state_[b].sources.clear();
        for (const std::string& channel : config_.buttons[b].bindings) {
            const int src = resolve(channel, streams);
            if (src >= 0) button_state_[b].sources.push_back(src);
        }
    }
    look_x_ = axis_index(config_.head.look_x);
    look_y_ = axis_index(config_.head.look_y);
    // A pose channel ("head.0.pose", "wiimote.0.aim"): its stream, or -1 (listed as unbound).
    const auto pose_stream = [&](const std::string& channel) {
        if (channel.empty()) return -1;
        for (std::size_t i = 0; i < streams.size(); ++i)
            if (streams[i].info.kind == SampleKind::pose && streams[i].device + "." + streams[i].info.name == channel) return static_cast<int>(i);
        unbound_.push_back(channel);
        return -1;
    };
    head_reports_.clear();
    auto add_head_tracker = [&](const std::string& channel) {
        if (const int stream = pose_stream(channel); stream >= 0) head_reports_.push_back(HeadReport{stream});
    };
    add_head_tracker(config_.head.channel);
    for (const std::string& channel : config_.head.more_channels) add_head_tracker(channel);
    aim_stream_ = pose_stream(config_.aim.channel);
}

void ActionMap::feed(const Sample& s) {
    if (aim_stream_ == s.stream && s.kind == SampleKind::pose && s.data.pose.confidence >= config_.aim.min_confidence) {
        const auto& p = s.data.pose;
        const quat q = glm::normalize(quat(p.orientation[3], p.orientation[0], p.orientation[1], p.orientation[2]));
        device_aim_.origin = vec3(p.position[0], p.position[1], p.position[2]);
        device_aim_.direction = glm::normalize(q * vec3(0, 0, -1));
        device_aim_.from_device = true;
        device_aim_age_ = 0;
    }
    if (s.kind == SampleKind::pose && s.data.pose.confidence >= config_.head.min_confidence)
        for (HeadReport& r : head_reports_) {
            if (r.stream != s.stream) continue;
            r.position = vec3(s.data.pose.position[0], s.data.pose.position[1], s.data.pose.position[2]);
            r.orientation =
                glm::normalize(quat(s.data.pose.orientation[3], s.data.pose.orientation[0], s.data.pose.orientation[1], s.data.pose.orientation[2]));
            r.confidence = s.data.pose.confidence;
            r.age = 0.0;
            fuse_head();
        }
    if (s.stream >= sources_of_stream_.size()) return;
    for (int k : sources_of_stream_[s.stream]) {
        Source& src = sources_[static_cast<std::size_t>(k)];
        float v = src.value;
        switch (s.kind) {
            case SampleKind::buttons:
                v = src.element < 0 ? (s.data.buttons != 0 ? 1.0f : 0.0f) : ((s.data.buttons >> src.element) & 1u ? 1.0f : 0.0f);
                break;
            case SampleKind::axes:
                if (src.element >= 0 && src.element < s.data.axes.count) v = s.data.axes.value[src.element];
                break;
            case SampleKind::vector: v = src.element == 0 ? s.data.vector.x : src.element == 1 ? s.data.vector.y : s.data.vector.z; break;
            case SampleKind::gpio_event:  // a stream of line events: the element is the line (a key)
                if (src.element >= 0 && s.data.gpio.line != static_cast<std::uint32_t>(src.element)) continue;
                v = s.data.gpio.rising ? 1.0f : 0.0f;
                break;
            default: continue;
        }
        if (src.relative) {
            src.delta += v;
        } else {
            // A press (or a stick pushed past half way) says which device the player uses.
            if (std::abs(v) > 0.5f && std::abs(src.value) <= 0.5f) active_device_ = src.device;
            src.value = v;
        }
    }
}

bool ActionMap::is_bound(std::string_view channel) const {
    return std::find(bound_channels_.begin(), bound_channels_.end(), channel) != bound_channels_.end();
}

std::string ActionMap::input_device() const {
    if (!active_device_.empty()) return active_device_;
    // Nothing pressed yet: the Wii remote on the extinguisher in a CAVE, else the keyboard,
    // else a gamepad, whichever the session has.
    for (const char* device : {"wiimote.0", "keyboard", "gamepad.0"})
        for (const Source& s : sources_)
            if (s.device == device) return device;
    return sources_.empty() ? std::string() : sources_.front().device;
}

void ActionMap::fuse_head() {
    const HeadReport* best = nullptr;
    for (const HeadReport& r : head_reports_)
        if (r.age <= config_.head.fresh_s && (!best || r.confidence > best->confidence)) best = &r;
    if (!best) return;
    head_.orientation = best->orientation;
    head_.tracked = true;
    // The others that see the same head; alone, the best pose exactly as it came.
    vec3 sum{0.0f};
    float weight = 0.0f;
    int agreeing = 0;
    for (const HeadReport& r : head_reports_) {
        if (r.age > config_.head.fresh_s || glm::distance(r.position, best->position) > config_.head.agree_m) continue;
        const float w = std::max(r.confidence, 1e-3f);
        sum += w * r.position, weight += w, ++agreeing;
    }
    head_.position = agreeing > 1 ? sum / weight : best->position;
}

namespace {

float towards(float value, float target, float rate, double dt) {
    const float step = static_cast<float>(static_cast<double>(rate) * dt);
    if (value < target) return std::min(target, value + step);
    return std::max(target, value - step);
}

}  // namespace

void ActionMap::update(double dt) {
    for (HeadReport& r : head_reports_) r.age += dt;
    for (std::size_t a = 0; a < axes_.size(); ++a) {
        const AxisConfig& cfg = config_.axes[a];
        ResolvedAxis& axis = axes_[a];
        float best = 0;
        // Digital bindings share one integrator: the direction of any pressed binding.
        float direction = 0;
        for (const auto& b : axis.bindings) {
            if (b.analog >= 0) {
                const Source& src = sources_[static_cast<std::size_t>(b.analog)];
                float v;
                if (src.relative) {
                    v = src.delta * b.scale * cfg.sensitivity;
                } else {
                    const float raw = src.value * b.scale;
                    const float magnitude = std::abs(raw);
                    v = magnitude <= cfg.dead_zone ? 0.0f : std::copysign((magnitude - cfg.dead_zone) / (1.0f - cfg.dead_zone), raw);
                    v = std::clamp(v * cfg.sensitivity, -1.0f, 1.0f);
                }
                if (std::abs(v) > std::abs(best)) best = v;
            } else {
                const bool pos = b.positive >= 0 && sources_[static_cast<std::size_t>(b.positive)].value > 0.5f;
                const bool neg = b.negative >= 0 && sources_[static_cast<std::size_t>(b.negative)].value > 0.5f;
                if (pos != neg && direction == 0) direction = pos ? b.scale : -b.scale;
            }
        }
        float& d = axis.digital_value;
        if (direction != 0) {
            if (cfg.snap && d * direction < 0) d = 0;
            d = towards(d, direction, cfg.sensitivity, dt);
        } else {
            d = cfg.gravity > 0 ? towards(d, 0.0f, cfg.gravity, dt) : 0.0f;
        }
        if (std::abs(d) > std::abs(best)) best = d;
        axis_values_[a] = cfg.invert ? -best : best;
    }
    for (Source& src : sources_) src.delta = 0;
    if (!head_.tracked && (look_x_ >= 0 || look_y_ >= 0)) {
        constexpr float max_pitch = 1.48352986f;  // 85 degrees
        if (look_x_ >= 0) yaw_ -= axis_values_[static_cast<std::size_t>(look_x_)];
        if (look_y_ >= 0) pitch_ = std::clamp(pitch_ - axis_values_[static_cast<std::size_t>(look_y_)], -max_pitch, max_pitch);
        head_.orientation = glm::angleAxis(yaw_, vec3(0, 1, 0)) * glm::angleAxis(pitch_, vec3(1, 0, 0));
    }
    device_aim_age_ += dt;
    if (device_aim_.from_device && device_aim_age_ <= static_cast<double>(config_.aim.hold_seconds) + 1e-9) {
        aim_ = device_aim_;
    } else {
        aim_.origin = head_.position + head_.orientation * config_.aim.view_offset;
        aim_.direction = glm::normalize(head_.orientation * vec3(0, 0, -1));
        aim_.from_device = false;
    }
    for (ButtonState& b : button_state_) {
        b.was_down = b.down;
        b.down = false;
        for (int k : b.sources) b.down = b.down || sources_[static_cast<std::size_t>(k)].value > 0.5f;
    }
}

int ActionMap::axis_index(std::string_view name) const {
    for (std::size_t i = 0; i < config_.axes.size(); ++i)
        if (config_.axes[i].name == name) return static_cast<int>(i);
    return -1;
}

int ActionMap::button_index(std::string_view name) const {
    for (std::size_t i = 0; i < config_.buttons.size(); ++i)
        if (config_.buttons[i].name == name) return static_cast<int>(i);
    return -1;
}

float ActionMap::axis(std::string_view name) const {
    const int i = axis_index(name);
    return i < 0 ? 0.0f : axis(i);
}

bool ActionMap::button(std::string_view name) const {
    const int i = button_index(name);
    return i >= 0 && button(i);
}

bool ActionMap::pressed(std::string_view name) const {
    const int i = button_index(name);
    return i >= 0 && button_state_[static_cast<std::size_t>(i)].down && !button_state_[static_cast<std::size_t>(i)].was_down;
}

bool ActionMap::released(std::string_view name) const {
    const int i = button_index(name);
    return i >= 0 && !button_state_[static_cast<std::size_t>(i)].down && button_state_[static_cast<std::size_t>(i)].was_down;
}

std::uint64_t ActionMap::state_hash() const {
    StateHasher h;
    h.span(std::span<const float>(axis_values_));
    for (const ButtonState& b : button_state_) h.value(static_cast<std::uint8_t>(b.down));
    h.value(head_.position).value(head_.orientation).value(static_cast<std::uint8_t>(head_.tracked));
    h.value(aim_.origin).value(aim_.direction).value(static_cast<std::uint8_t>(aim_.from_device));
    return h.digest();
}

}  // namespace cave
