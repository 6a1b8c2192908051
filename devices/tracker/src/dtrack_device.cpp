// The DTrack listener: a UDP socket on the port DTrack sends to, one datagram per tracking
// frame, the configured body's pose out as a sample.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "cave/core/config.hpp"
#include "cave/core/log.hpp"
#include "cave/tracker/dtrack.hpp"
#include "cave/tracker/room_frame.hpp"

namespace cave {

DTrackOptions load_dtrack_config(const std::filesystem::path& path) {
    const JsonDocument doc = load_json_file(path);
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "port", "body", "up", "offset"});
    DTrackOptions o;
    if (auto p = root.find("port")) {
        const std::uint32_t port = p->as_uint32();
        if (port == 0 || port > 65535) p->fail_expected("a UDP port, 1 to 65535");
        o.port = static_cast<std::uint16_t>(port);
    }
    if (auto b = root.find("body")) {
        const std::uint32_t body = b->as_uint32();
        if (body > 1000000) b->fail_expected("a body id");
        o.body = static_cast<int>(body);
    }
    const RoomFrame frame = read_room_frame(root, {true, o.offset_m});  // DTrack's default: z up
    o.z_up = frame.z_up;
    o.offset_m = frame.offset_m;
    return o;
}

Sample dtrack_pose_sample(const DTrackBody& body, const DTrackOptions& o) {
    return room_pose_sample(body.position_mm * 0.001f, body.rotation, body.quality, RoomFrame{o.z_up, o.offset_m});
}

namespace {

class DTrackTracker final : public Device {
public:
    DTrackTracker(std::string id, DTrackOptions options) : id_(std::move(id)), o_(options) {}
    ~DTrackTracker() override { disconnect(); }

    std::string id() const override { return id_; }
    std::vector<StreamInfo> streams() const override { return {{"pose", SampleKind::pose, 60.0, "m"}}; }

    bool connect(std::string& error) override {
        disconnect();
        fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
        if (fd_ < 0) return fail(error, "cannot open a UDP socket");
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_ANY);
        addr.sin_port = htons(o_.port);
        if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0)
            return fail(error, "cannot listen on UDP port " + std::to_string(o_.port) + " for DTrack");
        return true;
    }

    ReadResult read(SampleSink& sink, Nanoseconds, Nanoseconds timeout) override {
        if (fd_ < 0) return {ReadStatus::lost, "not connected"};
        pollfd p{fd_, POLLIN, 0};
        const int ready = ::poll(&p, 1, static_cast<int>(timeout / 1'000'000));
        if (ready < 0 && errno != EINTR) return {ReadStatus::lost, std::string("waiting for DTrack: ") + std::strerror(errno)};
        for (;;) {
            const ssize_t n = ::recv(fd_, buffer_, sizeof buffer_, 0);
            if (n < 0) {
                if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
                return {ReadStatus::lost, std::string("reading DTrack's datagrams: ") + std::strerror(errno)};
            }
            handle(sink, std::string_view(buffer_, static_cast<std::size_t>(n)));
        }
        return {};
    }

    void disconnect() override {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

private:
    bool fail(std::string& error, const std::string& what) {
        error = what + ": " + std::strerror(errno);
        disconnect();
        return false;
    }

    void handle(SampleSink& sink, std::string_view datagram) {
        std::string error;
        if (!parse_dtrack(datagram, frame_, error)) {
            // Counted, and said once per tenfold, so a misconfigured sender does not flood the log.
            if (++bad_ == next_report_) {
                log_warn("dtrack", "{}: {} datagram(s) that are not DTrack output; the latest: {}", id_, bad_, error);
                next_report_ *= 10;
            }
            return;
        }
        for (const DTrackBody& b : frame_.bodies) {
            if (b.id != o_.body) continue;
            Sample s = dtrack_pose_sample(b, o_);
            s.device_time = frame_.timestamp >= 0 ? static_cast<Nanoseconds>(frame_.timestamp * 1e9) : -1;
            sink.emit(0, s);
        }
    }

    std::string id_;
    DTrackOptions o_;
    int fd_ = -1;
    char buffer_[65536];
    DTrackFrame frame_;
    std::uint64_t bad_ = 0, next_report_ = 1;
};

}  // namespace

std::unique_ptr<Device> make_dtrack_tracker(const std::string& id, const DTrackOptions& options) {
    return std::make_unique<DTrackTracker>(id, options);
}

}  // namespace cave
