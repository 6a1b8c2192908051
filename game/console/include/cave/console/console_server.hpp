#pragma once
// The instructor's console: an HTTP server (cpp-httplib, on threads of its own) serving
// the embedded console page and its API for a session (live) or a recording (debrief).
//
// Security, as for anything that listens: it binds 127.0.0.1 unless told otherwise; every
// route but the page shell (/, /console.js, /console.css) needs "Authorization: Bearer
// TOKEN"; on a loopback address the Host header must name it (no DNS rebinding); a
// state-changing request from a foreign Origin is refused; bodies are limited to 64 KiB
// and each client to a request rate; only the embedded files are served -- no request
// path reaches the file system; every string goes out as JSON (escaped) and the page
// writes them as text.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cave/console/console_channel.hpp"
#include "cave/core/config.hpp"

namespace cave {

struct ConsoleAnswer {
    int status = 200;
    std::string body;
    std::string content_type = "application/json";
};

// What the console shows: a live session (its channel) or a recording (cave debrief).
class ConsoleBackend {
public:
    virtual ~ConsoleBackend() = default;
    // GET /api/info: {"mode": "live"|"debrief", ...} (the page's layout).
    virtual Json info() const = 0;
    // GET /api/state[?t=S]: the state now, or (debrief) at session time S.
    virtual ConsoleAnswer state(std::optional<double> t) = 0;
    // GET /api/plan: the floor plans (the building, the CAVE), fixed for the session.
    virtual ConsoleAnswer plan() = 0;
    // POST /api/instructor: an action (already checked); answers with the new state.
    virtual ConsoleAnswer instructor(const std::string& action) = 0;
    // GET /api/walls/NAME.png (live) and GET /api/frame?t=S&wall=NAME (debrief).
    virtual ConsoleAnswer wall(const std::string& name, std::optional<double> t) = 0;
    // The live session's channel for GET /api/events (SSE); none in debrief.
    virtual ConsoleChannel* channel() { return nullptr; }
    // POST /api/debrief: debrief the recording a training record names (the records page
    // opens a session this way); answers with the new /api/info. A live console cannot.
    virtual bool debriefs_records() const { return false; }
    virtual ConsoleAnswer open_recording(const std::filesystem::path& recording);
};

// A live session's backend: its channel, and the plans the session fixed at its start.
std::unique_ptr<ConsoleBackend> make_live_backend(std::shared_ptr<ConsoleChannel> channel, Json plan);

struct ConsoleSettings {
    std::string host = "127.0.0.1";
    int port = 0;  // 0: a free port
    std::string token;  // empty: a fresh one (new_console_token)
    std::optional<std::filesystem::path> records;  // the training records the records page reads
    std::size_t max_body_bytes = 64 * 1024;
    double requests_per_second = 200;  // per client address, with a burst of twice that
    int max_event_streams = 32;
    double event_hz = 5;  // the state on /api/events this often (and each event as it happens)
};

// "[ADDR:]PORT" as --console takes it; throws std::invalid_argument saying what is wrong.
void parse_console_address(const std::string& text, ConsoleSettings& settings);

class ConsoleServer {
public:
    // Binds and starts serving; throws std::runtime_error naming the address when it
    // cannot bind.
    ConsoleServer(ConsoleSettings settings, std::unique_ptr<ConsoleBackend> backend);
    ~ConsoleServer();  // stops: open event streams end
    ConsoleServer(const ConsoleServer&) = delete;
    ConsoleServer& operator=(const ConsoleServer&) = delete;

    int port() const;
    const std::string& token() const;
    // http://HOST:PORT/?token=TOKEN
    std::string url() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace cave
