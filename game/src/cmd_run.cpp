#include <algorithm>
#include <chrono>
#include <map>
#include <unistd.h>
#include <cstdio>
#include <limits>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <tuple>

#include "cave/core/config.hpp"
#include "cli.hpp"
#include "cave/depth/head_tracking_device.hpp"
#include "commands.hpp"
#include "content_paths.hpp"
#include "session_devices.hpp"
#include "cave/audio/audio_engine.hpp"
#include "demo_session.hpp"
#include "display_views.hpp"
#include "cave/core/hash.hpp"
#include "cave/cluster/mpi_link.hpp"
#include "cave/cluster/screen_assignment.hpp"
#include "bench_stats.hpp"
#include "cluster_launcher.hpp"
#include "cave/record/replay.hpp"
#include "render_options.hpp"
#include "training_game.hpp"
#include "trainee_bot.hpp"
#include "training_run.hpp"

namespace cave {

namespace {
constexpr const char* run_usage = R"(usage: cave run [options]

Runs a session headless: the scene simulates at a fixed step on a manual clock and each
presentation frame is rendered (Vulkan; Mesa lavapipe on a machine without a GPU) to
DIR/frame_NNNNN.png. Prints the session summary and its state hash, and writes it to
DIR/summary.json. Until the game exists the session is the demo scene.

options:
  --scene FILE       scene to run (default: <content>/scenes/demo.json)
  --frames N         presentation frames to run (default 150)
  --fps F            presentation frames per second (default 30)
  --seconds S        simulated duration instead of --frames (frames = S * fps)
  --step-ms MS       fixed simulation step in milliseconds (default 10)
  --seed N           random seed (default 1)
  --threads N        worker threads, the main thread included; 0 = every core but one,
                     left to the renderer and the devices (default 0)
  --out DIR          output folder (default out/run)
  --size WxH         frame size in pixels (default 960x540)
  --camera NAME      camera entity to look through (default: the primary camera)
  --display FILE     draw a display rig's views (content/displays/*.json); the frame size is
                     the display's output, or that scaled to --size's width; stereo
                     pairs write frame_N-left.png and frame_N-right.png, anaglyph and
                     column-interleaved modes combine both eyes into frame_N.png
  --head X,Y,Z       with --display: head position in the rig frame, metres
  --yaw DEG          with --display: head yaw
  --mode M           with --display: tracked (default) or paper
  --replay FILE      drive the session from a recording (cave record), in lock-step with the
                     simulation: its devices replayed, its seed, scene, display and length
                     unless --seed, --scene, --display, --frames or --seconds say otherwise;
                     a tracked head moves the display rig
  --replay-from S    with --replay: start S seconds into the recording (seek)
  --head-source S    where the tracked head comes from: recorded (default: the action
                     map's pose channel, head.0.pose), kinect (the depth head tracker on
                     kinect.0's frames, recorded or live, content/devices/kinect.json; a
                     recording that kept kinect.0/head replays that; with a second camera,
                     kinect.1 and kinect-1.json, the two trackers' heads fused), dtrack (an
                     ART DTrack tracker's body, dtrack.0's pose: the tracked glasses), or
                     fixed (no tracking). A replay takes the recorded session's by default
  --replay-loop      with --replay: start over at the end (needs --seconds or --frames)
  --input FILE       the action map (default content/input/default.json)
  --record FILE      keep the session's input (replayed, or a window's keyboard, mouse and
                     gamepad) and its seed, scene and display in an MCAP recording
  --trainee NAME     with --record: the trainee's pseudonym (never a real name)
  --scenario NAME    play a training scenario (content/scenarios/NAME.json: residential,
                     industrial, evacuation; or a scenario file of one's own, FILE.json):
                     the game on the Kassel CAVE display (a window: the desktop), every
                     --every'th frame written, until the fire is out, the agent is spent or
                     the scenario's time limit; writes DIR/report.json and DIR/report.html
                     and prints "state-hash: HEX" last. A --replay of a recording made in
                     a scenario plays that scenario. (For the demo scene, with --record:
                     only the name stored with the recording.)
  --bot PROFILE      with --scenario: a scripted trainee plays it through simulated
                     devices (the Wii remote's bytes, the extinguisher's GPIO edges):
                     pass, aim-high, squeeze-first or no-sweep; --record keeps its devices
  --instructor KEYS  with --bot: the instructor's keys at session times, e.g. F3@40,F1@20
                     (F1 pause/resume, F2 escalate the fire, F3 force a rekindle, F4 make
                     the extinguisher fail / work again, F5 reset), recorded with the rest
  --banner           add the demo scene's PBD cloth banner to a scenario or another scene
                     (a benchmark's load; the demo scene always has it)
  --every N          headless: render and write every Nth frame (default 1; scenarios 10)
  --wall-images      with --display: also write each screen's part of every frame to
                     DIR/wall-NAME/frame_NNNNN.png (what a render cluster's nodes write)
  --cluster          under mpirun: a render cluster, one process per render node. Rank 0
                     runs the session (devices, simulation, sound, recording) and sends a
                     frame packet per frame; every rank draws its screens of the --display
                     (a screen's "node", else round-robin over ranks 1..N-1) and waits at a
                     swap barrier before writing DIR/wall-NAME/frame_NNNNN.png; DIR/
                     cluster-progress.json holds the last frame every wall showed. Every rank
                     gets the same options. See `cave cluster` and docs/cluster.md
  --wall-windows     with --cluster: each render rank shows its screens in a window (its
                     projector's output, frame-locked: the swap barrier sits between drawing
                     and presenting) instead of writing them; needs a display
  --resume-frame K   with --cluster: a restarted job (cave cluster) -- simulate the frames
                     before K without drawing them, then go on from frame K
  --resume-from FILE with --resume-frame and --devices: the live session's own recording
                     up to the restart; it is replayed step for step (its step log) as far
                     as it goes -- the resume frame is then at most its end -- and the live
                     devices go on from there (cave cluster passes it)
  --realtime         headless: keep pace with the wall clock, frame by frame (a replay shown
                     on a cluster's walls at its own speed); after a late frame the next ones
                     run without waiting until the session is on time again
  --no-render        simulate only: no frames, no Vulkan
  --window           show the session in a window, in real time, until it is closed
                     (or for --frames/--seconds when given); needs a display
  --no-vsync         in a window: present as fast as possible
  --devices LIST     in a window (or on a cluster's master, headless and in real time): the
                     drivers to use (in a window besides keyboard, mouse and gamepad):
                     wiimote.0 (hidapi), gpio.extinguisher (libgpiod), kinect.0 (V4L2 or
                     OpenNI2 as content/devices/kinect.json says; with --head-source kinect
                     its head tracker moves the rig), kinect.1 (a second camera,
                     kinect-1.json; fused with kinect.0), dtrack.0 (an ART tracker's UDP
                     output, content/devices/dtrack.json; --head-source dtrack); one that is
                     not there is reported and retried every second. A live session's
                     recording keeps a step log: its replay is the same session, bit for bit
  --gpu NAME         Vulkan device whose name contains NAME (default: $CAVE_GPU or automatic)
  --lighting L       per_pixel (default) or per_vertex (faster on CPU rasterisers)
  --validation       enable the Vulkan validation layers (also CAVE_VALIDATION=1)
  --audio            play the session's sound on the sound card (OpenAL Soft)
  --audio-wav FILE   mix the session's sound into FILE instead of a sound card: headless,
                     in lock-step with the simulation (OpenAL Soft's loopback device, the
                     file is the session's own time); in a window, through OpenAL Soft's
                     wave backend in real time
  --audio-layout L   stereo or 5.1 (default: the display's "audio" speakers, else stereo)
  --hrtf             binaural sound for headphones
  --audio-device N   a playback device by name
  --content DIR      content folder (default: found next to the program)
  --json             print the summary as JSON instead of text
  -h, --help         this text
)";
std::string file_hash(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return hex64(fnv1a64(bytes));
}


Json stats_json(const std::vector<double>& v, double scale) {
    double sum = 0;
    for (double x : v) sum += x;
    return {{"mean", v.empty() ? 0.0 : sum / static_cast<double>(v.size()) * scale}, {"median", median(v) * scale},
            {"p95", percentile(v, 0.95) * scale}, {"max", percentile(v, 1.0) * scale}};
}

Json cluster_json(const ClusterResult& c, const DisplayConfig& display, const std::vector<std::uint32_t>& assignment,
                  bool naps) {
    Json screens = Json::object();
    for (std::size_t s = 0; s < display.screens.size(); ++s) screens[display.screens[s].name] = assignment[s];
    std::vector<double> packet(c.packet_bytes.begin(), c.packet_bytes.end()), body(c.body_bytes.begin(), c.body_bytes.end()), sync;
    for (std::size_t i = 0; i < c.broadcast_s.size() && i < c.barrier_s.size(); ++i) sync.push_back(c.broadcast_s[i] + c.barrier_s[i]);
    return {{"ranks", c.ranks},
            {"screens", screens},
            {"frames", c.frames_sent},
            {"resume_frame", c.resume_frame},
            {"wait", naps ? "nap" : "spin"},
            {"packet_bytes", stats_json(packet, 1.0)},
            {"body_bytes", stats_json(body, 1.0)},
            {"broadcast_ms", stats_json(c.broadcast_s, 1e3)},
            {"barrier_ms", stats_json(c.barrier_s, 1e3)},
            {"sync_ms", stats_json(sync, 1e3)},
            {"wall_seconds", c.wall_seconds},
            {"frames_per_second", c.wall_seconds > 0 ? static_cast<double>(c.frames_sent) / c.wall_seconds : 0.0},
            {"images_per_rank", c.images_per_rank}};
}

int run_session(const std::vector<std::string>& argv, MpiLink* link);

}  // namespace

int cmd_run(const std::vector<std::string>& argv) {
    if (std::find(argv.begin(), argv.end(), "--cluster") == argv.end() || std::find(argv.begin(), argv.end(), "--help") != argv.end() ||
        std::find(argv.begin(), argv.end(), "-h") != argv.end())
        return run_session(argv, nullptr);
    // Every rank runs this with the same options. An error on one rank must end the job,
    // or the others would wait for it in the next collective forever.
    MpiLink link;
    // The session's own error, as opposed to a rank that died: `cave cluster` does not
    // restart a job that left this file (it would fail the same way again).
    const auto give_up = [&](const std::string& message, int code) {
        std::cerr << message << "\n";
        std::error_code ec;
        std::filesystem::create_directories(run_out_dir(argv), ec);
        std::ofstream(run_out_dir(argv) / cluster_error_file) << message << "\n";
        link.abort(code);
    };
    try {
        return run_session(argv, &link);
    } catch (const cli::UsageError& e) {
        // Every rank has the same options, so every rank meets the same usage error: the
        // master says it and ends the job; another rank speaks only if the master did not.
        if (!link.master()) std::this_thread::sleep_for(std::chrono::milliseconds(500));
        give_up(std::string("cave run: ") + e.what() + (link.master() ? "" : " (rank " + std::to_string(link.rank()) + ")"), 2);
    } catch (const std::exception& e) {
        give_up("cave run: rank " + std::to_string(link.rank()) + ": " + e.what(), 1);
    }
    return 1;  // not reached: give_up ends the job
}

namespace {

int run_session(const std::vector<std::string>& argv, MpiLink* link) {
    const cli::Args args(argv, {{"scene", "frames", "seconds", "fps", "step-ms", "seed", "threads", "out", "content", "size", "camera", "gpu", "lighting", "display", "head", "yaw", "mode", "replay", "input", "replay-from", "record", "trainee", "scenario", "devices", "audio-wav", "audio-layout", "audio-device", "head-source", "bot", "every", "instructor", "resume-frame", "resume-from"},
                                {"help", "json", "replay-loop", "no-render", "validation", "window", "no-vsync", "audio", "hrtf", "cluster", "wall-images", "banner", "realtime", "wall-windows"},
                                0});
    if (args.flag("help")) {
        std::cout << run_usage;
        return 0;
    }
    const bool node = link && !link->master();  // a render node: draws, keeps quiet, writes nothing else
    if (args.value("resume-frame") && !link) throw cli::UsageError("--resume-frame restarts a render cluster: it needs --cluster");
    SessionConfig config;
    const auto content = find_content_dir(args.value("content"));
    config.scene = args.value_or("scene", (content / "scenes" / "demo.json").string());
    config.fps = args.number_or("fps", 30.0, 1.0, 1000.0);
    if (args.value("seconds") && args.value("frames")) throw cli::UsageError("give --frames or --seconds, not both");
    const bool window = args.flag("window");
    if (window && args.flag("no-render")) throw cli::UsageError("--window and --no-render exclude each other");
    // Headless runs default to 150 frames; a window runs until closed unless told otherwise.
    config.seconds = args.value("seconds") ? args.number_or("seconds", 5.0, 0.0, 86400.0)
                                           : static_cast<double>(args.integer_or("frames", window ? 0 : 150, 0, 10'000'000)) / config.fps;
    config.clock.step = seconds_to_ns(args.number_or("step-ms", 10.0, 0.1, 1000.0) * 1e-3);
    config.seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, std::numeric_limits<long long>::max()));
    SessionMetadata recorded;
    std::optional<std::string> recorded_display;
    config.input_map = args.value_or("input", (content / "input" / "default.json").string());
    if (auto list = args.value("devices")) {
        if (!window && !link) throw cli::UsageError("--devices needs --window or --cluster (a live session); a replay brings its own devices");
        if (link && args.value("resume-frame") && !args.value("resume-from"))
            throw cli::UsageError("--resume-frame: a live session resumes from its own recording: --resume-from FILE (cave cluster passes it)");
        if (auto file = args.value("resume-from")) {
            if (!args.value("resume-frame")) throw cli::UsageError("--resume-from restarts a live render cluster: it needs --cluster and --resume-frame");
            // The master alone replays it (a render node on another machine need not have it).
            if (!node) config.resume_from = std::make_shared<const McapReader>(*file);  // RecordError (exit 1) when it is not a recording
        }
        if (link) config.realtime = true;  // a live session runs at the trainee's pace
        std::vector<std::string> names;
        std::stringstream in(*list);
        for (std::string n; std::getline(in, n, ',');) {
            if (n != "wiimote.0" && n != "gpio.extinguisher" && n != "dtrack.0" && !is_kinect(n))
                throw cli::UsageError("--devices: no live driver for '" + n + "' (wiimote.0, gpio.extinguisher, kinect.0, kinect.1, dtrack.0)");
            names.push_back(n);
        }
        const std::string live_head = args.value_or("head-source", "recorded");
        const bool kinect_head = live_head == "kinect";
        const auto named = [&](const char* id) { return std::find(names.begin(), names.end(), id) != names.end(); };
        if (kinect_head && !named("kinect.0"))
            throw cli::UsageError("--head-source kinect in a window needs the camera: --devices ...,kinect.0");
        if (live_head == "dtrack") {
            if (!named("dtrack.0")) throw cli::UsageError("--head-source dtrack needs the tracker: --devices ...,dtrack.0");
            config.adjust_actions = [](ActionMapConfig& a) { follow_dtrack_head(a); };
        } else if (live_head != "kinect" && live_head != "recorded" && live_head != "fixed") {
            throw cli::UsageError("--head-source expects recorded, kinect, dtrack or fixed, got '" + live_head + "'");
        }
        // Each camera's config now, so a missing or bad one stops the session before it starts.
        std::map<std::string, KinectHeadConfig> cameras;
        for (const std::string& n : names)
            if (is_kinect(n)) cameras[n] = kinect_config(content, n);  // ConfigError / runtime_error: exit 1
        config.live_drivers = [names, content, kinect_head, cameras] {
            std::vector<std::unique_ptr<Device>> out;
            for (const std::string& n : names) {
                std::unique_ptr<Device> d = make_live_driver(n, content);
                if (is_kinect(n) && kinect_head) d = std::make_unique<HeadTrackingDevice>(std::move(d), cameras.at(n));
                out.push_back(std::move(d));
            }
            return out;
        };
        if (kinect_head) {
            const bool second = named("kinect.1");
            config.adjust_actions = [second](ActionMapConfig& a) { follow_kinect_head(a, second); };
        }
    }
    if (args.value("head-source") && !args.value("replay") && !args.value("devices"))
        throw cli::UsageError("--head-source needs --replay FILE, or --window --devices kinect.0 (or dtrack.0) for a live tracker");
    if (args.value("resume-from") && !args.value("devices")) throw cli::UsageError("--resume-from resumes a live session: it needs --devices");
    if (auto file = args.value("replay")) {
        if (window) throw cli::UsageError("--replay runs in lock-step with the simulation, headless; leave out --window");
        config.replay = std::make_shared<const McapReader>(*file);  // RecordError (exit 1) when it is not a recording
        if (!config.replay->intact()) {
            std::cerr << "cave run: warning: " << *file << " is damaged (" << config.replay->damage().front().what
                      << "); replaying the " << config.replay->message_count() << " messages recovered\n";
        }
        recorded = recorded_session(*config.replay);
        // A live session's step log places every sample in the step it came in.
        config.replay_options.steps = StepLog::read(*config.replay);
        if (config.replay_options.steps && config.replay_options.steps->undecodable() > 0)
            std::cerr << "cave run: warning: " << *file << ": its step log ends early (" << config.replay_options.steps->first_error() << ")\n";
        const auto recorded_head = recorded.extra.find("head_source");
        const std::string head_source = args.value_or("head-source", recorded_head != recorded.extra.end() ? recorded_head->second : "recorded");
        if (head_source == "kinect") {
            // Per camera: recorded depth to track, or its recorded head to replay.
            std::map<std::string, bool> depth, head;
            for (const auto& [id, c] : config.replay->channels())
                for (const char* camera : {"kinect.0", "kinect.1"}) {
                    depth[camera] = depth[camera] || c.topic == std::string(camera) + "/depth";
                    head[camera] = head[camera] || c.topic == std::string(camera) + "/head";
                }
            if (!depth["kinect.0"] && !head["kinect.0"]) throw cli::UsageError("--head-source kinect: " + *file + " has no kinect.0/depth stream to track");
            std::map<std::string, KinectHeadConfig> track;  // the cameras whose frames are tracked now
            for (const char* camera : {"kinect.0", "kinect.1"})
                if (depth[camera] && !head[camera]) track[camera] = kinect_config(content, camera);  // ConfigError / runtime_error: exit 1
            if (!track.empty()) {
                config.wrap_replayed = [track](std::unique_ptr<Device> d) -> std::unique_ptr<Device> {
                    const auto it = track.find(d->id());
                    if (it == track.end()) return d;
                    return std::make_unique<HeadTrackingDevice>(std::move(d), it->second);
                };
            }
            const bool second = depth["kinect.1"] || head["kinect.1"];
            config.adjust_actions = [second](ActionMapConfig& a) { follow_kinect_head(a, second); };
        } else if (head_source == "dtrack") {
            bool tracker = false;
            for (const auto& [id, c] : config.replay->channels()) tracker = tracker || c.topic == "dtrack.0/pose";
            if (!tracker) throw cli::UsageError("--head-source dtrack: " + *file + " has no dtrack.0/pose stream");
            config.adjust_actions = [](ActionMapConfig& a) { follow_dtrack_head(a); };
        } else if (head_source == "fixed") {
            config.adjust_actions = [](ActionMapConfig& a) { a.head.channel.clear(); };
        } else if (head_source != "recorded") {
            throw cli::UsageError("--head-source expects recorded, kinect, dtrack or fixed, got '" + head_source + "'");
        }
        config.replay_options.skip = static_cast<std::uint64_t>(seconds_to_ns(args.number_or("replay-from", 0.0, 0.0, 1e6)));
        config.replay_options.loop = args.flag("replay-loop");
        if (auto clock = recorded.extra.find("clock"); clock != recorded.extra.end() && clock->second == "session") config.replay_options.session_time = true;
        // The session's recorded seed, scene, display and length, unless told otherwise.
        if (!args.value("seed")) config.seed = recorded.seed;
        if (auto scene = recorded.extra.find("scene"); scene != recorded.extra.end() && !args.value("scene")) {
            if (std::filesystem::exists(scene->second)) config.scene = scene->second;
            else std::cerr << "cave run: warning: the recorded scene " << scene->second << " is not here; using " << config.scene.string() << "\n";
        }
        if (auto display = recorded.extra.find("display"); display != recorded.extra.end() && !args.value("display")) {
            if (std::filesystem::exists(display->second)) recorded_display = display->second;
            else std::cerr << "cave run: warning: the recorded display " << display->second << " is not here\n";
        }
        if (!args.value("seconds") && !args.value("frames")) {
            const std::uint64_t start = recording_start(*config.replay), end = recording_end(*config.replay);
            if (config.replay_options.loop) throw cli::UsageError("--replay-loop never ends: give --seconds or --frames");
            const double from = args.number_or("replay-from", 0.0, 0.0, 1e6);
            if (config.replay_options.steps) {
                // As many frames as the recorded session ran: the last whose steps the log holds.
                const double frames = std::ceil(ns_to_seconds(config.replay_options.steps->covered_until()) * config.fps - 1e-6);
                config.seconds = std::max(0.0, frames / config.fps - from);
            } else {
                config.seconds = std::max(0.0, ns_to_seconds(static_cast<Nanoseconds>(end - start)) - from) + 1.0 / config.fps;
            }
        }
    }
    // The banner belongs to the demo scene; other scenes get it when asked.
    config.banner = args.flag("banner") || std::filesystem::path(config.scene).filename() == "demo.json";
    config.threads = static_cast<unsigned>(args.integer_or("threads", 0, 0, 256));
    if (args.flag("realtime") && window) throw cli::UsageError("--realtime is for headless runs; a window already runs in real time");
    config.realtime = config.realtime || args.flag("realtime");
    // A training scenario (named, or the one the replayed recording was made in).
    std::optional<TrainingSetup> training;
    if (const auto scenario = training_scenario(args, content, config.replay ? recorded.scenario : std::string())) {
        training = setup_training(*scenario, args, content, config);
        config.banner = args.flag("banner");
        if (!args.value("display") && !recorded_display) recorded_display = default_training_display(content, window).string();
    }

    const std::filesystem::path out_dir = args.value_or("out", "out/run");
    if (!args.flag("no-render")) {
        RenderSettings render;
        std::tie(render.width, render.height) = parse_size(args.value_or("size", "960x540"));
        render.out_dir = out_dir;
        render.gpu = gpu_options(args);
        render.renderer = renderer_options(args);
        render.camera = args.value_or("camera", "");
        render.window = window;
        render.vsync = !args.flag("no-vsync");
        render.every = static_cast<std::uint32_t>(args.integer_or("every", training ? 10 : 1, 1, 100000));
        render.wall_images = args.flag("wall-images");
        render.wall_windows = args.flag("wall-windows");
        if (window && !args.value("size")) {
            render.width = 1280;
            render.height = 720;
        }
        if (auto file = args.value("display") ? args.value("display") : recorded_display) {
            DisplayConfig display = load_display_config(*file);
            if (window && stereo_output(display.stereo) != StereoOutput::single) {
                throw cli::UsageError(std::string("--window shows one image per frame; stereo mode ") + to_string(display.stereo) + " of " + *file +
                                      " makes two (run it headless, or use side_by_side or top_bottom)");
            }
            if (args.value("size")) display = display.scaled(static_cast<double>(render.width) / display.width);
            render.width = display.width;
            render.height = display.height;
            render.head = head_pose(args, display);
            // The game's untracked trainee stands at the action map's head height in a CAVE; at a
            // desktop screen the head is the display's (seated), for the view and the aim alike.
            if (training && !args.value("head")) {
                if (display.screens.size() > 1) {
                    render.head.position = load_action_map(config.input_map).head.position;
                } else {
                    const vec3 seated = render.head.position;
                    config.adjust_actions = [seated, previous = config.adjust_actions](ActionMapConfig& a) {
                        if (previous) previous(a);
                        a.head.position = seated;
                    };
                }
            }
            render.rig_mode = rig_mode(args);
            render.display = std::move(display);
        }
        config.render = render;
    }
    // On one screen (a desktop) the held extinguisher and its hose are drawn; in a CAVE the
    // trainee holds the real one.
    if (training) training->game->set_show_held_extinguisher(!config.render || !config.render->display || config.render->display->screens.size() <= 1);

    if (args.flag("audio") || args.value("audio-wav") || args.value("audio-layout") || args.value("audio-device") || args.flag("hrtf")) {
        audio::AudioSettings a;
        // The room's speakers come with its display config (the Kassel CAVE: 5.1).
        std::string speakers = "stereo";
        if (config.render && config.render->display) speakers = config.render->display->speakers;
        else if (auto file = args.value("display") ? args.value("display") : recorded_display) speakers = load_display_config(*file).speakers;
        const std::string layout = args.value_or("audio-layout", speakers);
        if (!audio::parse_speaker_layout(layout, a.layout)) throw cli::UsageError("--audio-layout expects stereo or 5.1, got '" + layout + "'");
        if (auto w = args.value("audio-wav")) {
            a.wave_file = std::filesystem::absolute(*w);
            std::error_code ec;
            std::filesystem::create_directories(a.wave_file.parent_path(), ec);
        }
        a.device = args.value_or("audio-device", "");
        a.hrtf = args.flag("hrtf");
        a.lockstep = !window && !a.wave_file.empty();  // headless into a file: the session's own time (docs/audio.md)
        config.audio = a;
        // A designer's content/sounds first, then the generated ones beside the program
        // (build/content/sounds); a clip in neither is synthesised.
        config.sound_dirs.push_back(content / "sounds");
        std::error_code ec;
        const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
        if (!ec) config.sound_dirs.push_back(exe.parent_path().parent_path() / "content" / "sounds");
    }
    if (auto file = args.value("record")) {
        // What a replay needs to run the session again: seed, scene, display, and hashes of
        // the files, so a changed file shows.
        config.record = *file;
        SessionMetadata& m = config.record_metadata;
        m.scenario = training ? training->scenario : args.value_or("scenario", config.replay ? recorded.scenario : "demo");
        if (training && training->bot) m.extra["bot"] = to_string(training->bot->profile());
        m.seed = config.seed;
        m.trainee = args.value_or("trainee", config.replay ? recorded.trainee : "");
        m.engine_version = CAVE_VERSION;
        m.extra["scene"] = std::filesystem::absolute(config.scene).string();
        m.config_hashes["scene"] = file_hash(config.scene);
        m.config_hashes["input"] = file_hash(config.input_map);
        if (config.render && config.render->display) {
            const std::string display = std::filesystem::absolute(*(args.value("display") ? args.value("display") : recorded_display)).string();
            m.extra["display"] = display;
            m.config_hashes["display"] = file_hash(display);
        }
        m.extra["fps"] = std::to_string(config.fps);
        m.extra["step_ms"] = std::to_string(static_cast<double>(config.clock.step) * 1e-6);
        if (config.replay) m.extra["replayed_from"] = config.replay->path().string();
        if (auto h = args.value("head-source")) m.extra["head_source"] = *h;
        else if (config.replay && recorded.extra.count("head_source")) m.extra["head_source"] = recorded.extra.at("head_source");
        if (config.resume_from) {
            m.extra["resumed_from"] = config.resume_from->path().string();
            m.extra["resume_frame_asked"] = *args.value("resume-frame");  // the launcher's; the summary says where it went on
        }
        if (!m.trainee.empty()) validate_pseudonym(m.trainee);  // RecordError before anything runs
    }

    std::vector<std::uint32_t> screen_rank;
    if (link) {
        if (window) throw cli::UsageError("--cluster renders headless (each node writes its walls); leave out --window");
        if (!config.render || !config.render->display) throw cli::UsageError("--cluster draws a display rig's screens: give --display FILE (or a --scenario)");
        const std::string display_file = *(args.value("display") ? args.value("display") : recorded_display);
        screen_rank = assign_screens(*config.render->display, link->size(), display_file);  // ConfigError for a bad "node"
        if (args.flag("wall-windows") && std::find(screen_rank.begin(), screen_rank.end(), 0u) != screen_rank.end())
            throw cli::UsageError("--wall-windows: the master shows no window, but it draws a screen (run 2 or more ranks, pin no screen to node 0)");
        ClusterSettings cluster;
        cluster.link = link;
        cluster.screen_rank = screen_rank;
        cluster.resume_frame = static_cast<std::uint64_t>(args.integer_or("resume-frame", 0, 0, std::numeric_limits<long long>::max()));
        cluster.progress_file = out_dir / "cluster-progress.json";
        config.cluster = cluster;
        {
            // Which process is which rank: for an operator (and the test that kills one).
            std::error_code ec;
            std::filesystem::create_directories(out_dir, ec);
            const auto pid_file = out_dir / ("cluster-rank-" + std::to_string(link->rank()) + ".pid");
            std::ofstream(pid_file.string() + ".tmp") << getpid() << "\n";
            std::filesystem::rename(pid_file.string() + ".tmp", pid_file, ec);  // whole, or not at all
        }
        if (node) {
            // The master alone has the devices' sound and keeps the recording.
            config.audio.reset();
            config.record.reset();
        }
    } else if (args.flag("wall-windows")) {
        throw cli::UsageError("--wall-windows shows a render cluster's walls: it needs --cluster");
    } else if (args.flag("wall-images") && (!config.render || !config.render->display)) {
        throw cli::UsageError("--wall-images writes a display rig's screens: give --display FILE (or a --scenario)");
    }

    DemoSession session(config);
    const SessionResult r = session.run();
    if (node) {
        if (r.validation_errors > 0) throw RenderError(std::to_string(r.validation_errors) + " Vulkan validation errors");
        return 0;
    }

    Json summary = {
        {"scene", r.scene_name},
        {"scene_file", config.scene.string()},
        {"entities", r.entities},
        {"frames", r.frames},
        {"fps", config.fps},
        {"fixed_steps", r.fixed_steps},
        {"step_ms", static_cast<double>(config.clock.step) * 1e-6},
        {"simulated_seconds", r.simulated_seconds},
        {"dropped_seconds", r.dropped_seconds},
        {"seed", config.seed},
        {"threads", r.threads},
        {"state_hash", hex64(r.state_hash)},
        {"images", r.images_written},
        {"wall_seconds", r.wall_seconds},
        {"out", out_dir.string()},
    };
    if (config.audio)
        summary["audio"] = {{"device", r.audio_device}, {"error", r.audio_error}, {"layout", audio::to_string(config.audio->layout)},
                            {"wav", config.audio->wave_file.string()}, {"hrtf", config.audio->hrtf}};
    Json devices = Json::array();
    std::vector<std::string> device_problems;  // for the text summary: what did not work and why
    if (session.input()) {
        const DeviceHub& hub = session.input()->hub();
        for (std::uint16_t d = 0; d < hub.device_count(); ++d) {
            const DeviceStatus st = hub.status(d);
            devices.push_back({{"id", st.id}, {"state", to_string(st.state)}, {"samples", st.samples}, {"dropped", st.dropped},
                               {"reconnects", st.reconnects}, {"error", st.last_error}});
            if (!st.last_error.empty()) device_problems.push_back(st.id + ": " + to_string(st.state) + " (" + st.last_error + ")");
        }
        Json held = Json::object();
        const auto& buttons = session.input()->actions().config().buttons;
        for (std::size_t b = 0; b < buttons.size(); ++b) held[buttons[b].name] = session.input()->held_seconds()[b];
        summary["actions"] = {{"held_seconds", held}, {"unbound", session.input()->actions().unbound()},
                              {"head_tracked", session.input()->actions().head().tracked},
                              {"head_channel", session.input()->actions().config().head.channel},
                              {"head_fused_with", session.input()->actions().config().head.more_channels},
                              {"head_position", {session.input()->actions().head().position.x, session.input()->actions().head().position.y,
                                                 session.input()->actions().head().position.z}},
                              {"aim_device_seconds", session.input()->aim_device_seconds()}};
        summary["devices"] = devices;
    }
    const auto step_check_json = [&] {
        const SessionInput::StepCheck& c = session.input()->step_check();
        return Json{{"steps_checked", c.checked}, {"steps_mismatched", c.mismatched},
                    {"first_mismatch_s", c.first_mismatch >= 0 ? Json(ns_to_seconds(c.first_mismatch)) : Json(nullptr)}};
    };
    if (config.replay) {
        summary["replay"] = {{"file", config.replay->path().string()},
                             {"intact", config.replay->intact()},
                             {"scenario", recorded.scenario},
                             {"samples", r.input_samples},
                             {"input_digest", hex64(r.input_digest)},
                             {"devices", devices}};
        if (config.replay_options.steps) {
            Json log = step_check_json();
            log["steps"] = config.replay_options.steps->steps();
            summary["replay"]["step_log"] = log;
        }
    }
    if (config.resume_from && session.input() && session.input()->resumed_until()) {
        Json resume = step_check_json();
        resume["recording"] = config.resume_from->path().string();
        resume["input_until_s"] = ns_to_seconds(*session.input()->resumed_until());
        summary["resume"] = resume;
    }
    if (config.record) {
        const SessionRecorder* rec = session.input()->recorder();
        summary["recording"] = {{"file", config.record->string()}, {"messages", rec ? rec->stats().messages : 0}};
    }
    if (r.cluster) summary["cluster"] = cluster_json(*r.cluster, *config.render->display, screen_rank, link->naps());
    if (config.render) {
        summary["gpu"] = r.gpu_name;
        summary["size"] = {config.render->width, config.render->height};
        summary["validation_errors"] = r.validation_errors;
    }
    {
        std::error_code ec;
        std::filesystem::create_directories(out_dir, ec);
        const auto path = out_dir / "summary.json";
        std::ofstream file(path);
        if (!file || !(file << summary.dump(2) << "\n")) {
            std::cerr << "cave run: cannot write " << path.string() << "\n";
            return 1;
        }
    }
    if (args.flag("json")) {
        std::cout << summary.dump(2) << "\n";
    } else {
        std::cout << "cave run: scene \"" << r.scene_name << "\" (" << config.scene.string() << "), " << r.entities << " entities\n"
                  << "  " << r.frames << " frames at " << config.fps << " Hz, " << r.fixed_steps << " fixed steps of "
                  << static_cast<double>(config.clock.step) * 1e-6 << " ms (" << r.simulated_seconds << " s simulated), "
                  << r.threads << " threads, seed " << config.seed << "\n"
                  << "  state hash " << hex64(r.state_hash) << "\n";
        if (config.replay) {
            std::cout << "  replayed " << r.input_samples << " samples from " << config.replay->path().string();
            if (summary["replay"].contains("step_log"))
                std::cout << ", step for step (its step log: " << summary["replay"]["step_log"]["steps_checked"] << " steps checked, "
                          << summary["replay"]["step_log"]["steps_mismatched"] << " differed)";
            std::cout << "\n";
        }
        if (summary.contains("resume"))
            std::cout << "  resumed at frame " << (r.cluster ? r.cluster->resume_frame : 0) << ": " << config.resume_from->path().string() << " replayed to "
                      << summary["resume"]["input_until_s"].get<double>() << " s (" << summary["resume"]["steps_checked"] << " steps checked, "
                      << summary["resume"]["steps_mismatched"] << " differed), then the live devices\n";
        if (config.render) {
            if (config.render->window) {
                std::cout << "  presented " << r.images_written << " frames in a window on " << r.gpu_name << "\n";
            } else if (r.cluster) {
                const Json c = summary["cluster"];
                std::cout << "  cluster of " << r.cluster->ranks << " ranks: " << r.cluster->frames_sent << " frames, " << r.images_written
                          << " wall images to " << (out_dir / "wall-*").string() << "; packets " << c["packet_bytes"]["median"].get<double>() / 1024.0
                          << " KiB median, sync " << c["sync_ms"]["median"].get<double>() << " ms median\n";
            } else {
                std::cout << "  rendered " << r.images_written << " frames of " << config.render->width << "x" << config.render->height
                          << " on " << r.gpu_name << " to " << (out_dir / "frame_*.png").string() << "\n";
            }
        }
        for (const std::string& p : device_problems) std::cout << "  device " << p << "\n";
        if (config.audio) {
            if (r.audio_error.empty()) std::cout << "  sound on " << r.audio_device << " (" << audio::to_string(config.audio->layout) << ")"
                                                 << (config.audio->wave_file.empty() ? "" : " into " + config.audio->wave_file.string()) << "\n";
            else std::cout << "  no sound: " << r.audio_error << "\n";
        }
        std::cout << "  wrote " << (out_dir / "summary.json").string() << "\n";
    }
    if (training) {
        training->game->session_ended();  // no-op when the game ended it
        ReportContext ctx;
        ctx.seed = config.seed;
        ctx.frames = r.frames;
        ctx.state_hash = r.state_hash;
        ctx.trainee = config.record ? config.record_metadata.trainee : recorded.trainee;
        ctx.recording = config.replay ? config.replay->path().string() : std::string();
        ctx.fps = config.fps;
        if (config.render && !config.render->window) {
            ctx.every = config.render->every;
            ctx.frames_dir = config.render->out_dir;
            ctx.display_config = config.render->display;
            ctx.display = config.render->display ? config.render->display->name : std::string();
        }
        write_training_report(out_dir, *training->game, ctx);
        const TrainingGame& g = *training->game;
        const auto& t = g.outcome().time_to_extinguish_s;
        std::cout << "cave run: scenario " << training->scenario << ": " << g.outcome().outcome << " (" << g.outcome().reason << ")"
                  << (t ? ", fire out at " + std::to_string(*t).substr(0, std::to_string(*t).find('.') + 2) + " s" : std::string())
                  << ", score " << g.score().total << "/100, " << g.time() << " s simulated; report " << (out_dir / "report.html").string() << "\n";
    }
    if (r.validation_errors > 0) {
        std::cerr << "cave run: " << r.validation_errors << " Vulkan validation errors\n";
        return 1;
    }
    if (training) std::cout << "state-hash: " << hex64(r.state_hash).substr(2) << "\n";
    return 0;
}

}  // namespace

}  // namespace cave
