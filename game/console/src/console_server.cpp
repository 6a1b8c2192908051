#include "cave/console/console_server.hpp"

#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <stdexcept>
#include <thread>

#include "cave/console/console_assets.hpp"
#include "cave/console/console_requests.hpp"
#include "cave/records/record_store.hpp"

namespace cave {

namespace {

using Clock = std::chrono::steady_clock;

bool loopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0; }

// A token bucket per client address: `rate` requests a second, bursts of twice that.
class RateLimiter {
public:
    explicit RateLimiter(double rate) : rate_(rate) {}
    bool allow(const std::string& client) {
        const std::lock_guard lock(mutex_);
        const auto now = Clock::now();
        if (buckets_.size() > 4096) buckets_.clear();  // many addresses: start over rather than grow
        auto [it, fresh] = buckets_.try_emplace(client, Bucket{2 * rate_, now});
        Bucket& b = it->second;
        if (!fresh) b.tokens = std::min(2 * rate_, b.tokens + std::chrono::duration<double>(now - b.last).count() * rate_);
        b.last = now;
        if (b.tokens < 1) return false;
        b.tokens -= 1;
        return true;
    }

private:
    struct Bucket {
        double tokens;
        Clock::time_point last;
    };
    double rate_;
    std::mutex mutex_;
    std::map<std::string, Bucket> buckets_;
};

void answer(httplib::Response& res, const ConsoleAnswer& a) {
    res.status = a.status;
    res.set_content(a.body, a.content_type.c_str());
}

void error(httplib::Response& res, int status, const std::string& message) {
    res.status = status;
    res.set_content(json_error(message), "application/json");
}

std::string sse(const char* event, const std::string& data) { return std::string("event: ") + event + "\ndata: " + data + "\n\n"; }

}  // namespace

void parse_console_address(const std::string& text, ConsoleSettings& s) {
    const auto colon = text.rfind(':');
    const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
    if (colon != std::string::npos) {
        std::string host = text.substr(0, colon);
        if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
        if (host.empty()) throw std::invalid_argument("--console ADDR:PORT: the address before ':' is empty");
        s.host = host;
    }
    if (port.empty() || port.size() > 5 || !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::stoi(port) > 65535)
        throw std::invalid_argument("--console expects [ADDR:]PORT with a port 0-65535 (0: a free one), got '" + text + "'");
    s.port = std::stoi(port);
}

struct ConsoleServer::Impl {
    ConsoleSettings settings;
    std::unique_ptr<ConsoleBackend> backend;
    httplib::Server server;
    RateLimiter limiter;
    std::thread thread;
    std::atomic<bool> stopping{false};
    std::atomic<int> streams{0};
    int port = 0;

    Impl(ConsoleSettings s, std::unique_ptr<ConsoleBackend> b)
        : settings(std::move(s)), backend(std::move(b)), limiter(settings.requests_per_second) {}

    // The Host header a browser sends for this server (a loopback server answers to no other).
    bool host_allowed(const httplib::Request& req) const {
        if (!loopback(settings.host)) return true;
        const std::string host = req.get_header_value("Host"), p = ":" + std::to_string(port);
        for (const char* name : {"127.0.0.1", "localhost", "[::1]"})
            if (host == name + p) return true;
        return host == settings.host + p;
    }

    bool authorised(const httplib::Request& req) const {
        const std::string header = req.get_header_value("Authorization");
        const std::string prefix = "Bearer ";
        return header.size() > prefix.size() && header.compare(0, prefix.size(), prefix) == 0 &&
               same_secret(std::string_view(header).substr(prefix.size()), settings.token);
    }

    // Before any route: the rate, the Host, the token (for all but the page shell), the Origin
    // of a state-changing request.
    httplib::Server::HandlerResponse screen(const httplib::Request& req, httplib::Response& res) {
        res.set_header("Cache-Control", "no-store");
        res.set_header("X-Content-Type-Options", "nosniff");
        res.set_header("Referrer-Policy", "no-referrer");  // the token is in the page's URL
        res.set_header("X-Frame-Options", "DENY");
        if (!limiter.allow(req.remote_addr)) {
            error(res, 429, "too many requests: slow down");
            return httplib::Server::HandlerResponse::Handled;
        }
        if (!host_allowed(req)) {
            error(res, 421, "this console answers to its own address only");
            return httplib::Server::HandlerResponse::Handled;
        }
        if (req.method == "POST") {
            const std::string origin = req.get_header_value("Origin");
            if (!origin.empty() && origin != "http://" + req.get_header_value("Host")) {
                error(res, 403, "a request from another origin (" + origin + ") may not change the session");
                return httplib::Server::HandlerResponse::Handled;
            }
            if (req.get_header_value("Sec-Fetch-Site") == "cross-site") {
                error(res, 403, "a cross-site request may not change the session");
                return httplib::Server::HandlerResponse::Handled;
            }
        }
        if (!console_asset(req.path) && !authorised(req)) {
            res.set_header("WWW-Authenticate", "Bearer");
            error(res, 401, "the console's token is needed: Authorization: Bearer TOKEN (the page takes it from its URL)");
            return httplib::Server::HandlerResponse::Handled;
        }
        return httplib::Server::HandlerResponse::Unhandled;
    }

    std::optional<double> time_param(const httplib::Request& req, httplib::Response& res, bool& bad) {
        bad = false;
        if (!req.has_param("t")) return std::nullopt;
        const auto t = parse_session_time(req.get_param_value("t"));
        if (const auto* e = std::get_if<ConsoleRequestError>(&t)) {
            error(res, e->status, e->message);
            bad = true;
            return std::nullopt;
        }
        return std::get<double>(t);
    }

    void events(const httplib::Request&, httplib::Response& res) {
        ConsoleChannel* channel = backend->channel();
        if (!channel) return error(res, 404, "a debrief has no live events: ask /api/state?t=S");
        if (streams.fetch_add(1) >= settings.max_event_streams) {
            streams.fetch_sub(1);
            return error(res, 503, "too many event streams open");
        }
        res.set_header("X-Accel-Buffering", "no");
        const auto period = std::chrono::milliseconds(static_cast<int>(1000.0 / settings.event_hz));
        struct Cursor {
            std::uint64_t version = 0, next_event = 0;
            bool ended = false;
        };
        auto cursor = std::make_shared<Cursor>();
        res.set_chunked_content_provider(
            "text/event-stream",
            [this, channel, period, cursor](std::size_t, httplib::DataSink& sink) {
                if (stopping || cursor->ended) {
                    sink.done();
                    return true;
                }
                const ConsoleChannel::Update u = channel->wait_newer(cursor->version, period);
                std::string out;
                for (const std::string& e : channel->events_from(cursor->next_event, cursor->next_event)) out += sse("event", e);
                if (u.state) out += sse("state", *u.state);  // at least every period, newer or not
                if (u.closed) {
                    out += sse("end", "{}");
                    cursor->ended = true;
                }
                cursor->version = u.version;
                if (out.empty()) out = ": waiting\n\n";
                return sink.write(out.data(), out.size());
            },
            [this](bool) { streams.fetch_sub(1); });
    }

    void records(const httplib::Request& req, httplib::Response& res) {
        if (!settings.records) return error(res, 404, "this console has no training records");
        RecordFilter filter;
        if (req.has_param("trainee")) {
            const std::string t = req.get_param_value("trainee");
            if (!valid_trainee_filter(t)) return error(res, 400, "trainee: 1-64 printable characters");
            filter.trainee = t;
        }
        try {
            RecordStore store(*settings.records, RecordStore::Access::read);
            Json sessions = Json::array();
            for (const TrainingRecord& r : store.list(filter)) sessions.push_back(to_json(r));
            res.set_content(Json{{"sessions", sessions}, {"debrief", backend->debriefs_records()}}.dump(), "application/json");
        } catch (const std::exception& e) {
            error(res, 503, std::string("the training records cannot be read: ") + e.what());
        }
    }

    // The session a training record names, debriefed (the records page's link).
    void open_session(const httplib::Request& req, httplib::Response& res) {
        const auto parsed = parse_debrief_request(req.body);
        if (const auto* e = std::get_if<ConsoleRequestError>(&parsed)) return error(res, e->status, e->message);
        if (!backend->debriefs_records()) return error(res, 409, "this console shows a live session: debrief a recorded one with cave debrief");
        if (!settings.records) return error(res, 404, "this console has no training records");
        std::optional<TrainingRecord> record;
        try {
            RecordStore store(*settings.records, RecordStore::Access::read);
            record = store.find(std::get<std::string>(parsed));
        } catch (const std::exception& e) {
            return error(res, 503, std::string("the training records cannot be read: ") + e.what());
        }
        if (!record || record->id != std::get<std::string>(parsed)) return error(res, 404, "no training record " + std::get<std::string>(parsed));
        if (record->recording.empty()) return error(res, 404, "that session was not recorded: there is nothing to debrief");
        answer(res, backend->open_recording(record->recording));  // the path the records hold, never one from the request
    }

    void routes() {
        server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) { return screen(req, res); });
        for (const std::string& path : console_asset_paths())
            server.Get(path, [path](const httplib::Request&, httplib::Response& res) {
                const ConsoleAsset* a = console_asset(path);
                res.set_header("Content-Security-Policy",
                               "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; connect-src 'self'; "
                               "frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
                res.set_content(std::string(a->bytes), a->content_type);
            });
        server.Get("/api/info",
                   [this](const httplib::Request&, httplib::Response& res) { res.set_content(backend->info().dump(), "application/json"); });
        server.Get("/api/state", [this](const httplib::Request& req, httplib::Response& res) {
            bool bad = false;
            const auto t = time_param(req, res, bad);
            if (!bad) answer(res, backend->state(t));
        });
        server.Get("/api/plan", [this](const httplib::Request&, httplib::Response& res) { answer(res, backend->plan()); });
        server.Get("/api/events", [this](const httplib::Request& req, httplib::Response& res) { events(req, res); });
        server.Post("/api/instructor", [this](const httplib::Request& req, httplib::Response& res) {
            const auto parsed = parse_instructor_request(req.body);
            if (const auto* e = std::get_if<ConsoleRequestError>(&parsed)) return error(res, e->status, e->message);
            answer(res, backend->instructor(std::get<std::string>(parsed)));
        });
        server.Get(R"(/api/walls/([A-Za-z0-9_-]{1,32})\.png)",
                   [this](const httplib::Request& req, httplib::Response& res) { answer(res, backend->wall(req.matches[1].str(), std::nullopt)); });
        server.Get("/api/frame", [this](const httplib::Request& req, httplib::Response& res) {
            bool bad = false;
            const auto t = time_param(req, res, bad);
            if (bad) return;
            const std::string wall = req.get_param_value("wall");
            if (!t || !valid_wall_name(wall)) return error(res, 400, "expected /api/frame?t=SECONDS&wall=NAME");
            answer(res, backend->wall(wall, t));
        });
        server.Get("/api/records", [this](const httplib::Request& req, httplib::Response& res) { records(req, res); });
        server.Post("/api/debrief", [this](const httplib::Request& req, httplib::Response& res) { open_session(req, res); });
        // Every other answer of 400 or more without a body (no route: 404; too large: 413) says why as JSON.
        server.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
            if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
            const std::string why = res.status == 404   ? "no such page or API (the console serves its own files only)"
                                    : res.status == 413 ? "the request is too large (64 KiB at most)"
                                                        : "the request was refused";
            res.set_content(json_error(why), "application/json");
            return httplib::Server::HandlerResponse::Handled;
        }));
        server.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
            std::string why = "internal error";
            try {
                if (ep) std::rethrow_exception(ep);
            } catch (const std::exception& e) {
                why += std::string(": ") + e.what();
            } catch (...) {}
            error(res, 500, why);
        });
    }
};

ConsoleAnswer ConsoleBackend::open_recording(const std::filesystem::path&) {
    return {409, json_error("this console shows a live session: debrief a recorded one with cave debrief")};
}

ConsoleServer::ConsoleServer(ConsoleSettings settings, std::unique_ptr<ConsoleBackend> backend)
    : impl_(std::make_unique<Impl>(std::move(settings), std::move(backend))) {
    Impl& m = *impl_;
    if (m.settings.token.empty()) m.settings.token = new_console_token();
    m.server.set_payload_max_length(m.settings.max_body_bytes);
    m.server.set_read_timeout(5, 0);  // a client that stops sending is let go
    m.server.set_write_timeout(5, 0);  // and one that stops reading
    m.server.set_keep_alive_max_count(1000);
    m.server.set_keep_alive_timeout(1);  // an idle connection holds up the end of a session a second at most
    const int pool = m.settings.max_event_streams + 16;  // every event stream holds a thread
    m.server.new_task_queue = [pool] { return new httplib::ThreadPool(static_cast<std::size_t>(pool)); };
    m.routes();
    m.port = m.settings.port == 0 ? m.server.bind_to_any_port(m.settings.host)
                                  : (m.server.bind_to_port(m.settings.host, m.settings.port) ? m.settings.port : -1);
    if (m.port <= 0) throw std::runtime_error("the console cannot listen on " + m.settings.host + ":" + std::to_string(m.settings.port));
    m.thread = std::thread([&m] { m.server.listen_after_bind(); });
    // Serving before the constructor returns: a server stopped before it has started
    // listening would never notice (cpp-httplib), and its thread never end.
    for (int i = 0; i < 500 && !m.server.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

ConsoleServer::~ConsoleServer() {
    impl_->stopping = true;
    impl_->server.stop();
    if (impl_->thread.joinable()) impl_->thread.join();
}

int ConsoleServer::port() const { return impl_->port; }
const std::string& ConsoleServer::token() const { return impl_->settings.token; }

std::string ConsoleServer::url() const {
    const std::string& h = impl_->settings.host;
    const std::string host = h.find(':') != std::string::npos ? "[" + h + "]" : h;
    return "http://" + host + ":" + std::to_string(impl_->port) + "/?token=" + impl_->settings.token;
}

}  // namespace cave
