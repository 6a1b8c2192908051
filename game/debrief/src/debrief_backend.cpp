#include "cave/debrief/debrief_backend.hpp"

#include <cstdio>
#include <mutex>

#include "cave/console/console_requests.hpp"

namespace cave::debrief {

namespace {

class DebriefBackend final : public ConsoleBackend {
public:
    DebriefBackend(DebriefOptions options, std::shared_ptr<DebriefReplay> replay) : options_(std::move(options)), replay_(std::move(replay)) {}

    Json info() const override {
        const auto replay = current();
        if (!replay)
            return {{"mode", "debrief"},       {"recording", nullptr},     {"duration_s", 0}, {"walls", Json::array()},
                    {"events", Json::array()}, {"actions", Json::array()}, {"ended", true}};
        Json i = replay->info();
        i["actions"] = Json::array();
        i["ended"] = true;
        return i;
    }

    ConsoleAnswer state(std::optional<double> t) override {
        const auto replay = current();
        if (!replay) return none_open();
        const auto frame = frame_of(*replay, t);
        if (!frame) return {400, json_error(past_the_end(*replay, *t))};
        try {
            return {200, replay->state(*frame)};
        } catch (const DebriefError& e) {
            return {503, json_error(std::string("the replay cannot answer: ") + e.what())};
        }
    }

    ConsoleAnswer plan() override {
        const auto replay = current();
        return {200, replay ? replay->info()["plan"].dump() : "{}"};
    }

    ConsoleAnswer instructor(const std::string&) override {
        return {409, json_error("a debrief replays a recording: its instructor's actions are the recording's")};
    }

    ConsoleAnswer wall(const std::string& name, std::optional<double> t) override {
        if (!t) return {400, json_error("a debrief shows a wall at a moment: /api/frame?t=SECONDS&wall=NAME")};
        const auto replay = current();
        if (!replay) return none_open();
        const auto frame = frame_of(*replay, t);
        if (!frame) return {400, json_error(past_the_end(*replay, *t))};
        if (!replay->info()["viewports"].contains(name)) return {404, json_error("no wall '" + name + "' in this session's display")};
        try {
            return {200, replay->wall_png(*frame, name), "image/png"};
        } catch (const DebriefError& e) {
            return {503, json_error(std::string("the replay cannot draw it: ") + e.what())};
        }
    }

    bool debriefs_records() const override { return true; }

    ConsoleAnswer open_recording(const std::filesystem::path& recording) override {
        std::lock_guard opening(opening_);  // one at a time; the current replay answers meanwhile
        DebriefOptions o = options_;
        o.recording = recording;
        std::shared_ptr<DebriefReplay> next;
        try {
            next = std::make_shared<DebriefReplay>(o);
        } catch (const DebriefError& e) {
            return {422, json_error(std::string("that session cannot be debriefed: ") + e.what())};
        }
        {
            std::lock_guard lock(mutex_);
            replay_ = next;  // requests still running on the old one keep it until they end
        }
        return {200, info().dump()};
    }

private:
    // The frame at t (none: the end), or none for a moment past the session's end (its
    // last frame's own duration is still in it).
    static std::optional<std::uint64_t> frame_of(const DebriefReplay& replay, std::optional<double> t) {
        if (!t) return replay.frames() == 0 ? 0 : replay.frames() - 1;
        if (replay.after_end(*t)) return std::nullopt;
        return replay.frame_at(*t);
    }

    static std::string past_the_end(const DebriefReplay& replay, double t) {
        char text[160];
        std::snprintf(text, sizeof text, "t=%.3f is past the session's end (it lasts %.3f s)", t, replay.duration_s());
        return text;
    }

    static ConsoleAnswer none_open() { return {404, json_error("no session is open: open one from the records page")}; }

    std::shared_ptr<DebriefReplay> current() const {
        std::lock_guard lock(mutex_);
        return replay_;
    }

    DebriefOptions options_;
    mutable std::mutex mutex_;
    std::mutex opening_;
    std::shared_ptr<DebriefReplay> replay_;
};

}  // namespace

std::unique_ptr<ConsoleBackend> make_debrief_backend(DebriefOptions options, std::shared_ptr<DebriefReplay> replay) {
    return std::make_unique<DebriefBackend>(std::move(options), std::move(replay));
}

}  // namespace cave::debrief
