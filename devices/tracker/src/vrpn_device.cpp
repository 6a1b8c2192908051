// The VRPN tracker device: a TCP connection to the server's port, the cookies exchanged,
// then the sensor's position reports out as pose samples (vrpn.hpp).
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/core/log.hpp"
#include "cave/tracker/vrpn.hpp"

namespace cave::vrpn {

Options load_config(const std::filesystem::path& path) {
    const JsonDocument doc = load_json_file(path);
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "tracker", "sensor", "up", "offset"});
    Options o;
    if (auto t = root.find("tracker")) {
        std::string error;
        if (!parse_address(t->as_string(), o.address, error)) t->fail_expected("a VRPN tracker, DEVICE@HOST[:PORT]: " + error);
    }
    if (auto s = root.find("sensor")) {
        const std::uint32_t sensor = s->as_uint32();
        if (sensor > 1000000) s->fail_expected("a sensor number");
        o.sensor = static_cast<std::int32_t>(sensor);
    }
    o.room = read_room_frame(root, o.room);
    return o;
}

namespace {

constexpr int connect_timeout_ms = 1000;

class VrpnTracker final : public Device {
public:
    VrpnTracker(std::string id, Options options) : id_(std::move(id)), o_(std::move(options)) {}
    ~VrpnTracker() override { disconnect(); }

    std::string id() const override { return id_; }
    std::vector<StreamInfo> streams() const override { return {{"pose", SampleKind::pose, 60.0, "m"}}; }

    bool connect(std::string& error) override {
        disconnect();
        const std::string where = o_.address.device + "@" + o_.address.host + ":" + std::to_string(o_.address.port);
        addrinfo hints{};
        hints.ai_family = AF_UNSPEC;
        hints.ai_socktype = SOCK_STREAM;
        addrinfo* found = nullptr;
        const std::string port = std::to_string(o_.address.port);
        if (const int e = ::getaddrinfo(o_.address.host.c_str(), port.c_str(), &hints, &found); e != 0) {
            error = "VRPN server " + where + ": " + ::gai_strerror(e);
            return false;
        }
        std::string why = "no address";
        for (addrinfo* a = found; a && fd_ < 0; a = a->ai_next) {
            fd_ = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
            if (fd_ < 0) continue;
            if (connect_within(a->ai_addr, a->ai_addrlen, why)) break;
            ::close(fd_);
            fd_ = -1;
        }
        ::freeaddrinfo(found);
        if (fd_ < 0) {
            error = "VRPN server " + where + ": " + why;
            return false;
        }
        const int one = 1;
        ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        const std::string cookie = client_cookie();
        if (::send(fd_, cookie.data(), cookie.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(cookie.size())) {
            error = "VRPN server " + where + ": sending the cookie: " + std::strerror(errno);
            disconnect();
            return false;
        }
        stream_.emplace(o_.address.device, o_.sensor);
        cookie_checked_ = false;
        return true;
    }

    ReadResult read(SampleSink& sink, Nanoseconds, Nanoseconds timeout) override {
        if (fd_ < 0 || !stream_) return {ReadStatus::lost, "not connected"};
        pollfd p{fd_, POLLIN, 0};
        const int ready = ::poll(&p, 1, static_cast<int>(timeout / 1'000'000));
        if (ready < 0 && errno != EINTR) return lost(std::string("waiting for the VRPN server: ") + std::strerror(errno));
        for (;;) {
            std::uint8_t chunk[16384];
            const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
            if (n == 0) return lost("the VRPN server closed the connection");
            if (n < 0) {
                if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) break;
                return lost(std::string("reading from the VRPN server: ") + std::strerror(errno));
            }
            buffer_.insert(buffer_.end(), chunk, chunk + n);
            if (std::string error; !consume(sink, error)) return lost(error);
        }
        return {};
    }

    void disconnect() override {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
        buffer_.clear();
        stream_.reset();
    }

private:
    bool connect_within(const sockaddr* addr, socklen_t size, std::string& why) {
        if (::connect(fd_, addr, size) == 0) return true;
        if (errno != EINPROGRESS) {
            why = std::strerror(errno);
            return false;
        }
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, connect_timeout_ms) <= 0) {
            why = "no answer within " + std::to_string(connect_timeout_ms) + " ms";
            return false;
        }
        int result = 0;
        socklen_t len = sizeof result;
        ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &result, &len);
        if (result != 0) why = std::strerror(result);
        return result == 0;
    }

    ReadResult lost(const std::string& why) {
        disconnect();
        return {ReadStatus::lost, why};
    }

    // Everything whole in the buffer: the server's cookie first, then its messages.
    bool consume(SampleSink& sink, std::string& error) {
        std::size_t at = 0;
        if (!cookie_checked_) {
            if (buffer_.size() < cookie_size) return true;
            if (std::string why = check_cookie(buffer_); !why.empty()) {
                error = o_.address.host + ":" + std::to_string(o_.address.port) + ": " + why;
                return false;
            }
            cookie_checked_ = true;
            at = cookie_size;
        }
        for (;;) {
            Message m;
            std::size_t used = 0;
            const FrameStatus status = next_message(std::span(buffer_).subspan(at), m, used, error);
            if (status == FrameStatus::need_more) break;
            if (status == FrameStatus::malformed) return false;
            std::optional<TrackerPose> pose;
            if (!stream_->handle(m, pose, error)) return false;
            if (pose) emit(sink, *pose, m);
            at += used;
        }
        buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(at));
        return true;
    }

    void emit(SampleSink& sink, const TrackerPose& pose, const Message& m) {
        const vec3 position(static_cast<float>(pose.position[0]), static_cast<float>(pose.position[1]), static_cast<float>(pose.position[2]));
        const quat q(static_cast<float>(pose.quaternion[3]), static_cast<float>(pose.quaternion[0]), static_cast<float>(pose.quaternion[1]),
                     static_cast<float>(pose.quaternion[2]));
        Sample s = room_pose_sample(position, q, 1.0f, o_.room);
        s.device_time = m.seconds * 1'000'000'000 + m.microseconds * 1'000;
        sink.emit(0, s);
    }

    std::string id_;
    Options o_;
    int fd_ = -1;
    bool cookie_checked_ = false;
    std::vector<std::uint8_t> buffer_;  // bytes not yet a whole message (at most one message long)
    std::optional<TrackerStream> stream_;
};

}  // namespace

std::unique_ptr<Device> make_tracker(const std::string& id, const Options& options) { return std::make_unique<VrpnTracker>(id, options); }

}  // namespace cave::vrpn
