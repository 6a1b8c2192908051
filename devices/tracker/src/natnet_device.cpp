// The NatNet tracker device: a command socket that says hello to Motive and asks for its
// rigid bodies' names, a data socket on the multicast group (or, in unicast, the command
// socket itself), and the configured body's pose out of every frame that tracks it.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "cave/core/config.hpp"
#include "cave/core/log.hpp"
#include "cave/tracker/natnet.hpp"

namespace cave::natnet {

namespace {

bool ipv4(const std::string& text, in_addr& out) { return ::inet_pton(AF_INET, text.c_str(), &out) == 1; }

std::string dotted(const std::uint8_t a[4]) {
    return std::to_string(a[0]) + "." + std::to_string(a[1]) + "." + std::to_string(a[2]) + "." + std::to_string(a[3]);
}

std::uint16_t read_port(const ConfigNode& node) {
    const std::uint32_t port = node.as_uint32();
    if (port == 0 || port > 65535) node.fail_expected("a UDP port, 1 to 65535");
    return static_cast<std::uint16_t>(port);
}

std::string read_ipv4(const ConfigNode& node, const char* what) {
    const std::string text = node.as_string();
    in_addr a{};
    if (!ipv4(text, a)) node.fail_expected(std::string("an IPv4 address (") + what + ")");
    return text;
}

}  // namespace

Options load_config(const std::filesystem::path& path) {
    const JsonDocument doc = load_json_file(path);
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "server", "command_port", "mode", "multicast_group", "data_port", "local_interface", "body", "up", "offset"});
    Options o;
    o.body_id = 1;  // Motive numbers its first rigid body 1
    if (auto s = root.find("server")) o.server = read_ipv4(*s, "Motive's machine");
    if (auto p = root.find("command_port")) o.command_port = read_port(*p);
    if (auto p = root.find("data_port")) o.data_port = read_port(*p);
    if (auto g = root.find("multicast_group")) {
        o.multicast = read_ipv4(*g, "Motive's multicast group");
        in_addr a{};
        ipv4(o.multicast, a);
        if ((ntohl(a.s_addr) >> 28) != 0xe) g->fail_expected("a multicast address, 224.0.0.0 to 239.255.255.255");
    }
    if (auto m = root.find("mode")) {
        const std::string mode = m->as_string();
        if (mode != "multicast" && mode != "unicast") m->fail_expected("\"multicast\" (Motive's default) or \"unicast\"");
        if (mode == "unicast") o.multicast.clear();
    }
    if (auto i = root.find("local_interface")) o.local_interface = read_ipv4(*i, "this machine's address on Motive's network");
    if (auto b = root.find("body")) {
        if (b->is_string()) {
            o.body_name = b->as_string();
            if (o.body_name.empty() || o.body_name.size() > 255) b->fail_expected("a rigid body's name (1 to 255 characters) or id");
            o.body_id.reset();
        } else {
            const std::int64_t id = b->as_int();
            if (id < 0 || id > 0x7fffffff) b->fail_expected("a rigid body's id (Motive's Streaming ID) or name");
            o.body_id = static_cast<std::int32_t>(id);
        }
    }
    o.room = read_room_frame(root, o.room);
    return o;
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto resend_every = std::chrono::seconds(1);

class NatNetTracker final : public Device {
public:
    NatNetTracker(std::string id, Options options) : id_(std::move(id)), o_(std::move(options)) {}
    ~NatNetTracker() override { disconnect(); }

    std::string id() const override { return id_; }
    std::vector<StreamInfo> streams() const override { return {{"pose", SampleKind::pose, 120.0, "m"}}; }

    bool connect(std::string& error) override {
        disconnect();
        server_ = {};
        server_.sin_family = AF_INET;
        server_.sin_port = htons(o_.command_port);
        in_addr local{};
        if (!ipv4(o_.server, server_.sin_addr) || !ipv4(o_.local_interface, local)) {
            error = "NatNet: \"" + o_.server + "\" or \"" + o_.local_interface + "\" is not an IPv4 address";
            return false;
        }
        command_ = open_socket(local.s_addr, 0, error);
        if (command_ < 0) return false;
        if (!o_.multicast.empty()) {
            data_ = open_socket(htonl(INADDR_ANY), o_.data_port, error);
            if (data_ < 0) return fail(error, "");
            ip_mreq join{};
            ipv4(o_.multicast, join.imr_multiaddr);
            join.imr_interface = local;
            if (::setsockopt(data_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &join, sizeof join) != 0)
                return fail(error,
                            "NatNet: cannot join the multicast group " + o_.multicast + " on " + o_.local_interface + ": " + std::strerror(errno));
        }
        info_.reset();
        models_.reset();
        body_.reset();
        if (o_.body_id) body_ = *o_.body_id;
        send(connect_request(), last_connect_);
        last_models_ = last_keep_alive_ = Clock::now();
        return true;
    }

    ReadResult read(SampleSink& sink, Nanoseconds, Nanoseconds timeout) override {
        if (command_ < 0) return {ReadStatus::lost, "not connected"};
        pollfd p[2] = {{command_, POLLIN, 0}, {data_, POLLIN, 0}};  // a negative fd is not polled
        const int ready = ::poll(p, 2, static_cast<int>(timeout / 1'000'000));
        if (ready < 0 && errno != EINTR) return {ReadStatus::lost, std::string("waiting for Motive: ") + std::strerror(errno)};
        for (int fd : {command_, data_}) {
            if (fd < 0) continue;
            if (std::string error; !drain(fd, fd == command_, sink, error)) return {ReadStatus::lost, error};
        }
        chase();
        return {};
    }

    void disconnect() override {
        if (command_ >= 0) ::close(command_);
        if (data_ >= 0) ::close(data_);
        command_ = data_ = -1;
    }

private:
    int open_socket(in_addr_t address, std::uint16_t port, std::string& error) {
        const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
        if (fd < 0) {
            error = std::string("NatNet: cannot open a UDP socket: ") + std::strerror(errno);
            return -1;
        }
        const int one = 1;  // several clients on one machine share the multicast port, as Motive's own do
        ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        sockaddr_in at{};
        at.sin_family = AF_INET;
        at.sin_addr.s_addr = address;
        at.sin_port = htons(port);
        if (::bind(fd, reinterpret_cast<const sockaddr*>(&at), sizeof at) != 0) {
            error = "NatNet: cannot listen on UDP port " + std::to_string(port) + ": " + std::strerror(errno);
            ::close(fd);
            return -1;
        }
        return fd;
    }

    bool fail(std::string& error, const std::string& why) {
        if (!why.empty()) error = why;
        disconnect();
        return false;
    }

    void send(const std::vector<std::uint8_t>& packet, Clock::time_point& when) {
        // A lost request is sent again (chase); a failure here is not the session's.
        (void)::sendto(command_, packet.data(), packet.size(), 0, reinterpret_cast<const sockaddr*>(&server_), sizeof server_);
        when = Clock::now();
    }

    // What is still to be had from Motive: its server info, the bodies' names; in unicast,
    // a keep-alive so that it keeps streaming.
    void chase() {
        const auto now = Clock::now();
        if (!info_ && now - last_connect_ >= resend_every) send(connect_request(), last_connect_);
        if (info_ && !models_ && now - last_models_ >= resend_every) send(empty_request(MessageId::request_model_def), last_models_);
        if (o_.multicast.empty() && now - last_keep_alive_ >= resend_every) send(empty_request(MessageId::keep_alive), last_keep_alive_);
    }

    bool drain(int fd, bool command, SampleSink& sink, std::string& error) {
        for (;;) {
            sockaddr_in from{};
            socklen_t from_size = sizeof from;
            const ssize_t n = ::recvfrom(fd, buffer_, sizeof buffer_, 0, reinterpret_cast<sockaddr*>(&from), &from_size);
            if (n < 0) {
                if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return true;
                error = std::string("reading Motive's packets: ") + std::strerror(errno);
                return false;
            }
            if (command && from.sin_addr.s_addr != server_.sin_addr.s_addr) continue;  // not Motive's
            handle(sink, std::span<const std::uint8_t>(buffer_, static_cast<std::size_t>(n)));
        }
    }

    void handle(SampleSink& sink, std::span<const std::uint8_t> datagram) {
        Packet packet;
        std::string error;
        if (!split_packet(datagram, packet, error)) return bad(error);
        switch (static_cast<MessageId>(packet.id)) {
            case MessageId::server_info: return server_info(packet.payload);
            case MessageId::model_def: return model_definitions(packet.payload);
            case MessageId::frame_of_data: return frame(sink, packet.payload);
            default: return;  // responses, messages, echoes: nothing a pose needs
        }
    }

    void server_info(std::span<const std::uint8_t> payload) {
        ServerInfo info;
        std::string error;
        if (!parse_server_info(payload, info, error)) return bad(error);
        const bool first = !info_;
        info_ = info;
        if (!first) return;
        std::string line = id_ + ": " + info.application + " " + dotted(info.application_version) + ", NatNet " + dotted(info.natnet_version);
        if (info.has_connection_info)
            line += info.multicast ? ", multicast " + dotted(info.multicast_group) + ":" + std::to_string(info.data_port) : ", unicast";
        log_info("natnet", "{}", line);
        if (info.natnet_version[0] < 3) log_warn("natnet", "{}: NatNet {} is not read (3.0 and later are)", id_, dotted(info.natnet_version));
        if (info.has_connection_info && info.multicast != !o_.multicast.empty())
            log_warn("natnet", "{}: Motive streams {} but natnet.json says {}", id_, info.multicast ? "multicast" : "unicast",
                     o_.multicast.empty() ? "unicast" : "multicast");
        send(empty_request(MessageId::request_model_def), last_models_);
    }

    void model_definitions(std::span<const std::uint8_t> payload) {
        if (!info_) return;
        ModelDefinitions models;
        std::string error;
        if (!parse_model_definitions(payload, info_->version(), models, error)) return bad(error);
        models_ = std::move(models);
        if (o_.body_name.empty()) return;
        std::string names;
        body_.reset();
        for (const RigidBodyDescription& d : models_->rigid_bodies) {
            if (d.name == o_.body_name) body_ = d.id;
            names += (names.empty() ? "" : ", ") + d.name;
        }
        if (!body_) log_warn("natnet", "{}: Motive has no rigid body \"{}\" (it has: {})", id_, o_.body_name, names.empty() ? "none" : names);
    }

    void frame(SampleSink& sink, std::span<const std::uint8_t> payload) {
        if (!info_) return;  // its layout depends on the version the server info says
        std::string error;
        if (!parse_frame(payload, info_->version(), frame_, error)) return bad(error);
        if (frame_.models_changed()) models_.reset();  // asked for again
        if (!body_) return;
        for (const RigidBody& b : frame_.rigid_bodies) {
            if (b.id != *body_ || !b.tracking_valid) continue;
            Sample s = room_pose_sample(b.position, b.orientation, 1.0f, o_.room);
            s.device_time = static_cast<Nanoseconds>(frame_.timestamp * 1e9);
            sink.emit(0, s);
        }
    }

    // Counted, and said once per tenfold, so a misconfigured sender does not flood the log.
    void bad(const std::string& error) {
        if (++bad_ == next_report_) {
            log_warn("natnet", "{}: {} packet(s) that are not NatNet as read here; the latest: {}", id_, bad_, error);
            next_report_ *= 10;
        }
    }

    std::string id_;
    Options o_;
    int command_ = -1, data_ = -1;
    sockaddr_in server_{};
    std::optional<ServerInfo> info_;
    std::optional<ModelDefinitions> models_;
    std::optional<std::int32_t> body_;
    Clock::time_point last_connect_, last_models_, last_keep_alive_;
    std::uint8_t buffer_[65536];
    Frame frame_;
    std::uint64_t bad_ = 0, next_report_ = 1;
};

}  // namespace

std::unique_ptr<Device> make_tracker(const std::string& id, const Options& options) { return std::make_unique<NatNetTracker>(id, options); }

}  // namespace cave::natnet
