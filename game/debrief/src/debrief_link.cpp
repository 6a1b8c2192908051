#include "cave/debrief/debrief_link.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cave::debrief {

namespace {

constexpr std::size_t header_bytes = sizeof(std::uint32_t) + sizeof(std::uint64_t);

void write_all(int fd, const char* data, std::size_t size) {
    while (size > 0) {
        // send() where it can (a socket): a vanished reader is an error, not SIGPIPE.
        ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
        if (n < 0 && errno == ENOTSOCK) n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw LinkError(std::string("the debrief's link is closed (") + std::strerror(errno) + ")");
        data += n;
        size -= static_cast<std::size_t>(n);
    }
}

// Reads `size` bytes; false for an end of stream before the first of them.
bool read_all(int fd, char* data, std::size_t size, std::optional<int> timeout_ms) {
    std::size_t got = 0;
    while (got < size) {
        if (timeout_ms) {
            pollfd p{fd, POLLIN, 0};
            const int r = ::poll(&p, 1, *timeout_ms);
            if (r < 0 && errno == EINTR) continue;
            if (r == 0) throw LinkError("the debrief's replay did not answer within " + std::to_string(*timeout_ms / 1000) + " s");
        }
        const ssize_t n = ::read(fd, data + got, size - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw LinkError(std::string("the debrief's link failed (") + std::strerror(errno) + ")");
        if (n == 0) {
            if (got == 0) return false;
            throw LinkError("the debrief's link ended within a message");
        }
        got += static_cast<std::size_t>(n);
    }
    return true;
}

}  // namespace

std::string encode_message(MessageKind kind, std::string_view bytes) {
    std::string out(header_bytes, '\0');
    const auto k = static_cast<std::uint32_t>(kind);
    const std::uint64_t size = bytes.size();
    std::memcpy(out.data(), &k, sizeof k);
    std::memcpy(out.data() + sizeof k, &size, sizeof size);
    out.append(bytes);
    return out;
}

std::optional<Message> decode_message(std::string_view bytes) {
    if (bytes.size() < header_bytes) return std::nullopt;
    std::uint32_t k = 0;
    std::uint64_t size = 0;
    std::memcpy(&k, bytes.data(), sizeof k);
    std::memcpy(&size, bytes.data() + sizeof k, sizeof size);
    if (size != bytes.size() - header_bytes || k < 1 || k > last_message_kind) return std::nullopt;
    return Message{static_cast<MessageKind>(k), std::string(bytes.substr(header_bytes))};
}

void write_message(int fd, MessageKind kind, std::string_view bytes) { write_bytes(fd, encode_message(kind, bytes)); }

void write_bytes(int fd, std::string_view bytes) { write_all(fd, bytes.data(), bytes.size()); }

std::optional<Message> read_message(int fd, std::optional<int> timeout_ms) {
    char header[header_bytes];
    if (!read_all(fd, header, header_bytes, timeout_ms)) return std::nullopt;
    std::uint32_t k = 0;
    std::uint64_t size = 0;
    std::memcpy(&k, header, sizeof k);
    std::memcpy(&size, header + sizeof k, sizeof size);
    if (k < 1 || k > last_message_kind) throw LinkError("the debrief's link carried an unknown message (kind " + std::to_string(k) + ")");
    if (size > max_message_bytes) throw LinkError("the debrief's link carried a message of " + std::to_string(size) + " bytes, more than it takes");
    Message m{static_cast<MessageKind>(k), std::string(size, '\0')};
    if (size > 0 && !read_all(fd, m.bytes.data(), size, timeout_ms)) throw LinkError("the debrief's link ended within a message");
    return m;
}

std::string encode_frame_request(std::uint64_t frame) { return std::string(reinterpret_cast<const char*>(&frame), sizeof frame); }

std::uint64_t decode_frame_number(const Message& m) {
    if (m.bytes.size() != sizeof(std::uint64_t)) throw LinkError("a debrief request without its frame number");
    std::uint64_t frame = 0;
    std::memcpy(&frame, m.bytes.data(), sizeof frame);
    return frame;
}

}  // namespace cave::debrief
