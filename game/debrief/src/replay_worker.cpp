#include "cave/debrief/replay_worker.hpp"

#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>

#include "cave/debrief/debrief_link.hpp"
#include "cave/play/training_game.hpp"
#include "cave/play/training_state.hpp"
#include "cave/run/run_options.hpp"
#include "cave/run/run_plan.hpp"
#include "cave/session/session.hpp"

namespace cave::debrief {

namespace {

constexpr std::size_t max_snapshots = 120;  // a longer session gets them further apart

// A fork is a faithful copy of this process only while it runs one thread.
int thread_count() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
    return 1;
}

// The replay, planned as `cave run --replay FILE` plans it (the same defaults, so the same
// frames), but on one thread, with nothing written and the renderer deferred.
RunPlan plan_replay(const DebriefOptions& d) {
    RunOptions o;
    o.replay = d.recording.string();
    o.content = d.content;
    o.size = d.size;
    o.fps = d.fps;
    o.threads = 1;
    o.every = 1;
    o.no_records = true;
    RunPlan plan = plan_run(o);
    if (!plan.session.render) throw std::runtime_error("the replay renders nothing");  // not reached: cave run renders by default
    plan.session.render->deferred = true;
    return plan;
}

// Where each wall is in the frame's output: the display's screens, or the one view.
Json wall_viewports(const RunPlan& plan) {
    Json out = Json::object();
    const RenderSettings& r = *plan.session.render;
    if (!r.display) {
        out["view"] = {0, 0, r.width, r.height};
        return out;
    }
    for (const Screen& s : r.display->screens) out[s.name] = {s.viewport.x, s.viewport.y, s.viewport.width, s.viewport.height};
    return out;
}

struct Replay {
    RunPlan plan;
    std::unique_ptr<Session> session;
    double fps = 30;

    const TrainingGame* game() const { return plan.training ? plan.training->game.get() : nullptr; }

    // The state after presentation frame `frame` (0: the first), as the console shows it,
    // with the session's own clock beside the scenario's.
    std::string state_json(std::uint64_t frame) const {
        Json s;
        if (const TrainingGame* g = game()) {
            s = training_state_json(*g);
        } else {
            s = {{"scenario", nullptr},
                 {"stage", nullptr},
                 {"time_s", static_cast<double>(frame + 1) / fps},
                 {"paused", false},
                 {"outcome", nullptr},
                 {"pass", {{"pull", nullptr}, {"aim", nullptr}, {"squeeze", nullptr}, {"sweep", nullptr}}},
                 {"fire", nullptr},
                 {"extinguisher", nullptr},
                 {"head", nullptr},
                 {"events", Json::array()}};
        }
        s["frame"] = frame;
        s["session_time_s"] = static_cast<double>(frame) / fps;
        return s.dump();
    }

    // Replays up to `frame` and answers the request: what a snapshot's fork does.
    std::string answer(const Message& request) {
        const std::uint64_t frame = decode_frame_number(request);
        while (session->frames_stepped() < frame && session->step_frame()) {}
        if (request.kind == MessageKind::state_request) {
            if (session->frames_stepped() == frame) session->step_frame();
            return encode_message(MessageKind::state, state_json(frame));
        }
        if (request.kind == MessageKind::packet_request) {
            std::vector<std::byte> packet;
            session->capture_next_packet(packet);
            if (session->frames_stepped() != frame || !session->step_frame() || packet.empty())
                return encode_message(MessageKind::failed, "frame " + std::to_string(frame) + " is past the session's end");
            return encode_message(MessageKind::packet, std::string_view(reinterpret_cast<const char*>(packet.data()), packet.size()));
        }
        ImageRgba8 image;
        session->capture_next_frame(image);
        if (session->frames_stepped() != frame || !session->step_frame() || image.width == 0)
            return encode_message(MessageKind::failed, "frame " + std::to_string(frame) + " is past the session's end");
        return encode_message(MessageKind::frame, frame_bytes(image));
    }

    static std::string frame_bytes(const ImageRgba8& image) {
        std::string bytes(8 + image.pixels.size(), '\0');
        std::memcpy(bytes.data(), &image.width, 4);
        std::memcpy(bytes.data() + 4, &image.height, 4);
        std::memcpy(bytes.data() + 8, image.pixels.data(), image.pixels.size());
        return bytes;
    }
};

// The next request on a child's link; a child leaves when its parent has gone (the link's
// end) or the link is broken.
Message next_request_or_exit(int fd) {
    std::optional<Message> m;
    try {
        m = read_message(fd);
    } catch (const std::exception&) {
        _exit(1);
    }
    if (!m) _exit(0);
    return std::move(*m);
}

// The renderer's life: a copy of the replay at its start (the same scene and assets), which
// opens the renderer once and draws the frame packets the snapshots' forks make -- as a
// render cluster's node draws the master's. A seek then costs no renderer start.
[[noreturn]] void serve_renderer(Replay& replay, int fd) {
    for (;;) {
        const Message packet = next_request_or_exit(fd);
        MessageKind kind = MessageKind::frame;
        std::string answer;
        try {
            ImageRgba8 image;
            replay.session->draw_packet(std::span(reinterpret_cast<const std::byte*>(packet.bytes.data()), packet.bytes.size()), image);
            answer = Replay::frame_bytes(image);
        } catch (const std::exception& e) {
            kind = MessageKind::failed;
            answer = std::string("the renderer cannot draw the packet: ") + e.what();
        }
        try {
            write_message(fd, kind, answer);
        } catch (const std::exception&) {
            _exit(1);
        }
    }
}

// A snapshot's life: parked at its frame, it answers each request through a fork of itself
// (which replays on from here) and stays where it is.
[[noreturn]] void serve_snapshot(Replay& replay, int fd) {
    for (;;) {
        const Message request = next_request_or_exit(fd);
        int out[2];
        if (pipe(out) != 0) {
            write_message(fd, MessageKind::failed, std::string("cannot make a pipe: ") + std::strerror(errno));
            continue;
        }
        const pid_t pid = fork();
        if (pid == 0) {
            ::close(out[0]);
            ::close(fd);
            prctl(PR_SET_PDEATHSIG, SIGKILL);
            std::string answer;
            try {
                answer = replay.answer(request);
            } catch (const std::exception& e) {
                answer = encode_message(MessageKind::failed, e.what());
            }
            try {
                write_bytes(out[1], answer);
            } catch (const std::exception&) {
                _exit(1);
            }
            _exit(0);  // no destructors: they are the snapshot's, and it lives on
        }
        ::close(out[1]);
        std::string answer;
        char buffer[1 << 16];
        for (;;) {
            const ssize_t n = ::read(out[0], buffer, sizeof buffer);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) break;
            answer.append(buffer, static_cast<std::size_t>(n));
        }
        ::close(out[0]);
        int status = 0;
        while (pid > 0 && waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
        try {
            if (pid > 0 && decode_message(answer)) {
                write_bytes(fd, answer);  // relayed whole
            } else {
                const std::string why = pid < 0               ? std::string("cannot fork: ") + std::strerror(errno)
                                        : WIFSIGNALED(status) ? "it ended on signal " + std::to_string(WTERMSIG(status))
                                                              : "it ended with status " + std::to_string(WEXITSTATUS(status));
                write_message(fd, MessageKind::failed, "the replay of frame " + std::to_string(decode_frame_number(request)) + " failed: " + why);
            }
        } catch (const std::exception&) {
            _exit(1);
        }
    }
}

struct Snapshot {
    std::uint64_t frame = 0;  // frames stepped when it was taken
    pid_t pid = -1;
    int fd = -1;  // this process's end of its link
};

class SnapshotTree {
public:
    SnapshotTree(Replay& replay, int server_fd) : replay_(replay), server_fd_(server_fd) {}
    ~SnapshotTree() {
        if (renderer_.fd >= 0) ::close(renderer_.fd);
        if (renderer_.pid > 0) snapshots_.push_back({0, renderer_.pid, -1});
        for (const Snapshot& s : snapshots_)
            if (s.fd >= 0) ::close(s.fd);  // each sees the end and leaves
        for (const Snapshot& s : snapshots_) {
            int status = 0;
            while (waitpid(s.pid, &status, 0) < 0 && errno == EINTR) {}
        }
    }

    // A copy of the replay as it is now, in a process of its own serving `serve` on its link.
    Snapshot fork_copy(void (*serve)(Replay&, int)) {
        if (const int threads = thread_count(); threads != 1)
            throw std::runtime_error("a snapshot needs the replay on one thread; it runs " + std::to_string(threads));
        int link[2];
        if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, link) != 0)
            throw std::runtime_error(std::string("socketpair: ") + std::strerror(errno));
        const pid_t parent = getpid();
        const pid_t pid = fork();
        if (pid < 0) throw std::runtime_error(std::string("cannot fork a snapshot: ") + std::strerror(errno));
        if (pid == 0) {
            prctl(PR_SET_PDEATHSIG, SIGKILL);
            if (getppid() != parent) _exit(0);
            ::close(link[0]);
            ::close(server_fd_);  // the server's end of the stream is the replay process's alone
            for (const Snapshot& s : snapshots_) ::close(s.fd);
            if (renderer_.fd >= 0) ::close(renderer_.fd);
            serve(replay_, link[1]);
            _exit(0);
        }
        ::close(link[1]);
        return {replay_.session->frames_stepped(), pid, link[0]};
    }

    void take() { snapshots_.push_back(fork_copy(serve_snapshot)); }
    // The renderer, forked before the first frame. With a display only: a frame packet
    // carries a display rig's frame (else each fork draws its own).
    void start_renderer() {
        if (replay_.plan.session.render->display) renderer_ = fork_copy(serve_renderer);
    }

    // Relays a request to the last snapshot at or before its frame and its answer back; a
    // frame goes as a packet through the renderer while it takes them.
    std::optional<Message> ask(const Message& request) {
        const std::uint64_t frame = decode_frame_number(request);
        const Snapshot* best = &snapshots_.front();
        for (const Snapshot& s : snapshots_)
            if (s.frame <= frame) best = &s;
        if (request.kind == MessageKind::frame_request && renderer_.fd >= 0) {
            write_message(best->fd, MessageKind::packet_request, request.bytes);
            std::optional<Message> packet = read_message(best->fd);
            if (!packet || packet->kind != MessageKind::packet) return packet;
            write_message(renderer_.fd, MessageKind::packet, packet->bytes);
            std::optional<Message> drawn = read_message(renderer_.fd);
            if (drawn && drawn->kind == MessageKind::frame) return drawn;
            // A packet the renderer cannot take (say, a mesh made after the start): the
            // forks draw their frames themselves from now on.
            std::cerr << "cave debrief: " << (drawn ? drawn->bytes : std::string("the renderer has ended"))
                      << "; each frame is drawn on its own now\n";
            ::close(renderer_.fd);
            renderer_.fd = -1;
        }
        write_message(best->fd, request.kind, request.bytes);
        return read_message(best->fd);
    }

    std::size_t size() const { return snapshots_.size(); }

private:
    Replay& replay_;
    int server_fd_;
    std::vector<Snapshot> snapshots_;
    Snapshot renderer_;
};

Json info_json(const Replay& r, std::uint64_t frames, const Json& events, std::size_t snapshots, double every_s, const DebriefOptions& o) {
    const Json viewports = wall_viewports(r.plan);
    Json walls = Json::array();  // the display's order (the viewports' keys are sorted)
    if (const auto& display = r.plan.session.render->display)
        for (const Screen& s : display->screens) walls.push_back(s.name);
    else walls.push_back("view");
    Json plan = Json::object();
    if (const TrainingGame* g = r.game()) plan = training_plan_json(*g, r.plan.display ? &r.plan.display->config : nullptr);
    return {{"mode", "debrief"},
            {"duration_s", static_cast<double>(frames) / r.fps},
            {"fps", r.fps},
            {"frames", frames},
            {"events", events},
            {"walls", walls},
            {"viewports", viewports},
            {"size", {r.plan.session.render->width, r.plan.session.render->height}},
            {"plan", plan},
            {"scenario", r.plan.training ? Json(r.plan.training->scenario) : Json(nullptr)},
            {"trainee", r.plan.trainee.empty() ? Json(nullptr) : Json(r.plan.trainee)},
            {"recording", o.recording.filename().string()},
            {"snapshots", {{"count", snapshots}, {"every_s", every_s}}}};
}

}  // namespace

int run_replay_worker(const DebriefOptions& options, int fd) {
    std::signal(SIGPIPE, SIG_IGN);
    Replay replay;
    std::unique_ptr<SnapshotTree> tree;
    try {
        replay.plan = plan_replay(options);
        replay.fps = replay.plan.session.fps;
        replay.session = std::make_unique<Session>(replay.plan.session);
        tree = std::make_unique<SnapshotTree>(replay, fd);
        // Snapshots every few seconds of session time, further apart for a long session.
        const double planned = std::round(replay.plan.session.seconds * replay.fps);
        auto every = static_cast<std::uint64_t>(std::max(1.0, std::round(options.snapshot_every_s * replay.fps)));
        every = std::max(every, static_cast<std::uint64_t>(std::ceil(planned / static_cast<double>(max_snapshots))));
        // Run through once: the snapshots, and the events at the session times they came.
        Json events = Json::array();
        std::size_t seen = 0;
        tree->start_renderer();
        tree->take();
        while (replay.session->step_frame()) {
            if (const TrainingGame* g = replay.game()) {
                const auto& all = g->events();
                for (; seen < all.size(); ++seen) {
                    Json e =
                        training_event_json(static_cast<double>(replay.session->frames_stepped() - 1) / replay.fps, all[seen].kind, all[seen].detail);
                    e["scenario_time_s"] = all[seen].t;
                    events.push_back(std::move(e));
                }
            }
            if (replay.session->frames_stepped() % every == 0) tree->take();
        }
        const std::uint64_t frames = replay.session->frames_stepped();
        write_message(fd, MessageKind::ready,
                      info_json(replay, frames, events, tree->size(), static_cast<double>(every) / replay.fps, options).dump());
    } catch (const std::exception& e) {
        try {
            write_message(fd, MessageKind::failed, e.what());
        } catch (const std::exception&) {}
        return 1;
    }
    // Serve: each request to its snapshot, until the server closes the link.
    try {
        for (;;) {
            const std::optional<Message> request = read_message(fd);
            if (!request) return 0;
            if (request->kind != MessageKind::state_request && request->kind != MessageKind::frame_request) {
                write_message(fd, MessageKind::failed, "the replay answers state and frame requests only");
                continue;
            }
            const std::optional<Message> answer = tree->ask(*request);
            if (!answer) throw LinkError("a snapshot ended");
            write_message(fd, answer->kind, answer->bytes);
        }
    } catch (const std::exception& e) {
        std::cerr << "cave debrief: the replay process: " << e.what() << "\n";
        return 1;
    }
}

std::vector<std::string> replay_worker_command(const DebriefOptions& o, int fd) {
    std::vector<std::string> argv{"cave", "debrief", "--replay-worker", std::to_string(fd), o.recording.string()};
    if (o.content) argv.insert(argv.end(), {"--content", *o.content});
    if (o.size) argv.insert(argv.end(), {"--size", std::to_string(o.size->first) + "x" + std::to_string(o.size->second)});
    char number[64];
    std::snprintf(number, sizeof number, "%.17g", o.fps);
    argv.insert(argv.end(), {"--fps", number});
    std::snprintf(number, sizeof number, "%.17g", o.snapshot_every_s);
    argv.insert(argv.end(), {"--snapshot-every", number});
    return argv;
}

}  // namespace cave::debrief
