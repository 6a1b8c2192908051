#pragma once
// A VRPN tracker client, written from the protocol (vrpn_Connection.C, vrpn_Tracker.C of
// VRPN 07.xx; nothing in Debian provides VRPN). The client connects over TCP to the server's
// port (3883), both sides send a 24-byte cookie ("vrpn: ver. 07.38", two spaces, the
// logging digit, NULs), and then the server streams messages:
//   header: six big-endian 32-bit words -- length (24 + the payload, unpadded), time
//           (seconds, microseconds), sender id, type id, a sequence number
//   payload: padded to a multiple of 8 bytes
// The ids are the server's own: it names each one first, in a sender (-1) or type (-2)
// description (uint32 length with the NUL, then the name), so the client maps them by
// name. A tracker's pose is type "vrpn_Tracker Pos_Quat" from sender "Tracker0": 64 bytes,
// int32 sensor, int32 filler, position 3 doubles, quaternion 4 doubles (x, y, z, w), all
// big-endian. A direct TCP connection gets every message over TCP.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "cave/hal/device.hpp"
#include "cave/tracker/room_frame.hpp"

namespace cave::vrpn {

inline constexpr std::uint16_t default_port = 3883;
inline constexpr std::size_t cookie_size = 24, header_size = 24;
inline constexpr std::size_t max_message = 64000;  // vrpn_CONNECTION_TCP_BUFLEN: no message is longer

// The cookie this client sends (the current VRPN's version, no remote logging).
std::string client_cookie();
// Empty when `cookie` (cookie_size bytes) is a VRPN 07.xx peer's -- another minor version
// is fine, as VRPN itself allows -- else why not.
std::string check_cookie(std::span<const std::uint8_t> cookie);

// "Tracker0@host", "Tracker0@host:port", "Tracker0@tcp://host[:port]".
struct Address {
    std::string device;  // the tracker's name on the server
    std::string host;
    std::uint16_t port = default_port;
};
// False with `error` saying what is wrong.
bool parse_address(std::string_view text, Address& address, std::string& error);

struct Message {
    std::int64_t seconds = 0, microseconds = 0;  // the server's clock when it was sent
    std::int32_t sender = 0, type = 0;  // the server's ids (descriptions are negative types)
    std::span<const std::uint8_t> payload;  // unpadded
};

enum class FrameStatus { ok, need_more, malformed };
// The message at the front of `bytes`; `used` is its length with the padding.
FrameStatus next_message(std::span<const std::uint8_t> bytes, Message& message, std::size_t& used, std::string& error);

struct TrackerPose {
    std::int32_t sensor = 0;
    double position[3]{};
    double quaternion[4]{0, 0, 0, 1};  // x, y, z, w
};
// A "vrpn_Tracker Pos_Quat" payload (64 bytes).
bool parse_pos_quat(std::span<const std::uint8_t> payload, TrackerPose& pose, std::string& error);

// One connection's view of the server: the names behind its ids, and the position reports
// of one tracker's sensor among everything else it sends.
class TrackerStream {
public:
    TrackerStream(std::string device, std::int32_t sensor) : device_(std::move(device)), sensor_(sensor) {}
    // False with `error` when a message is malformed; `pose` set when it is the sensor's pose.
    bool handle(const Message& message, std::optional<TrackerPose>& pose, std::string& error);
    bool tracker_named() const { return tracker_id_.has_value(); }  // the server has described the device

private:
    std::string device_;
    std::int32_t sensor_;
    std::map<std::int32_t, std::string> types_;  // the server's type ids
    std::optional<std::int32_t> tracker_id_, pos_quat_id_;
    std::size_t names_ = 0;
};

struct Options {
    Address address{"Tracker0", "localhost", default_port};
    std::int32_t sensor = 0;
    RoomFrame room;  // VRPN sends the server's own room frame, in metres
};

// content/devices/vrpn.json: {"tracker": "Tracker0@host[:port]", "sensor": 0, "up": "y" | "z",
// "offset": [x, y, z]}. Every field optional; ConfigErrors name the file and field.
Options load_config(const std::filesystem::path& path);

// `id`.pose: the sensor's pose in the CAVE frame (confidence 1) for every position report.
// Connects over TCP; a server that is not there, not VRPN, or that drops the connection is
// `lost` with the reason, and the hub reconnects.
std::unique_ptr<Device> make_tracker(const std::string& id, const Options& options);

}  // namespace cave::vrpn
