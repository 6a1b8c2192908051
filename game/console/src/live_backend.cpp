// The console of a live session: the state the session last published, its events as they
// come, the walls' latest images, and the instructor's actions queued for its next step.
#include <chrono>

#include "cave/console/console_requests.hpp"
#include "cave/console/console_server.hpp"

namespace cave {

namespace {

class LiveBackend final : public ConsoleBackend {
public:
    LiveBackend(std::shared_ptr<ConsoleChannel> channel, Json plan) : channel_(std::move(channel)), plan_(std::move(plan)) {}

    Json info() const override {
        const auto u = channel_->latest();
        return {{"mode", "live"}, {"walls", channel_->walls()}, {"actions", console_actions()}, {"ended", u.closed}};
    }

    ConsoleAnswer state(std::optional<double> t) override {
        if (t) return {400, json_error("a live console shows the state now: leave out t (cave debrief seeks)")};
        const auto u = channel_->latest();
        if (!u.state) return {503, json_error("the session has not started yet")};
        return {200, *u.state};
    }

    ConsoleAnswer plan() override { return {200, plan_.dump()}; }

    ConsoleAnswer instructor(const std::string& action) override {
        const auto ticket = channel_->push_action(action);
        if (!ticket) {
            const bool ended = channel_->latest().closed;
            return {409, json_error(ended ? "the session has ended" : "this session takes no actions: a replay's are its recording's")};
        }
        // The answer is the state once the session has taken the action in (its next step).
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
        ConsoleChannel::Update u = channel_->latest();
        while (u.actions_applied < *ticket && !u.closed && std::chrono::steady_clock::now() < deadline)
            u = channel_->wait_newer(u.version, std::chrono::milliseconds(100));
        if (!u.state) return {503, json_error("the session has not started yet")};
        return {u.actions_applied < *ticket ? 202 : 200, *u.state};  // 202: queued, not yet taken in
    }

    ConsoleAnswer wall(const std::string& name, std::optional<double> t) override {
        if (t) return {400, json_error("a live console shows each wall's latest image: /api/walls/NAME.png")};
        const auto png = channel_->wall_image(name);
        if (!png) return {404, json_error("no image of a wall '" + name + "' (the session renders none, or not yet)")};
        return {200, *png, "image/png"};
    }

    ConsoleChannel* channel() override { return channel_.get(); }

private:
    std::shared_ptr<ConsoleChannel> channel_;
    Json plan_;
};

}  // namespace

std::unique_ptr<ConsoleBackend> make_live_backend(std::shared_ptr<ConsoleChannel> channel, Json plan) {
    return std::make_unique<LiveBackend>(std::move(channel), std::move(plan));
}

}  // namespace cave
