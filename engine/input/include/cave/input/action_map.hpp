#pragma once
// The input action map, in the style of Unity's Input Manager: the game asks for named
// axes and buttons ("MoveX", "Spray"), a JSON file (content/input/*.json) binds them to
// device channels ("keyboard.W", "wiimote.0.button.B", "gpio.extinguisher.lever",
// "wiimote.0.stick.x", "mouse.dx"). An action may have several bindings; the one with the
// largest magnitude wins. Axis settings, as in Unity:
//   - digital bindings (a positive and an optional negative button) move the value towards
//     +1/-1 at `sensitivity` units per second and back towards 0 at `gravity` per second
//     when released; with `snap` pressing the opposite way starts from 0 at once;
//   - analog bindings (sticks, triggers): |x| below `dead_zone` reads 0, the rest is
//     rescaled to reach 1 at full deflection, times `sensitivity`, clamped to [-1, 1];
//   - relative bindings (mouse motion): the step's summed delta times `sensitivity`;
//   - `invert` negates the result.
// The head pose comes from a tracker channel, or a fixed pose when none streams, which
// two look axes can turn (mouse-look on a desktop).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/core/math.hpp"
#include "cave/hal/device_hub.hpp"

namespace cave {

struct AxisBinding {
    std::string positive, negative;  // digital: buttons/keys/lines
    std::string axis;  // analog or relative: an element of an axes/vector stream
    float scale = 1.0f;  // per-binding factor (e.g. mouse counts to axis units)
};

struct AxisConfig {
    std::string name;
    std::vector<AxisBinding> bindings;
    float dead_zone = 0.0f;
    float sensitivity = 1.0f;
    float gravity = 0.0f;  // 0: a released digital axis snaps back at once
    bool snap = false;
    bool invert = false;
};

struct ButtonConfig {
    std::string name;
    std::vector<std::string> bindings;
};

struct HeadConfig {
    std::string channel;  // a pose stream ("head.0.pose"); empty: fixed
    // Further trackers of the same head ("kinect.1.head": a second camera). Each stream's
    // latest confident pose counts while it is younger than `fresh_s`; the head is then the
    // confidence-weighted mean of those within `agree_m` of the most confident (another
    // person's head does not pull it), facing as the most confident one does. With one
    // tracker reporting, its pose as it is.
    std::vector<std::string> more_channels;
    float agree_m = 0.15f;
    double fresh_s = 0.1;
    vec3 position{0.0f, 1.7f, 0.0f};
    float min_confidence = 0.5f;  // poses below it are ignored (the last good one stays)
    // Desktop mouse-look: while no tracker streams, these axes turn the fixed head (yaw and
    // pitch in radians per unit of axis value; pitch is held within +-85 degrees).
    std::string look_x, look_y;  // axis names, e.g. "LookX", "LookY"; empty: no mouse-look
};

// The extinguisher's aim ray: from a device's pose stream (the Wii remote's "aim", local
// -z along the ray) while it is confident, held briefly through dropouts, else from the
// head along the view direction (mouse-look on a desktop: "the mouse aims").
struct AimInputConfig {
    std::string channel;  // a pose stream ("wiimote.0.aim"); empty: always the view
    float min_confidence = 0.5f;
    float hold_seconds = 0.3f;  // a lost device ray is kept this long before the view takes over
    vec3 view_offset{0.2f, -0.5f, 0.0f};  // the view fallback's origin, head frame (right hand, hip)
};

struct ActionMapConfig {
    std::vector<AxisConfig> axes;
    std::vector<ButtonConfig> buttons;
    HeadConfig head;
    AimInputConfig aim;
};

// Throws ConfigError naming the file and field.
ActionMapConfig parse_action_map(const JsonDocument& doc);
ActionMapConfig load_action_map(const std::filesystem::path& file);

struct AimRay {
    vec3 origin{0.0f, 1.2f, 0.0f};
    vec3 direction{0.0f, 0.0f, -1.0f};  // unit
    bool from_device = false;  // false: the view fallback
};

struct TrackedHead {
    vec3 position{0.0f, 1.7f, 0.0f};
    quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    bool tracked = false;  // false: the configured fixed pose
};

class ActionMap {
public:
    explicit ActionMap(ActionMapConfig config);

    // Resolves the bindings against a hub's streams. Bindings naming channels that are not
    // there (no Wii remote on a desktop) stay unbound and are listed, not errors.
    void bind(const std::vector<HubStream>& streams);
    const std::vector<std::string>& unbound() const { return unbound_; }
    bool is_bound(std::string_view channel) const;  // a binding's channel that resolved
    // The device the player uses: the last one whose bound button went down (or stick past
    // half way); before any, the Wii remote, else the keyboard, else a gamepad of the
    // session. "wiimote.0", "keyboard", "gamepad.0", "mouse", "gpio.extinguisher"; empty
    // without bindings. Presentation only: it is no part of the state hash.
    std::string input_device() const;
    const std::string& pressed_device() const { return active_device_; }  // the last one pressed; empty before any

    void feed(const Sample& s);  // a sample from the hub (any stream; unbound ones are ignored)
    void update(double dt);  // once per fixed step, after the step's samples

    int axis_index(std::string_view name) const;  // -1 if there is no such axis
    int button_index(std::string_view name) const;
    float axis(int index) const { return axis_values_.at(static_cast<std::size_t>(index)); }
    float axis(std::string_view name) const;
    bool button(int index) const { return button_state_.at(static_cast<std::size_t>(index)).down; }
    bool button(std::string_view name) const;
    bool pressed(std::string_view name) const;  // went down in the last update
    bool released(std::string_view name) const;  // went up in the last update
    const TrackedHead& head() const { return head_; }
    const AimRay& aim() const { return aim_; }
    const ActionMapConfig& config() const { return config_; }

    std::uint64_t state_hash() const;

private:
    struct Source {  // one element of one stream, e.g. bit 2 of wiimote.0/buttons
        std::uint16_t stream;
        int element;  // bit / value / component index; -1: the whole stream (a GPIO line)
        float value = 0;  // current reading (digital 0/1, analog as read)
        float delta = 0;  // relative: summed since the last update
        bool relative = false;
        std::string device;  // the stream's device ("keyboard", "wiimote.0")
    };
    struct ResolvedAxis {
        struct Binding {
            int positive = -1, negative = -1, analog = -1;  // source indices
            float scale = 1.0f;
        };
        std::vector<Binding> bindings;
        float digital_value = 0;  // the sensitivity/gravity integrator
    };
    struct ButtonState {
        std::vector<int> sources;
        bool down = false, was_down = false;
    };
    int resolve(const std::string& channel, const std::vector<HubStream>& streams);

    ActionMapConfig config_;
    std::vector<Source> sources_;
    std::vector<std::vector<int>> sources_of_stream_;
    std::vector<ResolvedAxis> axes_;
    std::vector<float> axis_values_;
    std::vector<ButtonState> button_state_;
    struct HeadReport {  // a head tracker's latest confident pose
        int stream = -1;
        vec3 position{0.0f};
        quat orientation{1, 0, 0, 0};
        float confidence = 0;
        double age = 1e9;  // seconds since it came
    };
    void fuse_head();
    std::vector<HeadReport> head_reports_;  // channel first, then more_channels
    int aim_stream_ = -1;
    AimRay device_aim_;
    double device_aim_age_ = 1e9;
    AimRay aim_;
    int look_x_ = -1, look_y_ = -1;
    float yaw_ = 0, pitch_ = 0;
    TrackedHead head_;
    std::vector<std::string> unbound_;
    std::vector<std::string> bound_channels_;
    std::string active_device_;
};

}  // namespace cave
