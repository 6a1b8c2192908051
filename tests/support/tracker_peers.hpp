#pragma once
// Helpers for the tracker tests: bytes written out field by field in either byte order (the
// tests' own, independent of any encoder of the trackers), a sink that keeps what a device
// emits, and the far ends of loopback UDP and TCP links that stand in for the trackers' servers.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/hal/device.hpp"

namespace cave::test {

// Bytes in little (NatNet) or big (VRPN) endian order.
template <std::endian Order>
struct ByteWriter {
    std::vector<std::uint8_t> bytes;

    ByteWriter& u8(std::uint8_t v) {
        bytes.push_back(v);
        return *this;
    }
    ByteWriter& u16(std::uint16_t v) { return put(v, 2); }
    ByteWriter& u32(std::uint32_t v) { return put(v, 4); }
    ByteWriter& u64(std::uint64_t v) { return put(v, 8); }
    ByteWriter& i16(std::int16_t v) { return put(static_cast<std::uint16_t>(v), 2); }
    ByteWriter& i32(std::int32_t v) { return put(static_cast<std::uint32_t>(v), 4); }
    ByteWriter& f32(float v) { return put(std::bit_cast<std::uint32_t>(v), 4); }
    ByteWriter& f64(double v) { return put(std::bit_cast<std::uint64_t>(v), 8); }
    ByteWriter& str(const std::string& s) {  // with its NUL
        bytes.insert(bytes.end(), s.begin(), s.end());
        return u8(0);
    }
    ByteWriter& append(const std::vector<std::uint8_t>& more) {
        bytes.insert(bytes.end(), more.begin(), more.end());
        return *this;
    }
    ByteWriter& pad_to(std::size_t multiple) {
        while (bytes.size() % multiple) bytes.push_back(0);
        return *this;
    }

private:
    ByteWriter& put(std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i) {
            const int shift = Order == std::endian::little ? 8 * i : 8 * (n - 1 - i);
            bytes.push_back(static_cast<std::uint8_t>(v >> shift));
        }
        return *this;
    }
};
using LittleEndian = ByteWriter<std::endian::little>;
using BigEndian = ByteWriter<std::endian::big>;

class CollectSamples final : public SampleSink {
public:
    void emit(std::uint16_t, Sample& s) override { samples.push_back(s); }
    void emit_recorded(std::uint16_t, Sample& s) override { samples.push_back(s); }
    DepthFramePool& depth_pool() override { return pool_; }
    void count_dropped(std::uint64_t) override {}
    std::vector<Sample> samples;

private:
    DepthFramePool pool_{1, 1, 1};
};

inline sockaddr_in loopback(std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
}

inline std::uint16_t bound_port(int fd) {
    sockaddr_in a{};
    socklen_t n = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    return ntohs(a.sin_port);
}

// A UDP socket on a loopback port of the kernel's choosing: it answers whoever last wrote to it.
class UdpPeer {
public:
    ~UdpPeer() {
        if (fd_ >= 0) ::close(fd_);
    }
    bool open() {
        fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
        const sockaddr_in at = loopback(0);
        return fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&at), sizeof at) == 0;
    }
    std::uint16_t port() const { return bound_port(fd_); }
    std::optional<std::vector<std::uint8_t>> receive() {
        std::vector<std::uint8_t> buffer(65536);
        socklen_t n = sizeof last_;
        const ssize_t got = ::recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&last_), &n);
        if (got < 0) return std::nullopt;
        buffer.resize(static_cast<std::size_t>(got));
        return buffer;
    }
    void reply(const std::vector<std::uint8_t>& datagram) const {
        (void)::sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&last_), sizeof last_);
    }
    void send_to(std::uint16_t port, const std::vector<std::uint8_t>& datagram) const {
        const sockaddr_in to = loopback(port);
        (void)::sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }

private:
    int fd_ = -1;
    sockaddr_in last_{};
};

// A TCP listener on a loopback port of the kernel's choosing, and the one connection it accepts.
class TcpPeer {
public:
    ~TcpPeer() {
        close_connection();
        if (listen_ >= 0) ::close(listen_);
    }
    bool listen() {
        listen_ = ::socket(AF_INET, SOCK_STREAM, 0);
        const int one = 1;
        ::setsockopt(listen_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        const sockaddr_in at = loopback(0);
        return listen_ >= 0 && ::bind(listen_, reinterpret_cast<const sockaddr*>(&at), sizeof at) == 0 && ::listen(listen_, 4) == 0;
    }
    std::uint16_t port() const { return bound_port(listen_); }
    bool accept(int timeout_ms = 2000) {
        pollfd p{listen_, POLLIN, 0};
        if (::poll(&p, 1, timeout_ms) <= 0) return false;
        conn_ = ::accept(listen_, nullptr, nullptr);
        return conn_ >= 0;
    }
    void send(const std::vector<std::uint8_t>& bytes) const { (void)::send(conn_, bytes.data(), bytes.size(), MSG_NOSIGNAL); }
    void send(const std::string& bytes) const { (void)::send(conn_, bytes.data(), bytes.size(), MSG_NOSIGNAL); }
    // Exactly n bytes, or what came before the timeout.
    std::vector<std::uint8_t> receive(std::size_t n, int timeout_ms = 2000) const {
        std::vector<std::uint8_t> out;
        while (out.size() < n) {
            pollfd p{conn_, POLLIN, 0};
            if (::poll(&p, 1, timeout_ms) <= 0) break;
            std::uint8_t buffer[4096];
            const ssize_t got = ::recv(conn_, buffer, std::min(sizeof buffer, n - out.size()), 0);
            if (got <= 0) break;
            out.insert(out.end(), buffer, buffer + got);
        }
        return out;
    }
    void close_connection() {
        if (conn_ >= 0) ::close(conn_);
        conn_ = -1;
    }

private:
    int listen_ = -1, conn_ = -1;
};

// A device's config file in a folder of its own, and what its loader says of a text.
class ConfigFile {
public:
    explicit ConfigFile(const std::string& name)
        : dir_(std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()))), file_(dir_ / name) {
        std::filesystem::create_directories(dir_);
    }
    ~ConfigFile() {
        std::error_code ignored;
        std::filesystem::remove_all(dir_, ignored);
    }
    const std::filesystem::path& write(const std::string& json) const {
        std::ofstream(file_) << json;
        return file_;
    }
    // The ConfigError `load` throws for `json` ("no error" when it loads).
    template <class Load>
    std::string error(const std::string& json, Load load) const {
        try {
            (void)load(write(json));
        } catch (const ConfigError& e) {
            return e.what();
        }
        return "no error";
    }

private:
    std::filesystem::path dir_, file_;
};

}  // namespace cave::test
