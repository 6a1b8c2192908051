#include "cave/export/foxglove_session.hpp"

#include <algorithm>
#include <memory>
#include <set>

#include "cave/core/hash.hpp"
#include "cave/depth/camera_pose.hpp"
#include "cave/play/training_game.hpp"
#include "cave/record/foxglove.hpp"
#include "cave/record/mcap_rewrite.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/step_log.hpp"
#include "cave/run/run_options.hpp"
#include "cave/run/run_plan.hpp"
#include "cave/session/session.hpp"

namespace cave {

namespace {

// Session time to the recording's log time, as the replay placed the samples: a session
// clock's recording is in session time already; a live one's step log says when each step
// ran; an older live recording counts from its first sample.
class RecordingTime {
public:
    explicit RecordingTime(const McapReader& recording)
        : steps_(StepLog::read(recording)),
          session_clock_(recorded_session(recording).extra["clock"] == "session"),
          start_(recording_start(recording)) {}

    std::uint64_t log_time(Nanoseconds session_time) {
        if (session_clock_) return static_cast<std::uint64_t>(session_time);
        if (steps_) {
            // The session's step ends come from a double clock: allow a nanosecond's rounding.
            const StepLog::Step* s = steps_->step(session_time);
            if (!s) s = steps_->step(session_time - 1);
            if (!s) s = steps_->step(session_time + 1);
            if (s) {
                last_ = {session_time, s->host_time};
                return static_cast<std::uint64_t>(s->host_time);
            }
            // Past the log (or a step it did not keep): on from the last step that it did.
            if (last_.first >= 0) return static_cast<std::uint64_t>(last_.second + (session_time - last_.first));
        }
        return start_ + static_cast<std::uint64_t>(session_time);
    }

private:
    std::shared_ptr<const StepLog> steps_;
    bool session_clock_;
    std::uint64_t start_;
    std::pair<Nanoseconds, Nanoseconds> last_{-1, 0};
};

bool is_warning(const std::string& kind) {
    static const std::set<std::string> warnings = {"squeezed_before_pull", "flashback",          "rekindle",
                                                   "basket_refused",       "smoke_entered",      "door_locked",
                                                   "instructor_rekindle",  "instructor_escalate"};
    return warnings.count(kind) > 0;
}

Json state_schema() {
    const Json number{{"type", "number"}};
    const Json vector{{"type", "object"}, {"properties", {{"x", number}, {"y", number}, {"z", number}}}, {"required", {"x", "y", "z"}}};
    Json s{{"$schema", "http://json-schema.org/draft-07/schema#"},
           {"title", "cave.game_state"},
           {"description", "The training game after a fixed step (game/play/training_game.hpp)"},
           {"type", "object"},
           {"properties",
            {{"timestamp", foxglove_schema("foxglove.Log")["properties"]["timestamp"]},
             {"session_time_s", number},
             {"fire_intensity", number},
             {"burning_cells", {{"type", "integer"}, {"minimum", 0}}},
             {"hrr_kw", number},
             {"agent_kg", number},
             {"holding", {{"type", "boolean"}}},
             {"discharging", {{"type", "boolean"}}},
             {"stage", {{"type", "string"}}},
             {"position", vector},
             {"yaw_rad", number},
             {"score", number}}},
           {"required",
            {"timestamp", "session_time_s", "fire_intensity", "burning_cells", "hrr_kw", "agent_kg", "holding", "discharging", "stage", "position",
             "yaw_rad"}}};
    return s;
}

Json crowd_schema() {
    const Json share{{"type", "number"}, {"minimum", 0}, {"maximum", 1}};
    return Json{{"$schema", "http://json-schema.org/draft-07/schema#"},
                {"title", "cave.crowd_mood"},
                {"description", "The evacuation's crowd after a fixed step: the shares of moods, mean fear, people out"},
                {"type", "object"},
                {"properties",
                 {{"timestamp", foxglove_schema("foxglove.Log")["properties"]["timestamp"]},
                  {"sad", share},
                  {"neutral", share},
                  {"happy", share},
                  {"mean_fear", {{"type", "number"}}},
                  {"panicking", share},
                  {"out", {{"type", "integer"}, {"minimum", 0}}}}},
                {"required", {"timestamp", "sad", "neutral", "happy", "mean_fear", "panicking", "out"}}};
}

mat4 mount_matrix(const CameraPose& pose) {
    mat4 m(pose.rotation);
    m[3] = vec4(pose.position, 1.0f);
    return m;
}

// Where each recorded depth camera sits in the CAVE: its config as the recording attached
// it (devices/kinect.json for kinect.0), else the paper's mount.
std::vector<std::pair<std::string, mat4>> camera_mounts(const McapReader& recording) {
    std::vector<std::pair<std::string, mat4>> mounts;
    for (const RecordedStream& s : recorded_streams(recording)) {
        if (s.info.kind != SampleKind::depth_frame) continue;
        CameraPose pose = paper_kinect_mount();
        for (const McapAttachment& a : recording.attachments()) {
            if (a.name != "devices/kinect.json") continue;
            const Json doc = Json::parse(a.data.begin(), a.data.end(), nullptr, false);
            if (doc.is_object() && doc.contains("pose")) {
                try {
                    pose = parse_camera_pose(ConfigNode(doc["pose"], recording.path().string() + ": attachment " + a.name, "/pose"));
                } catch (const ConfigError&) {
                    // A bad mount in the attached config: the paper's, as the session had to use.
                }
            }
        }
        mounts.emplace_back(s.device, mount_matrix(pose));
    }
    return mounts;
}

FoxgloveExportResult write_export(const McapReader& recording, const FoxgloveExportOptions& options, const std::filesystem::path& file) {
    FoxgloveExportResult result;
    FoxgloveWriter out(file, options.compression);
    std::vector<FoxgloveMessage> game_messages;
    RecordingTime time(recording);

    const std::uint16_t tf = out.add_channel("/tf", foxglove_schema("foxglove.FrameTransforms"));
    const auto mounts = camera_mounts(recording);
    if (!mounts.empty()) {
        Json transforms = Json::array();
        const std::uint64_t at = time.log_time(0);
        for (const auto& [device, m] : mounts) transforms.push_back(foxglove_frame_transform(at, foxglove_rig_frame, device, m));
        game_messages.push_back({tf, at, at, Json{{"transforms", transforms}}.dump()});
    }

    const std::string scenario = recorded_session(recording).scenario;
    if (options.game && !scenario.empty() && scenario != "none") {
        std::vector<std::string> argv = {"--replay", options.recording.string(), "--no-render", "--no-records"};
        if (options.content) argv.insert(argv.end(), {"--content", *options.content});
        const RunPlan plan = plan_run(parse_run_options(argv));
        if (plan.training && plan.training->game) {
            result.scenario = plan.training->scenario;
            TrainingGame& game = *plan.training->game;
            const std::uint16_t state = out.add_channel("/game/state", state_schema());
            const std::uint16_t crowd = game.crowd() ? out.add_channel("/game/crowd", crowd_schema()) : 0;
            const std::uint16_t events = out.add_channel("/game/events", foxglove_schema("foxglove.Log"));
            const Nanoseconds step = plan.session.clock.step;
            std::uint64_t steps = 0;
            std::size_t events_written = 0;
            std::uint64_t at = time.log_time(0);
            // The game's new events, at the time of the step they came in (the game's own
            // clock stops while it is paused; the session's does not).
            const auto write_events = [&](const TrainingGame& g) {
                for (; events_written < g.events().size(); ++events_written) {
                    const TrainingEvent& e = g.events()[events_written];
                    const std::string message = e.detail.empty() ? e.kind : e.kind + ": " + e.detail;
                    const auto level = is_warning(e.kind) ? FoxgloveLogLevel::warning : FoxgloveLogLevel::info;
                    game_messages.push_back({events, at, at, foxglove_log(at, level, e.kind, message).dump()});
                }
            };
            game.set_observer([&](const TrainingGame& g) {
                const Nanoseconds session_time = static_cast<Nanoseconds>(++steps) * step;
                at = time.log_time(session_time);
                const Json stamp = foxglove_time(at);
                const vec3 p = g.position();
                Json s{{"timestamp", stamp},
                       {"session_time_s", ns_to_seconds(session_time)},
                       {"fire_intensity", g.fire().stats().intensity_sum},
                       {"burning_cells", g.fire().stats().burning},
                       {"hrr_kw", g.smoke().total_hrr_kw()},
                       {"agent_kg", g.holding() ? g.extinguisher().remaining_kg() : 0.0},
                       {"holding", g.holding()},
                       {"discharging", g.extinguisher().discharging()},
                       {"stage", g.stage()},
                       {"position", foxglove_vector3(p)},
                       {"yaw_rad", g.yaw()}};
                game_messages.push_back({state, at, at, s.dump()});
                if (g.crowd()) {
                    const CrowdMix m = g.crowd()->mix(g.time());
                    Json c{{"timestamp", stamp},       {"sad", m.sad}, {"neutral", m.neutral}, {"happy", m.happy}, {"mean_fear", m.mean_fear},
                           {"panicking", m.panicking}, {"out", m.out}};
                    game_messages.push_back({crowd, at, at, c.dump()});
                }
                Json transforms = Json::array({foxglove_frame_transform(at, foxglove_world_frame, foxglove_rig_frame, g.rig_to_world())});
                game_messages.push_back({tf, at, at, Json{{"transforms", transforms}}.dump()});
                write_events(g);
            });
            Session session(plan.session);
            const SessionResult run = session.run();
            result.replay_state_hash = run.state_hash;
            game.set_observer({});
            game.session_ended();  // as cave run reports it: a no-op when the game ended it
            write_events(game);  // the session's end (a time limit) comes after its last step
        }
    }
    // In log-time order; at one time, in the order made (a step's state before its events).
    std::stable_sort(game_messages.begin(), game_messages.end(),
                     [](const FoxgloveMessage& a, const FoxgloveMessage& b) { return a.log_time < b.log_time; });
    result.game_messages = game_messages.size();
    const FoxgloveExportStats stats = export_device_streams(recording, out, game_messages, options.copy_records);
    result.device_channels = stats.channels;
    result.device_messages = stats.messages;
    result.undecodable = stats.undecodable;
    out.mcap().add_metadata("foxglove_export", {{"source", options.recording.filename().string()},
                                                {"scenario", result.scenario},
                                                {"replay_state_hash", result.scenario.empty() ? "" : hex64(result.replay_state_hash).substr(2)}});
    out.close();
    return result;
}

}  // namespace

FoxgloveExportResult export_foxglove(const FoxgloveExportOptions& options) {
    if (std::filesystem::exists(options.out) && std::filesystem::exists(options.recording) &&
        std::filesystem::equivalent(options.out, options.recording))
        throw RecordError(options.out.string() + ": the export would overwrite its recording");
    const auto recording = std::make_shared<const McapReader>(options.recording);
    // Written beside OUT and renamed when whole: an export that fails leaves no half file.
    const std::filesystem::path part = options.out.string() + ".part";
    try {
        FoxgloveExportResult result = write_export(*recording, options, part);
        std::filesystem::rename(part, options.out);
        return result;
    } catch (...) {
        std::error_code ec;
        std::filesystem::remove(part, ec);
        throw;
    }
}

FoxgloveExportResult add_foxglove_channels(const std::filesystem::path& recording, const std::optional<std::string>& content) {
    const std::filesystem::path channels = recording.string() + ".foxglove", merged = recording.string() + ".merged";
    FoxgloveExportOptions o;
    o.recording = recording;
    o.out = channels;
    o.content = content;
    o.copy_records = false;
    Compression compression = Compression::zstd;
    {
        const McapReader in(recording);
        if (!in.chunks().empty())
            if (const auto c = compression_named(in.chunks().front().compression.empty() ? "none" : in.chunks().front().compression))
                compression = *c;
    }
    o.compression = compression;
    const FoxgloveExportResult result = export_foxglove(o);
    try {
        {
            const McapReader raw(recording), fox(channels);
            merge_recordings(raw, fox, merged, compression);
        }
        std::filesystem::rename(merged, recording);
    } catch (...) {
        std::error_code ec;
        std::filesystem::remove(channels, ec);
        std::filesystem::remove(merged, ec);
        throw;
    }
    std::filesystem::remove(channels);
    return result;
}

}  // namespace cave
