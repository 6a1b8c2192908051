#pragma once
// The messages between `cave debrief`'s server and its replay process, and between that
// process and its snapshots: a kind, a length and the bytes, over a Unix socket or a pipe.
//
//   message = u32 kind, u64 size, size bytes (host byte order: both ends are this program)
//
// Blocking on purpose: each end waits for the one answer it asked for.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cave::debrief {

enum class MessageKind : std::uint32_t {
    ready = 1,  // the replay process has run the recording through: the debrief's info (JSON)
    failed = 2,  // what went wrong (text): the replay could not start, or one answer failed
    state_request = 3,  // u64 frame: the training state after that presentation frame
    frame_request = 4,  // u64 frame: that frame's whole output image
    state = 5,  // JSON text
    frame = 6,  // u32 width, u32 height, width * height RGBA pixels
    packet_request = 7,  // u64 frame: that frame as a render cluster's key frame packet
    packet = 8,  // the packet (cave/cluster/frame_packet.hpp)
};
inline constexpr std::uint32_t last_message_kind = 8;

struct Message {
    MessageKind kind = MessageKind::failed;
    std::string bytes;
};

class LinkError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The largest message either end takes (a frame of 8192 x 8192 RGBA, and then some): a
// damaged length must not become an allocation of exabytes.
inline constexpr std::uint64_t max_message_bytes = std::uint64_t{1} << 28;

// Writes the whole message; throws LinkError when the other end has gone.
void write_message(int fd, MessageKind kind, std::string_view bytes);
// Writes bytes as they are (an encoded message relayed whole); LinkError as above.
void write_bytes(int fd, std::string_view bytes);
// The next message; none at a clean end of the stream (the other end closed it between
// messages). Throws LinkError for an end within a message, a message too large, or -- with
// a timeout -- when none came in time.
std::optional<Message> read_message(int fd, std::optional<int> timeout_ms = std::nullopt);

// A message as bytes (what write_message sends) and back: a snapshot relays its replay's
// answer whole, or says it failed, without decoding it.
std::string encode_message(MessageKind kind, std::string_view bytes);
std::optional<Message> decode_message(std::string_view bytes);

std::string encode_frame_request(std::uint64_t frame);
std::uint64_t decode_frame_number(const Message& m);  // of a state or frame request; LinkError when malformed

}  // namespace cave::debrief
