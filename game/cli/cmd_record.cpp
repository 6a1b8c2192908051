#include <GLFW/glfw3.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include "cave/core/config.hpp"
#include "cave/hal/device_hub.hpp"
#include "cave/glfw_input/glfw_devices.hpp"
#include "cave/record/ring_recorder.hpp"
#include "cave/record/session_recorder.hpp"
#include "cave/options/args.hpp"
#include "commands.hpp"
#include "cave/options/content_paths.hpp"
#include "cave/session/device_catalog.hpp"
#include "cave/session/session_attachments.hpp"

namespace cave {

namespace {
std::string record_usage() {
    std::string text = R"(usage: cave record --out FILE.mcap [options]

Records devices into an MCAP file: one channel per device stream, chunks flushed at least
every 250 ms (a crash loses at most the last 250 ms), the session's metadata with it.
Inspect the result with `cave replay-info FILE`, replay it with `cave run --replay FILE`.
`cave devices` lists the devices and says which are there now.

options:
  --out FILE           the recording to write
  --simulate           record the simulated devices instead of live ones
  --devices LIST       comma-separated device ids. Live (default keyboard,mouse,gamepad.0;
                       keyboard and mouse are typed and moved in the small window it opens):
@LIVE@                       Simulated (default @DEFAULT@):
@SIMULATED@  --content DIR        the content folder with devices/*.json (default: found as for run)
  --duration S         seconds to record (default 10)
  --real-time          with --simulate: pace the simulated devices in real time (default:
                       as fast as the machine allows, in simulated time)
  --ring S             keep only the last S seconds in memory (bounded by --ring-mb too) and
                       write them to OUT-0001.mcap, OUT-0002.mcap, ... each time the process
                       gets SIGUSR1 (kill -USR1 PID): the last minutes of a long session
                       kept on request, without recording all of it
  --ring-mb MB         the ring's memory bound (default 512)
  --compression C      lz4, zstd or none (default: lz4 live -- the least CPU while the
                       devices run --, none with --simulate)
  --seed N             seed of the simulated devices, stored with the session (default 1)
  --trainee NAME       the trainee's pseudonym (lower-case, digits, - and _; never a real name)
  --scenario NAME      scenario name stored with the session (default none)
  --json               print the summary as JSON
  -h, --help           this text
)";
    std::string defaults;
    for (const std::string& id : default_simulated_devices()) defaults += (defaults.empty() ? "" : ",") + id;
    text.replace(text.find("@LIVE@"), 6, device_usage(DeviceFilter::live, 23));
    text.replace(text.find("@DEFAULT@"), 9, defaults);
    text.replace(text.find("@SIMULATED@"), 11, device_usage(DeviceFilter::simulated, 23));
    return text;
}

// SIGUSR1 with --ring: write what the ring holds now.
volatile std::sig_atomic_t g_keep = 0;
void on_keep(int) { g_keep = 1; }

// Where the samples go: the recording (SessionRecorder), or with --ring the ring, written
// out on SIGUSR1 (RingRecorder).
class Capture {
public:
    Capture(const std::filesystem::path& out, const DeviceHub& hub, const SessionMetadata& meta, const McapWriterOptions& options,
            std::optional<double> ring_s, std::size_t ring_bytes, const std::filesystem::path& content)
        : out_(out) {
        const AttachSink sink = [&](const std::string& name, const std::string& type, std::span<const std::uint8_t> data) {
            if (ring_) ring_->attach(name, type, data);
            else recorder_->attach(name, type, data);
        };
        if (ring_s) ring_.emplace(hub.streams(), meta, options, seconds_to_ns(*ring_s), ring_bytes);
        else recorder_.emplace(out, hub.streams(), meta, options);
        attach_session_files(hub.streams(), {}, content, sink);
        if (ring_s)
            std::fprintf(stderr, "cave record: keeping the last %.1f s in memory; kill -USR1 %d writes them to %s\n", *ring_s,
                         static_cast<int>(::getpid()), ring_file(out, 1).string().c_str());
    }
    void record(const Sample& s, const DepthFramePool& pool) {
        ++samples_;
        if (ring_) ring_->record(s, pool);
        else recorder_->record(s, pool);
    }
    // Between polls: chunks flushed on time, or the ring written when asked.
    void poll(Nanoseconds wall_now) {
        if (recorder_) recorder_->flush_due(wall_now);
        if (ring_ && g_keep) {
            g_keep = 0;
            const auto file = ring_file(out_, ++kept_);
            const McapWriterStats st = ring_->keep(file);
            std::fprintf(stderr, "cave record: kept the last %.1f s (%llu messages) in %s%s\n", ns_to_seconds(ring_->span()),
                         static_cast<unsigned long long>(st.messages), file.string().c_str(),
                         ring_->dropped_for_bytes() ? " (the memory bound cut the window short)" : "");
        }
    }
    void close() {
        if (recorder_) recorder_->close();
    }
    std::uint64_t messages() const { return recorder_ ? recorder_->stats().messages : samples_; }
    McapWriterStats stats() const { return recorder_ ? recorder_->stats() : McapWriterStats{}; }
    unsigned kept() const { return kept_; }
    bool ring() const { return ring_.has_value(); }

private:
    std::filesystem::path out_;
    std::optional<SessionRecorder> recorder_;
    std::optional<RingRecorder> ring_;
    std::uint64_t samples_ = 0;
    unsigned kept_ = 0;
};

// Ctrl-C ends a recording cleanly (summary and footer written) instead of leaving it to
// the crash recovery; a second Ctrl-C kills as usual.
volatile std::sig_atomic_t g_stop = 0;
void on_interrupt(int) {
    g_stop = 1;
    std::signal(SIGINT, SIG_DFL);
}

SessionMetadata session_metadata(const cli::Args& args, std::uint64_t seed, const std::string& devices) {
    SessionMetadata meta;
    meta.scenario = args.value_or("scenario", "none");
    meta.seed = seed;
    meta.trainee = args.value_or("trainee", "");
    meta.engine_version = CAVE_VERSION;
    meta.extra["devices"] = devices;
    return meta;
}

McapWriterOptions writer_options(const std::string& compression) {
    McapWriterOptions options;
    options.compression = compression_named(compression).value_or(Compression::none);
    options.library = "cave-engine " CAVE_VERSION;
    return options;
}

// Live devices: keyboard, mouse and gamepads through GLFW (a small window takes the
// keyboard and mouse), the Wii remote (hidapi) and the GPIO extinguisher (libgpiod), in
// real time. A driver whose device is not there keeps trying; the summary says why.
struct RingOptions {
    std::optional<double> seconds;
    std::size_t bytes = 512u << 20;
};

int record_live(const cli::Args& args, const std::string& out, double duration, std::uint64_t seed, const std::string& compression,
                const std::filesystem::path& content, const RingOptions& ring) {
    const std::vector<std::string> names =
        args.value("devices") ? cli::split_list(*args.value("devices")) : std::vector<std::string>{"keyboard", "mouse", "gamepad.0"};
    bool needs_window = false, needs_glfw = false;
    for (const std::string& n : names) {
        const DeviceEntry* e = find_device(n);
        if (!e || !e->live())
            throw cli::UsageError("--devices: no live driver for '" + n + "' in this build (live: " + device_ids(DeviceFilter::live) +
                                  "; the others with --simulate)");
        needs_glfw = needs_glfw || e->glfw;
        needs_window = needs_window || (e->glfw && std::string_view(e->kind) != "gamepad");
    }
    if (needs_glfw && !glfwInit()) {
        std::cerr << "cave record: GLFW cannot start: live keyboard, mouse and gamepad need a display (set DISPLAY, or run under Xvfb)\n";
        return 1;
    }
    GLFWwindow* window = nullptr;
    if (needs_window) {
        glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
        window = glfwCreateWindow(480, 120, "cave record: keyboard and mouse input here", nullptr, nullptr);
        if (!window) {
            glfwTerminate();
            std::cerr << "cave record: cannot open the input window\n";
            return 1;
        }
    }
    SteadyTimeSource wall;
    {
        DeviceHub hub(wall);
        DeviceContext context;
        context.content = content;
        context.window = window;
        for (const std::string& n : names) hub.add(find_device(n)->make_live(n, context));
        Capture recorder(out, hub, session_metadata(args, seed, "live"), writer_options(compression), ring.seconds, ring.bytes, content);
        hub.start();
        const Nanoseconds end = wall.now() + seconds_to_ns(duration);
        while (wall.now() < end && !(window && glfwWindowShouldClose(window)) && !g_stop) {
            if (needs_glfw) glfwPollEvents();
            hub.poll(wall.now());
            hub.drain([&](const Sample& s) { recorder.record(s, hub.depth_pool()); });
            recorder.poll(wall.now());
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        hub.stop();
        recorder.close();
        if (recorder.ring())
            std::printf("cave record: %llu messages from %zu live devices through the ring; %u kept\n",
                        static_cast<unsigned long long>(recorder.messages()), names.size(), recorder.kept());
        else
            std::printf("cave record: %s: %llu messages from %zu live devices, %llu chunks\n", out.c_str(),
                        static_cast<unsigned long long>(recorder.stats().messages), names.size(),
                        static_cast<unsigned long long>(recorder.stats().chunks));
        for (std::uint16_t d = 0; d < hub.device_count(); ++d) {
            const DeviceStatus st = hub.status(d);
            if (st.samples == 0 && !st.last_error.empty()) std::printf("  %s: %s\n", st.id.c_str(), st.last_error.c_str());
        }
    }
    if (window) glfwDestroyWindow(window);
    if (needs_glfw) glfwTerminate();
    return 0;
}

}  // namespace

int cmd_record(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"out", "devices", "duration", "compression", "seed", "trainee", "scenario", "content", "ring", "ring-mb"},
                                {"help", "simulate", "real-time", "json"},
                                0});
    if (args.flag("help")) {
        std::cout << record_usage();
        return 0;
    }
    const auto out = args.value("out");
    if (!out) throw cli::UsageError("--out FILE.mcap is required");
    const double duration = args.number_or("duration", 10.0, 0.0, 86400.0);
    const auto seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, std::numeric_limits<long long>::max()));
    const std::string compression = args.value_or("compression", args.flag("simulate") ? "none" : "lz4");
    if (!compression_named(compression)) throw cli::UsageError("--compression expects lz4, zstd or none, got '" + compression + "'");
    const std::filesystem::path content = find_content_dir(args.value("content"));
    // From here on Ctrl-C ends the recording cleanly, even while the devices are still being
    // set up (the loop then records nothing and closes an intact file).
    std::signal(SIGINT, on_interrupt);
    RingOptions ring;
    if (args.value("ring")) {
        ring.seconds = args.number_or("ring", 120.0, 0.1, 86400.0);
        ring.bytes = static_cast<std::size_t>(args.integer_or("ring-mb", 512, 1, 1 << 20)) << 20;
        if (!args.flag("simulate") || args.flag("real-time")) std::signal(SIGUSR1, on_keep);
        else throw cli::UsageError("--ring keeps the last seconds of a session in real time: with --simulate, add --real-time");
    } else if (args.value("ring-mb")) {
        throw cli::UsageError("--ring-mb bounds --ring's memory: give --ring S");
    }
    if (!args.flag("simulate")) return record_live(args, *out, duration, seed, compression, content, ring);
    std::vector<std::string> names = args.value("devices") ? cli::split_list(*args.value("devices")) : default_simulated_devices();
    if (names.empty()) throw cli::UsageError("--devices names no device");

    SteadyTimeSource wall;
    ManualTimeSource simulated;
    const bool real_time = args.flag("real-time");
    const TimeSource& clock = real_time ? static_cast<const TimeSource&>(wall) : simulated;
    DeviceHub hub(clock);
    try {
        for (auto& device : make_simulated_devices(names, seed, content)) hub.add(std::move(device));
    } catch (const std::invalid_argument& e) {
        throw cli::UsageError(std::string("--devices: ") + e.what());
    }
    Capture recorder(*out, hub, session_metadata(args, seed, "simulated"), writer_options(compression), ring.seconds, ring.bytes, content);

    const auto cpu_start = std::clock();
    const Nanoseconds wall_start = wall.now();
    const Nanoseconds start = clock.now();
    const Nanoseconds end = start + seconds_to_ns(duration);
    const Nanoseconds step = 10'000'000;  // devices polled every 10 ms
    hub.start();
    std::uint64_t samples = 0;
    for (Nanoseconds t = start; t <= end && !g_stop; t += step) {
        if (real_time) {
            const Nanoseconds wait = t - wall.now();
            if (wait > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait));
        } else {
            simulated.set(t);
        }
        hub.poll(t);
        hub.drain([&](const Sample& s) {
            recorder.record(s, hub.depth_pool());
            ++samples;
        });
        recorder.poll(wall.now());
    }
    hub.stop();
    recorder.close();
    const double recorded_s = g_stop ? ns_to_seconds(clock.now() - start) : duration;
    if (g_stop) std::fprintf(stderr, "cave record: interrupted after %.1f s; the recording is closed and complete\n", recorded_s);
    const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const double wall_s = ns_to_seconds(wall.now() - wall_start);
    const McapWriterStats st = recorder.stats();
    Json summary = {{"file", *out},        {"devices", names},          {"duration_s", recorded_s},   {"messages", st.messages},
                    {"chunks", st.chunks}, {"bytes", st.bytes_written}, {"compression", compression}, {"wall_s", wall_s},
                    {"cpu_s", cpu_s}};
    if (recorder.ring()) summary["ring"] = {{"seconds", *ring.seconds}, {"kept", recorder.kept()}, {"messages", recorder.messages()}};
    Json status = Json::array();
    for (std::uint16_t d = 0; d < hub.device_count(); ++d) {
        const DeviceStatus s = hub.status(d);
        status.push_back({{"id", s.id}, {"samples", s.samples}, {"dropped", s.dropped}});
    }
    summary["device_status"] = status;
    if (args.flag("json")) {
        std::cout << summary.dump(2) << "\n";
        return 0;
    }
    if (recorder.ring()) {
        std::printf("cave record: %llu messages from %zu devices over %.1f s through the ring (the last %.1f s); %u kept\n",
                    static_cast<unsigned long long>(recorder.messages()), names.size(), recorded_s, *ring.seconds, recorder.kept());
        return 0;
    }
    std::printf("cave record: %s: %llu messages from %zu devices over %.1f s (%s), %llu chunks, %.1f MB; %.2f s wall, %.2f s CPU\n", out->c_str(),
                static_cast<unsigned long long>(st.messages), names.size(), recorded_s, real_time ? "real time" : "simulated time",
                static_cast<unsigned long long>(st.chunks), static_cast<double>(st.bytes_written) / 1e6, wall_s, cpu_s);
    return 0;
}

}  // namespace cave
