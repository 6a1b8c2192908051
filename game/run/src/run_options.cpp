#include "cave/run/run_options.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "cave/console/console_requests.hpp"
#include "cave/console/console_server.hpp"
#include "cave/options/args.hpp"
#include "cave/options/render_options.hpp"
#include "cave/record/mcap.hpp"
#include "cave/session/device_catalog.hpp"

namespace cave {

namespace {

constexpr long long max_seed = std::numeric_limits<long long>::max();

const cli::OptionSpec run_spec{
    {"scene",        "frames",        "seconds",     "fps",          "step-ms",    "seed",       "threads",      "out",         "content",
     "size",         "camera",        "gpu",         "lighting",     "display",    "head",       "yaw",          "mode",        "replay",
     "input",        "replay-from",   "record",      "record-ring",  "ring-mb",    "trainee",    "scenario",     "devices",     "audio-wav",
     "audio-layout", "audio-device",  "head-source", "bot",          "every",      "instructor", "resume-frame", "resume-from", "records",
     "console",      "console-token", "compression", "prefer-input", "prediction", "view"},
    {"help", "json", "replay-loop", "from-attachments", "record-foxglove", "no-render", "validation", "window", "no-vsync", "audio", "hrtf",
     "cluster", "wall-images", "banner", "realtime", "wall-windows", "no-records", "fullscreen", "span"},
    0};

vec3 parse_head(const std::string& text) {
    float x = 0, y = 0, z = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%f,%f,%f%c", &x, &y, &z, &tail) != 3)
        throw cli::UsageError("--head expects X,Y,Z in metres (e.g. 0.3,1.6,-0.2), got '" + text + "'");
    return vec3(x, y, z);
}

// The live devices asked for, each one the catalog has a driver for.
std::vector<std::string> parse_devices(const std::string& list) {
    std::vector<std::string> ids = cli::split_list(list);
    for (const std::string& id : ids) {
        const DeviceEntry* e = find_device(id);
        if (!e || !e->live() || e->glfw)
            throw cli::UsageError("--devices: no live driver for '" + id + "' (" + device_ids(DeviceFilter::live_hardware) + ")");
    }
    return ids;
}

void read_values(const cli::Args& args, RunOptions& o) {
    o.json = args.flag("json");
    o.content = args.value("content");
    o.scene = args.value("scene");
    o.scenario = args.value("scenario");
    o.bot = args.value("bot");
    o.instructor = args.value("instructor");
    o.banner = args.flag("banner");
    o.input = args.value("input");
    if (args.value("frames")) o.frames = args.integer_or("frames", 0, 0, 10'000'000);
    if (args.value("seconds")) o.seconds = args.number_or("seconds", 5.0, 0.0, 86400.0);
    o.fps = args.number_or("fps", 30.0, 1.0, 1000.0);
    o.step_ms = args.number_or("step-ms", 10.0, 0.1, 1000.0);
    if (args.value("seed")) o.seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, max_seed));
    o.threads = static_cast<unsigned>(args.integer_or("threads", 0, 0, 256));
    o.realtime = args.flag("realtime");
    o.replay = args.value("replay");
    o.replay_from = args.number_or("replay-from", 0.0, 0.0, 1e6);
    o.replay_loop = args.flag("replay-loop");
    o.from_attachments = args.flag("from-attachments");
    o.record_foxglove = args.flag("record-foxglove");
    o.head_source = args.value("head-source");
    o.view = args.value("view");
    if (auto list = args.value("devices")) o.devices = parse_devices(*list);
    o.record = args.value("record");
    if (args.value("record-ring")) o.record_ring = args.number_or("record-ring", 0.0, 0.1, 86400.0);
    o.ring_mb = args.number_or("ring-mb", 512.0, 1.0, 65536.0);
    if (args.value("ring-mb") && !o.record_ring) throw cli::UsageError("--ring-mb bounds --record-ring's memory: give --record-ring S");
    o.record_compression = args.value("compression");
    if (o.record_compression && !compression_named(*o.record_compression))
        throw cli::UsageError("--compression expects lz4, zstd or none, got '" + *o.record_compression + "'");
    if (o.record_compression && !o.record && !o.record_ring) throw cli::UsageError("--compression is how --record compresses: give --record FILE");
    o.trainee = args.value("trainee");
    o.records = args.value("records");
    o.no_records = args.flag("no-records");
    o.console = args.value("console");
    o.console_token = args.value("console-token");
    o.out = args.value_or("out", "out/run");
    o.no_render = args.flag("no-render");
    o.fullscreen = args.flag("fullscreen");
    o.span = args.flag("span");
    o.window = args.flag("window") || o.fullscreen || o.span;  // a full-screen session is a window's
    o.vsync = !args.flag("no-vsync");
    if (const auto device = args.value("prefer-input")) o.prefer_input = *device;
    if (const auto p = args.value("prediction")) {
        if (*p != "on" && *p != "off") throw cli::UsageError("--prediction expects on or off, got '" + *p + "'");
        o.prediction = *p == "on";
    }
    if (auto size = args.value("size")) o.size = parse_size(*size);
    o.camera = args.value_or("camera", "");
    o.display = args.value("display");
    if (auto head = args.value("head")) o.head = parse_head(*head);
    o.yaw_deg = args.number_or("yaw", 0.0, -360.0, 360.0);
    o.rig_mode = rig_mode(args);
    if (args.value("every")) o.every = static_cast<std::uint32_t>(args.integer_or("every", 1, 1, 100000));
    o.wall_images = args.flag("wall-images");
    o.gpu = gpu_options(args);
    o.renderer = renderer_options(args);
    o.cluster = args.flag("cluster");
    o.wall_windows = args.flag("wall-windows");
    if (args.value("resume-frame")) o.resume_frame = static_cast<std::uint64_t>(args.integer_or("resume-frame", 0, 0, max_seed));
    o.resume_from = args.value("resume-from");
    o.audio = args.flag("audio");
    o.audio_wav = args.value("audio-wav");
    o.audio_layout = args.value("audio-layout");
    o.audio_device = args.value("audio-device");
    o.hrtf = args.flag("hrtf");
}

bool listed(const std::vector<std::string>& ids, const char* id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); }

// What the options alone say cannot work together.
void check_combinations(const RunOptions& o) {
    const auto fail = [](const std::string& why) { throw cli::UsageError(why); };
    if (o.resume_frame && !o.cluster) fail("--resume-frame restarts a render cluster: it needs --cluster");
    if (o.frames && o.seconds) fail("give --frames or --seconds, not both");
    if (o.window && o.no_render) fail("--window and --no-render exclude each other");
    if (o.view && *o.view != "first-person" && *o.view != "third-person") fail("--view expects first-person or third-person, got '" + *o.view + "'");
    if (o.view == "third-person" && o.no_render) fail("--view third-person draws the player's avatar: it needs rendering (not --no-render)");
    const HeadPoseTracker* tracker = o.head_source ? find_head_tracker(*o.head_source) : nullptr;
    if (o.head_source && *o.head_source != "recorded" && *o.head_source != "kinect" && !tracker && *o.head_source != "fixed")
        fail("--head-source expects recorded, kinect, dtrack, natnet, vrpn or fixed, got '" + *o.head_source + "'");
    if (o.devices) {
        if (!o.window && !o.cluster) fail("--devices needs --window or --cluster (a live session); a replay brings its own devices");
        if (o.cluster && o.resume_frame && !o.resume_from)
            fail("--resume-frame: a live session resumes from its own recording: --resume-from FILE (cave cluster passes it)");
        if (o.resume_from && !o.resume_frame) fail("--resume-from restarts a live render cluster: it needs --cluster and --resume-frame");
        if (o.head_source == "kinect" && !listed(*o.devices, "kinect.0"))
            fail("--head-source kinect in a window needs the camera: --devices ...,kinect.0");
        if (tracker && !listed(*o.devices, tracker->device))
            fail("--head-source " + *o.head_source + " needs the tracker: --devices ...," + tracker->device);
    }
    if (o.head_source && !o.replay && !o.devices)
        fail("--head-source needs --replay FILE, or --window --devices kinect.0 (or dtrack.0, natnet.0, vrpn.0) for a live tracker");
    if (o.resume_from && !o.devices) fail("--resume-from resumes a live session: it needs --devices");
    if (o.replay && o.replay_loop && !o.seconds && !o.frames) fail("--replay-loop never ends: give --seconds or --frames");
    if (o.record_foxglove && (!o.record || o.record_ring))
        fail("--record-foxglove adds the Foxglove channels to the --record FILE (not to a --record-ring's)");
    if (o.from_attachments && !o.replay) fail("--from-attachments replays with a recording's own files: it needs --replay FILE");
    if (o.realtime && o.window) fail("--realtime is for headless runs; a window already runs in real time");
    if (o.bot && o.replay) fail("--bot plays the scenario itself; leave out --replay");
    if (o.bot && o.devices) fail("--bot plays through simulated devices; leave out --devices");
    if (o.instructor && !o.bot)
        fail("--instructor scripts the instructor's keys for a --bot session (live: press them; replayed: they are in the recording)");
    if (o.records && o.no_records) fail("--records FILE and --no-records exclude each other");
    if (o.console) {
        ConsoleSettings settings;
        try {
            parse_console_address(*o.console, settings);
        } catch (const std::invalid_argument& e) {
            fail(e.what());
        }
    }
    if (o.console_token && !o.console) fail("--console-token is the token of a --console");
    if (o.console_token)
        if (const auto problem = console_token_problem(*o.console_token)) fail("--console-token: " + *problem);
    if (o.cluster && o.window) fail("--cluster renders headless (each node writes its walls); leave out --window");
    if (o.wall_windows && !o.cluster) fail("--wall-windows shows a render cluster's walls: it needs --cluster");
    if (o.fullscreen && o.span) fail("give --fullscreen (a window per monitor the screens name) or --span (one window over them all), not both");
}

}  // namespace

RunOptions parse_run_options(const std::vector<std::string>& argv) {
    const cli::Args args(argv, run_spec);
    RunOptions o;
    o.help = args.flag("help");
    if (o.help) return o;
    read_values(args, o);
    check_combinations(o);
    return o;
}

namespace {

// cave run --help, in the order a user meets the options: what runs and how it is seen: the scene, frames, display, replay.
constexpr const char* usage_what_runs = R"(usage: cave run [options]

Runs a session: a scene (default the demo, content/scenes/demo.json) or a training
scenario (--scenario), driven by a recording (--replay), a scripted trainee (--bot) or
live devices (--window, --devices). Headless, the simulation runs at a fixed step on a
manual clock and each presentation frame is rendered (Vulkan; Mesa lavapipe on a machine
without a GPU) to DIR/frame_NNNNN.png. Prints the session summary, writes it to
DIR/summary.json, and prints "state-hash: HEX" last (with --json: the summary as JSON,
its "state_hash"): the simulation's own hash, the same rendered or not (--no-render), at
any --size.

options:
  --scene FILE       scene to run (default: the scenario's, else <content>/scenes/demo.json)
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
                     a tracked head moves the display rig. With --window, shown at the
                     recording's own pace: the same frames, the same state hash as headless
  --replay-from S    with --replay: start S seconds into the recording (seek)
  --head-source S    where the tracked head comes from: recorded (default: the action
                     map's pose channel, head.0.pose), kinect (the depth head tracker on
                     kinect.0's frames, recorded or live, content/devices/kinect.json; a
                     recording that kept kinect.0/head replays that; with a second camera,
                     kinect.1 and kinect-1.json, the two trackers' heads fused), dtrack (an
                     ART DTrack tracker's body, dtrack.0's pose: the tracked glasses), natnet
                     (an OptiTrack Motive rigid body, natnet.0's), vrpn (a VRPN tracker's
                     sensor, vrpn.0's), or fixed (no tracking). A replay takes the recorded
                     session's by default
  --view V           first-person (default) or third-person: the player's avatar in front
                     of them, posed by the body tracker on kinect.0's frames (recorded or
                     live; else kinect.1's; with neither it stands under the tracked head),
                     the rig's views drawn from 2.5 m behind it. Presentation only: the
                     state hash is the first person's. A replay takes the recorded view
  --replay-loop      with --replay: start over at the end (needs --seconds or --frames)
  --from-attachments with --replay: the scenario, scene, input map, display and device
                     configs as the recording attached them, not the content folder's
                     (which may have changed since); written to OUT/recording-content,
                     the rest of the content folder (--content) linked in beside them
)";

// cave run --help, in the order a user meets the options: input, recording, training records and the console.
constexpr const char* usage_input_and_records = R"(  --input FILE       the action map (default content/input/default.json)
  --record FILE      keep the session's input (replayed, or a window's keyboard, mouse and
                     gamepad) and its seed, scene and display in an MCAP recording
  --compression C    with --record: lz4, zstd or none (default: lz4 for a live session,
                     the least CPU while devices run; zstd for the others, the smallest)
  --record-foxglove  with --record: once the session is done, the Foxglove channels (cave
                     export --foxglove) added to the same file beside the raw ones, which
                     a replay reads alone (the session is replayed once more for them)
  --record-ring S    keep only the last S seconds of input in memory and write them out
                     when the instructor asks -- F9, the console's "Keep", or SIGUSR1
                     (kill -USR1 PID) -- each time to a new file: --record FILE's
                     FILE-0001.mcap, FILE-0002.mcap, ... (default OUT/kept.mcap's)
  --ring-mb MB       the ring's memory bound (default 512; the oldest samples leave first)
  --trainee NAME     the trainee's pseudonym (never a real name), kept with --record, in
                     the report and in the training records
  --records FILE     the training records (SQLite) a finished scenario session is added to
                     (default: $XDG_DATA_HOME/cave/records.sqlite, else
                     ~/.local/share/cave/records.sqlite). A live or --bot session adds its
                     record by default, a --replay only when --records is given; see
                     `cave records`. When the database cannot take it (locked, read-only,
                     corrupt) the session still ends and its report is written; exit 1
  --no-records       add no training record
  --console [ADDR:]PORT
                     with a scenario: the instructor's live console, a web page at
                     http://HOST:PORT/?token=TOKEN (printed as "console: URL" before the
                     session starts; with --json on stderr): the stage, the PASS steps, the
                     fire, the extinguisher, the trainee on floor plans of the CAVE and the
                     building, the event log, and the instructor's actions (pause, resume,
                     escalate, rekindle, fail / restore the extinguisher, reset), which enter
                     the session on its next step, recorded like the F-keys. Binds 127.0.0.1
                     unless ADDR is given; port 0 picks a free one. See docs/instructor.md
  --console-token T  the console's token (16-128 letters, digits, '-', '_'; default: 128
                     random bits, new for each session)
)";

// cave run --help, in the order a user meets the options: scenarios, the scripted trainee, the cluster, the window.
constexpr const char* usage_training_and_cluster = R"(  --scenario NAME    play a training scenario (content/scenarios/NAME.json: residential,
                     industrial, evacuation, kitchen, ladder-tutorial, water-supply; or a
                     scenario file of one's own, FILE.json): the game on the Kassel CAVE
                     display (a window: the desktop), every --every'th frame written, until
                     the fire is out (the person rescued, the water supplied), the agent is
                     spent or the scenario's time limit; writes DIR/report.json and
                     DIR/report.html.
                     A --replay of a recording made in a scenario plays that scenario. (For
                     the demo scene, with --record: only the name stored with the recording.)
  --bot PROFILE      with --scenario: a scripted trainee plays it through simulated
                     devices (the Wii remote's bytes, the extinguisher's GPIO edges):
                     pass, aim-high, squeeze-first, no-sweep or stand (upright through the
                     smoke); in the kitchen blanket, wet-chemical, water, no-power-off,
                     lift-early or wet-chemical-close; in the ladder tutorial pass or
                     no-outriggers; in the water supply a team of two, pass or
                     open-before-coupled (the second person on a scripted gamepad.1);
                     --record keeps its devices;
                     with --window it is shown playing, at the session clock's pace
  --instructor KEYS  with --bot: the instructor's keys at session times, e.g. F3@40,F1@20
                     (F1 pause/resume, F2 escalate the fire, F3 force a rekindle, F4 make
                     the extinguisher fail / work again, F5 reset), recorded with the rest
  --banner           add the demo scene's PBD cloth banner (content/prefabs/banner.json) to
                     a scenario or another scene (a benchmark's load)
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
                     and presenting) instead of writing them, full screen on the monitor
                     its screens name ("monitor" in the display config); needs a display
  --resume-frame K   with --cluster: a restarted job (cave cluster) -- simulate the frames
                     before K without drawing them, then go on from frame K
  --resume-from FILE with --resume-frame and --devices: the live session's own recording
                     up to the restart; it is replayed step for step (its step log) as far
                     as it goes -- the resume frame is then at most its end -- and the live
                     devices go on from there (cave cluster passes it)
  --realtime         headless: keep pace with the wall clock, frame by frame (a replay shown
                     on a cluster's walls at its own speed); after a late frame the next ones
                     run without waiting until the session is on time again
  --no-render        simulate only: no frames, no Vulkan (the same state hash)
  --window           show the session in a window, in real time, until it is closed
                     (or for --frames/--seconds when given), with keyboard, mouse and
                     gamepad (a replay or a --bot session: their own devices, on the session
                     clock paced to the wall clock); needs a display
  --fullscreen       a window (--window implied) full screen; with a --display whose
                     screens name monitors ("monitor": "DP-1" or an index), one borderless
                     full-screen window per monitor, each showing its screens (a projector's
                     output; a monitor that is not there is an error listing those there are)
  --span             a window (--window implied) without borders over every monitor's
                     desktop, the display's whole output scaled to it (the paper's 3072x768
                     desktop over three projectors)
  --no-vsync         in a window: present as fast as possible
  --prefer-input D   whose inputs a scenario's instructions name until the player presses
                     something: keyboard, gamepad.0 or wiimote.0 (the start menu's choice;
                     default: the Wii remote if there is one, else the keyboard)
  --prediction on|off  the particle effects a scenario marks "predicted" (docs/physics.md):
                     on (default) follows the trained models where a particle cannot
                     matter, off simulates every particle; a replay does as its recording
                     did (metadata "prediction")
)";

// cave run --help, in the order a user meets the options: live devices, rendering, sound, content.
constexpr const char* usage_devices_and_sound = R"(  --devices LIST     in a window (or on a cluster's master, headless and in real time): the
                     live drivers to use besides keyboard, mouse and gamepad; one that is not
                     there is reported and retried every second (`cave devices` lists them
                     and says which are there). A live session's recording keeps a step log:
                     its replay is the same session, bit for bit. The drivers:
@DEVICES@  --gpu NAME         Vulkan device whose name contains NAME (default: $CAVE_GPU or automatic)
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

}  // namespace

// The four parts in order, the device list filled in.
std::string run_usage() {
    std::string text;
    for (const char* part : {usage_what_runs, usage_input_and_records, usage_training_and_cluster, usage_devices_and_sound}) text += part;
    text.replace(text.find("@DEVICES@"), 9, device_usage(DeviceFilter::live_hardware, 21));
    return text;
}

}  // namespace cave
