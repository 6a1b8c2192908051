#include "cave/run/run_console.hpp"

#include <algorithm>
#include <chrono>

#include "cave/console/console_device.hpp"
#include "cave/options/args.hpp"
#include "cave/render/image.hpp"
#include "cave/play/training_game.hpp"
#include "cave/play/training_state.hpp"
#include "cave/run/run_plan.hpp"

namespace cave {

// The game's state to the channel after a step: at most every 100 ms of wall time, and at
// once after an event (a PASS step, an instructor's action taken in, a pause, the end: each
// of them is an event).
class StatePublisher {
public:
    explicit StatePublisher(std::shared_ptr<ConsoleChannel> channel) : channel_(std::move(channel)) {}

    void operator()(const TrainingGame& game) {
        const auto now = std::chrono::steady_clock::now();
        if (game.events().size() == events_sent_ && now - last_ < std::chrono::milliseconds(100)) return;
        publish(game, now);
    }

    void publish(const TrainingGame& game, std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now()) {
        std::vector<std::string> events;
        const auto& all = game.events();
        for (std::size_t i = events_sent_; i < all.size(); ++i) events.push_back(training_event_json(all[i].t, all[i].kind, all[i].detail).dump());
        events_sent_ = all.size();
        last_ = now;
        channel_->publish(training_state_json(game).dump(), std::move(events));
    }

private:
    std::shared_ptr<ConsoleChannel> channel_;
    std::size_t events_sent_ = 0;
    std::chrono::steady_clock::time_point last_{};
};

namespace {

// Every screen's part of a written frame, shrunk to at most 320 pixels wide, as PNG for the
// console -- at most twice a second.
class WallThumbnails {
public:
    WallThumbnails(std::shared_ptr<ConsoleChannel> channel, DisplayConfig display) : channel_(std::move(channel)), display_(std::move(display)) {}

    void operator()(std::uint64_t, const ImageRgba8& image) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < std::chrono::milliseconds(500)) return;
        last_ = now;
        for (const Screen& s : display_.screens) {
            const PixelRect& v = s.viewport;
            const ImageRgba8 wall = crop_image(image, static_cast<std::uint32_t>(v.x), static_cast<std::uint32_t>(v.y), v.width, v.height);
            if (wall.width == 0 || wall.height == 0) continue;
            channel_->set_wall_image(s.name, std::make_shared<const std::string>(encode_png(shrink(wall))));
        }
    }

private:
    static ImageRgba8 shrink(const ImageRgba8& image) {
        const std::uint32_t k = (image.width + 319) / 320;
        if (k <= 1) return image;
        ImageRgba8 out;
        out.width = image.width / k;
        out.height = std::max(1u, image.height / k);
        out.pixels.resize(std::size_t{out.width} * out.height * 4);
        for (std::uint32_t y = 0; y < out.height; ++y)
            for (std::uint32_t x = 0; x < out.width; ++x)
                for (int c = 0; c < 4; ++c) {
                    unsigned sum = 0;
                    for (std::uint32_t dy = 0; dy < k; ++dy)
                        for (std::uint32_t dx = 0; dx < k; ++dx) sum += image.at(x * k + dx, y * k + dy)[c];
                    out.pixels[(std::size_t{y} * out.width + x) * 4 + static_cast<std::size_t>(c)] = static_cast<std::uint8_t>(sum / (k * k));
                }
        return out;
    }

    std::shared_ptr<ConsoleChannel> channel_;
    DisplayConfig display_;
    std::chrono::steady_clock::time_point last_{};
};

void add_binding(ActionMapConfig& actions, const std::string& button, const std::string& channel) {
    for (ButtonConfig& b : actions.buttons)
        if (b.name == button) {
            if (std::find(b.bindings.begin(), b.bindings.end(), channel) == b.bindings.end()) b.bindings.push_back(channel);
            return;
        }
    actions.buttons.push_back({button, {channel}});
}

}  // namespace

void add_console_bindings(ActionMapConfig& actions) {
    const std::string d = std::string(console_device_id) + ".";
    add_binding(actions, "InstructorHold", d + "pause");
    add_binding(actions, "InstructorResume", d + "resume");
    add_binding(actions, "InstructorEscalate", d + "escalate");
    add_binding(actions, "InstructorRekindle", d + "rekindle");
    add_binding(actions, "InstructorBreak", d + "fail_extinguisher");
    add_binding(actions, "InstructorRestore", d + "restore_extinguisher");
    add_binding(actions, "InstructorReset", d + "reset");
}

std::optional<ConsolePlan> plan_console(const RunOptions& o, RunPlan& plan) {
    if (!o.console || plan.render_node) return std::nullopt;
    if (!plan.training) throw cli::UsageError("--console shows a training scenario: give --scenario NAME (or --replay a scenario's recording)");
    ConsolePlan c;
    parse_console_address(*o.console, c.settings);  // checked by the parser already
    if (o.console_token) c.settings.token = *o.console_token;
    if (plan.records) c.settings.records = plan.records->file;
    else if (o.records) c.settings.records = *o.records;
    c.channel = std::make_shared<ConsoleChannel>();
    const bool replay = std::holds_alternative<ReplayInput>(plan.session.input);
    c.channel->set_accepts_actions(!replay);
    if (!replay) {
        add_console_bindings(plan.session.actions);
        plan.session.extra_devices.push_back([channel = c.channel] { return make_console_device(channel); });
    }
    c.publisher = std::make_shared<StatePublisher>(c.channel);
    if (RenderSettings* r = plan.session.render ? &*plan.session.render : nullptr; r && !r->window && r->display)
        r->frame_tap = [thumbnails = std::make_shared<WallThumbnails>(c.channel, *r->display)](std::uint64_t frame, const ImageRgba8& image) {
            (*thumbnails)(frame, image);
        };
    plan.training->game->set_observer([publisher = c.publisher](const TrainingGame& g) { (*publisher)(g); });
    return c;
}

void plan_pause_menu(const RunOptions& o, RunPlan& plan) {
    if (!o.window || !plan.training || plan.render_node || !std::holds_alternative<LiveInput>(plan.session.input)) return;
    std::shared_ptr<ConsoleChannel> channel = plan.console ? plan.console->channel : nullptr;
    if (!channel) {  // the console's device without its server: the menu is the instructor at the desk
        channel = std::make_shared<ConsoleChannel>();
        add_console_bindings(plan.session.actions);
        plan.session.extra_devices.push_back([channel] { return make_console_device(channel); });
    }
    plan.training->game->set_menu_actions([channel](const std::string& action) { return channel->push_action(action).has_value(); });
}

std::unique_ptr<ConsoleServer> start_console(const RunPlan& plan) {
    if (!plan.console) return nullptr;
    const Json floor_plans = training_plan_json(*plan.training->game, plan.display ? &plan.display->config : nullptr);
    return std::make_unique<ConsoleServer>(plan.console->settings, make_live_backend(plan.console->channel, floor_plans));
}

void end_console(const RunPlan& plan) {
    if (!plan.console) return;
    plan.console->publisher->publish(*plan.training->game);
    plan.console->channel->close();
}

}  // namespace cave
