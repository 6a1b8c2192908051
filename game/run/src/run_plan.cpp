#include "cave/console/console_device.hpp"
#include "cave/run/run_plan.hpp"
#include "cave/run/run_prediction.hpp"
#include "cave/run/run_view.hpp"
#include "cave/run/run_desktop.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>

#include "cave/cluster/mpi_link.hpp"
#include "cave/cluster/screen_assignment.hpp"
#include "cave/core/hash.hpp"
#include "cave/options/args.hpp"
#include "cave/options/content_paths.hpp"
#include "cave/play/trainee_bot.hpp"
#include "cave/play/training_game.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/step_log.hpp"
#include "cave/session/device_catalog.hpp"

namespace cave {

namespace {

std::string file_hash(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return hex64(fnv1a64(bytes));
}

std::string recorded_extra(const SessionMetadata& m, const char* key) {
    const auto it = m.extra.find(key);
    return it == m.extra.end() ? std::string() : it->second;
}

// Which streams of a recording there are, by channel ("kinect.0/depth").
bool has_stream(const McapReader& recording, const std::string& channel) {
    for (const auto& [id, c] : recording.channels())
        if (c.topic == channel) return true;
    return false;
}

// The session's length, seed and clock before the recording or the scenario say more.
void plan_basics(const RunOptions& o, const std::filesystem::path& content, SessionConfig& s) {
    s.scene = o.scene ? std::filesystem::path(*o.scene) : content / "scenes" / "demo.json";
    s.fps = o.fps;
    // Headless runs default to 150 frames; a window runs until closed unless told otherwise.
    s.seconds = o.seconds ? *o.seconds : static_cast<double>(o.frames.value_or(o.window ? 0 : 150)) / s.fps;
    s.clock.step = seconds_to_ns(o.step_ms * 1e-3);
    s.seed = o.seed.value_or(1);
    s.threads = o.threads;
    s.realtime = o.realtime;
}

// A replay: the recording opened once, its metadata read once; its seed, scene and length
// unless the options say otherwise. Returns the recorded display when it is here.
std::optional<std::filesystem::path> plan_replay(const RunOptions& o, RunPlan& plan, ReplayInput& replay) {
    SessionConfig& s = plan.session;
    const std::string& file = *o.replay;
    plan.replay = std::make_shared<const McapReader>(file);  // RecordError (exit 1) when it is not a recording
    const McapReader& recording = *plan.replay;
    if (!recording.intact()) {
        std::cerr << "cave run: warning: " << file << " is damaged (" << recording.damage().front().what << "); replaying the "
                  << recording.message_count() << " messages recovered\n";
    }
    plan.recorded = recorded_session(recording);
    replay.recording = plan.replay;
    // A live session's step log places every sample in the step it came in.
    replay.options.steps = StepLog::read(recording);
    if (replay.options.steps && replay.options.steps->undecodable() > 0)
        std::cerr << "cave run: warning: " << file << ": its step log ends early (" << replay.options.steps->first_error() << ")\n";
    replay.options.skip = static_cast<std::uint64_t>(seconds_to_ns(o.replay_from));
    replay.options.loop = o.replay_loop;
    if (recorded_extra(plan.recorded, "clock") == "session") replay.options.session_time = true;
    if (!o.seed) s.seed = plan.recorded.seed;
    // With --from-attachments the files the recording names are its attached ones, where it has them.
    const auto recorded_file = [&](const char* key) {
        std::string named = recorded_extra(plan.recorded, key);
        if (plan.attached && !named.empty())
            if (const auto attached = plan.attached->find(named)) named = attached->string();
        return named;
    };
    if (const std::string scene = recorded_file("scene"); !scene.empty() && !o.scene) {
        if (std::filesystem::exists(scene)) s.scene = scene;
        else std::cerr << "cave run: warning: the recorded scene " << scene << " is not here; using " << s.scene.string() << "\n";
    }
    if (!o.seconds && !o.frames) {
        if (replay.options.steps) {
            // As many frames as the recorded session ran: the last whose steps the log holds.
            const double frames = std::ceil(ns_to_seconds(replay.options.steps->covered_until()) * s.fps - 1e-6);
            s.seconds = std::max(0.0, frames / s.fps - o.replay_from);
        } else {
            const std::uint64_t start = recording_start(recording), end = recording_end(recording);
            s.seconds = std::max(0.0, ns_to_seconds(static_cast<Nanoseconds>(end - start)) - o.replay_from) + 1.0 / s.fps;
        }
    }
    const std::string display = recorded_file("display");
    if (display.empty() || o.display) return std::nullopt;
    if (std::filesystem::exists(display)) return std::filesystem::path(display);
    std::cerr << "cave run: warning: the recorded display " << display << " is not here\n";
    return std::nullopt;
}

ResolvedDisplay resolve_display(const std::filesystem::path& file) {
    ResolvedDisplay d;
    d.file = std::filesystem::absolute(file);
    d.config = load_display_config(d.file);  // ConfigError names the file and field
    d.hash = file_hash(d.file);
    return d;
}

// The head source, set once: which stream the action map follows, and which depth cameras'
// frames the head tracker follows (recorded or live). Their configs are read now, so a
// missing or bad one stops the session before it starts.
struct HeadSource {
    std::string name = "recorded";  // recorded, kinect, a tracker (dtrack, natnet, vrpn) or fixed
    bool second_camera = false;  // kinect: kinect.1's head fused with kinect.0's
    HeadTrackedCameras track;
};

HeadSource plan_head_source(const RunOptions& o, const RunPlan& plan) {
    HeadSource h;
    const std::string recorded = recorded_extra(plan.recorded, "head_source");
    h.name = o.head_source.value_or(plan.replay && !recorded.empty() ? recorded : "recorded");
    if (o.devices) {
        HeadTrackedCameras cameras;
        for (const std::string& id : *o.devices)
            if (is_depth_camera(id)) cameras[id] = kinect_config(plan.content, id);  // ConfigError / runtime_error: exit 1
        if (h.name == "kinect") {
            h.second_camera = cameras.count("kinect.1") > 0;
            h.track = std::move(cameras);
        }
    } else if (plan.replay && h.name == "kinect") {
        // Per camera: recorded depth to track, or its recorded head to replay.
        const McapReader& r = *plan.replay;
        const auto depth = [&](const std::string& camera) { return has_stream(r, camera + "/depth"); };
        const auto head = [&](const std::string& camera) { return has_stream(r, camera + "/head"); };
        if (!depth("kinect.0") && !head("kinect.0"))
            throw cli::UsageError("--head-source kinect: " + *o.replay + " has no kinect.0/depth stream to track");
        for (const char* camera : {"kinect.0", "kinect.1"})
            if (depth(camera) && !head(camera)) h.track[camera] = kinect_config(plan.content, camera);  // ConfigError / runtime_error: exit 1
        h.second_camera = depth("kinect.1") || head("kinect.1");
    }
    if (const HeadPoseTracker* t = find_head_tracker(h.name); t && plan.replay && !has_stream(*plan.replay, std::string(t->device) + "/pose"))
        throw cli::UsageError("--head-source " + h.name + ": " + *o.replay + " has no " + t->device + "/pose stream");
    return h;
}

// The action map, and what the head source and the display change in it. The game's
// untracked trainee stands at the action map's head height in a CAVE; at a desktop screen
// the head is the display's (seated), for the view and the aim alike -- rendered or not.
ActionMapConfig plan_actions(const RunOptions& o, RunPlan& plan, HeadTrackedCameras& track_heads) {
    HeadSource head = plan_head_source(o, plan);
    plan.head_source = head.name;
    track_heads = std::move(head.track);
    const std::filesystem::path file = o.input ? std::filesystem::path(*o.input) : plan.content / "input" / "default.json";
    ActionMapConfig actions = load_action_map(file);
    if (head.name == "kinect") {
        follow_kinect_head(actions, head.second_camera);
    } else if (const HeadPoseTracker* tracker = find_head_tracker(head.name)) {
        follow_tracker_head(actions, *tracker);
    } else if (head.name == "fixed") {
        actions.head.channel.clear();
        actions.head.more_channels.clear();
    }
    if (plan.training && plan.display && !o.head && plan.display->config.screens.size() <= 1)
        actions.head.position = plan.display->config.default_head;
    plan_desktop_input(o, plan, actions);
    return actions;
}

RenderSettings plan_render(const RunOptions& o, const RunPlan& plan) {
    RenderSettings render;
    std::tie(render.width, render.height) =
        o.size.value_or(o.window ? std::pair<std::uint32_t, std::uint32_t>{1280, 720} : std::pair<std::uint32_t, std::uint32_t>{960, 540});
    render.out_dir = plan.out_dir;
    render.gpu = o.gpu;
    render.renderer = o.renderer;
    render.camera = o.camera;
    render.window = o.window;
    render.fullscreen = o.fullscreen;
    render.span = o.span;
    render.vsync = o.vsync;
    render.every = o.every.value_or(plan.training ? 10 : 1);
    render.wall_images = o.wall_images;
    render.wall_windows = o.wall_windows;
    if (plan.display) {
        DisplayConfig display = plan.display->config;
        if (o.window && stereo_output(display.stereo) != StereoOutput::single && display.stereo != StereoMode::quad_buffer) {
            throw cli::UsageError(std::string("--window shows one image per frame; stereo mode ") + to_string(display.stereo) + " of " +
                                  plan.display->file.string() + " makes two (run it headless, or use side_by_side, top_bottom or quad_buffer)");
        }
        if (o.size) display = display.scaled(static_cast<double>(render.width) / display.width);
        render.width = display.width;
        render.height = display.height;
        render.head.position = o.head.value_or(display.default_head);
        render.head.orientation = glm::angleAxis(glm::radians(static_cast<float>(o.yaw_deg)), vec3(0, 1, 0));
        // The game's untracked trainee in a CAVE stands at the action map's head height.
        if (plan.training && !o.head && display.screens.size() > 1) render.head.position = plan.session.actions.head.position;
        render.rig_mode = o.rig_mode;
        render.display = std::move(display);
    }
    return render;
}

audio::AudioSettings plan_audio(const RunOptions& o, const RunPlan& plan, std::vector<std::filesystem::path>& sound_dirs) {
    audio::AudioSettings a;
    // The room's speakers come with its display config (the Kassel CAVE: 5.1).
    const std::string layout = o.audio_layout.value_or(plan.display ? plan.display->config.speakers : "stereo");
    if (!audio::parse_speaker_layout(layout, a.layout)) throw cli::UsageError("--audio-layout expects stereo or 5.1, got '" + layout + "'");
    if (o.audio_wav) {
        a.wave_file = std::filesystem::absolute(*o.audio_wav);
        std::error_code ec;
        std::filesystem::create_directories(a.wave_file.parent_path(), ec);
    }
    a.device = o.audio_device.value_or("");
    a.hrtf = o.hrtf;
    a.lockstep = !o.window && !a.wave_file.empty();  // headless into a file: the session's own time (docs/audio.md)
    // A designer's content/sounds first, then the generated ones beside the program
    // (build/content/sounds); a clip in neither is synthesised.
    sound_dirs.push_back(plan.content / "sounds");
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) sound_dirs.push_back(exe.parent_path().parent_path() / "content" / "sounds");
    return a;
}

// What a replay needs to run the session again: seed, scene, display, and hashes of the
// files, so a changed file shows.
RecordSettings plan_record(const RunOptions& o, const RunPlan& plan) {
    const SessionConfig& s = plan.session;
    RecordSettings r;
    r.file = o.record ? std::filesystem::path(*o.record) : plan.out_dir / "kept.mcap";
    if (o.record_ring) {
        r.ring = seconds_to_ns(*o.record_ring);
        r.ring_bytes = static_cast<std::size_t>(o.ring_mb * 1024.0 * 1024.0);
    }
    if (o.record_compression) r.compression = compression_named(*o.record_compression);
    SessionMetadata& m = r.metadata;
    m.scenario = plan.training ? plan.training->scenario : o.scenario.value_or(plan.replay ? plan.recorded.scenario : "demo");
    if (plan.training && plan.training->bot) m.extra["bot"] = to_string(plan.training->bot->profile());
    if (plan.training && plan.training->game->one_screen_start()) m.extra["start"] = "one_screen";
    if (!plan.input_settings.empty()) m.extra["input_settings"] = plan.input_settings;
    if (!plan.prediction.empty()) m.extra["prediction"] = plan.prediction;
    m.seed = s.seed;
    m.trainee = plan.trainee;
    m.engine_version = CAVE_VERSION;
    m.extra["scene"] = std::filesystem::absolute(s.scene).string();
    m.config_hashes["scene"] = file_hash(s.scene);
    m.config_hashes["input"] = file_hash(o.input ? std::filesystem::path(*o.input) : plan.content / "input" / "default.json");
    if (s.render && plan.display) {
        m.extra["display"] = plan.display->file.string();
        m.config_hashes["display"] = plan.display->hash;
    }
    m.extra["fps"] = std::to_string(s.fps);
    m.extra["step_ms"] = std::to_string(static_cast<double>(s.clock.step) * 1e-6);
    if (plan.replay) m.extra["replayed_from"] = plan.replay->path().string();
    // The files that made it, attached to the recording (with the devices' configs).
    r.content = plan.content;
    r.attach.push_back(s.scene);
    if (plan.training) r.attach.push_back(plan.content / "scenarios" / (plan.training->scenario + ".json"));
    r.attach.push_back(o.input ? std::filesystem::path(*o.input) : plan.content / "input" / "default.json");
    if (plan.display) r.attach.push_back(plan.display->file);  // what the simulation takes from it (a seated head) too
    if (plan_view(o, plan) == "third-person") m.extra["view"] = "third-person";
    if (o.head_source) m.extra["head_source"] = *o.head_source;
    else if (plan.replay && plan.recorded.extra.count("head_source")) m.extra["head_source"] = plan.recorded.extra.at("head_source");
    if (const auto* resume = std::get_if<ResumeInput>(&s.input); resume && resume->recording) {
        m.extra["resumed_from"] = resume->recording->path().string();
        m.extra["resume_frame_asked"] = std::to_string(*o.resume_frame);  // the launcher's; the summary says where it went on
    }
    return r;
}

void plan_cluster(const RunOptions& o, RunPlan& plan, MpiLink& link) {
    SessionConfig& s = plan.session;
    if (!s.render || !plan.display) throw cli::UsageError("--cluster draws a display rig's screens: give --display FILE (or a --scenario)");
    plan.screen_rank = assign_screens(*s.render->display, link.size(), plan.display->file.string());  // ConfigError for a bad "node"
    if (o.wall_windows && std::find(plan.screen_rank.begin(), plan.screen_rank.end(), 0u) != plan.screen_rank.end())
        throw cli::UsageError("--wall-windows: the master shows no window, but it draws a screen (run 2 or more ranks, pin no screen to node 0)");
    ClusterSettings cluster;
    cluster.link = &link;
    cluster.screen_rank = plan.screen_rank;
    cluster.resume_frame = o.resume_frame.value_or(0);
    cluster.progress_file = plan.out_dir / "cluster-progress.json";
    s.cluster = cluster;
    if (plan.render_node) {
        // The master alone has the devices' sound and keeps the recording.
        s.audio.reset();
        s.record.reset();
    }
}

}  // namespace

RunPlan plan_run(const RunOptions& o, MpiLink* link) {
    RunPlan plan;
    plan.render_node = link && !link->master();
    plan.content = find_content_dir(o.content);
    plan.out_dir = o.out;
    if (o.from_attachments) {
        plan.attached = attached_content(McapReader(*o.replay), plan.content, plan.out_dir / "recording-content");
        plan.content = plan.attached->dir;
    }
    SessionConfig& s = plan.session;
    plan_basics(o, plan.content, s);

    ReplayInput replay;
    std::optional<std::filesystem::path> display_file = o.display;
    if (o.replay) {
        if (auto recorded = plan_replay(o, plan, replay)) display_file = recorded;
    }
    // A training scenario (named, or the one the replayed recording was made in).
    if (const auto scenario = training_scenario(o, plan.content, plan.replay ? plan.recorded.scenario : std::string())) {
        plan.training = setup_training(*scenario, o, plan.content, replay.options.steps != nullptr, s);
        if (!display_file) display_file = default_training_display(plan.content, o.window);
    }
    // The demo's cloth banner, for a scene that does not have it (the session adds a prefab
    // the scene instantiates itself only once).
    if (o.banner) s.prefabs.push_back(plan.content / "prefabs" / "banner.json");
    if (display_file) plan.display = resolve_display(*display_file);

    HeadTrackedCameras track_heads;
    s.actions = plan_actions(o, plan, track_heads);
    // A recording with the console's actions replays them as the console's twins of the F-keys.
    if (plan.replay && has_stream(*plan.replay, std::string(console_device_id) + "/actions")) add_console_bindings(s.actions);
    // The input source: one of them.
    if (plan.replay) {
        replay.track_heads = track_heads;
        s.input = std::move(replay);
    } else if ((o.devices || o.window) && std::holds_alternative<std::monostate>(s.input)) {
        LiveInput live{o.devices.value_or(std::vector<std::string>{}), plan.content, track_heads};
        if (o.resume_from) {
            // The master alone replays its recording (a render node on another machine need not have it).
            std::shared_ptr<const McapReader> recording = plan.render_node ? nullptr : std::make_shared<const McapReader>(*o.resume_from);
            s.input = ResumeInput{std::move(live), std::move(recording)};
        } else {
            s.input = std::move(live);
        }
        if (o.cluster) s.realtime = true;  // a live session runs at the trainee's pace
    }
    if (!o.no_render) {
        s.render = plan_render(o, plan);
        s.render->third_person = plan_third_person(o, plan);
    }
    plan_desktop_display(o, plan);
    if (plan.training && o.prefer_input) plan.training->game->set_preferred_input(*o.prefer_input);
    plan_prediction(o, plan);
    // On one screen (a desktop) the held extinguisher and its hose are drawn; in a CAVE the
    // trainee holds the real one.
    // And the HUD: the instruction, time, agent, PASS and the way on the screen itself.
    if (plan.training) {
        const bool one_screen = !plan.display || plan.display->config.screens.size() <= 1;
        plan.training->game->set_show_held_extinguisher(one_screen);
        plan.training->game->set_screen_hud(one_screen);
        // Where the trainee starts: a scenario may give one screen a start of its own (the
        // first thing to do in view); a replay starts where its recording did, whatever
        // display shows it now.
        const bool recorded_one_screen = plan.recorded.extra.count("start") && plan.recorded.extra.at("start") == "one_screen";
        if (plan.replay ? recorded_one_screen : one_screen) plan.training->game->use_one_screen_start();
    }
    if (o.wants_audio()) s.audio = plan_audio(o, plan, s.sound_dirs);
    plan.trainee = o.trainee.value_or(plan.replay ? plan.recorded.trainee : "");
    if (!plan.trainee.empty()) validate_pseudonym(plan.trainee);  // RecordError before anything runs
    if (o.record || o.record_ring) s.record = plan_record(o, plan);
    // A scenario's report is attached to its recording once written (report_run).
    if (s.record && plan.training && !s.record->ring) s.record->keep_open_after_run = true;
    if (link) plan_cluster(o, plan, *link);
    else if (o.wall_images && (!s.render || !s.render->display))
        throw cli::UsageError("--wall-images writes a display rig's screens: give --display FILE (or a --scenario)");
    plan.records = plan_records(o, plan);
    plan.console = plan_console(o, plan);
    plan_pause_menu(o, plan);
    return plan;
}

}  // namespace cave
