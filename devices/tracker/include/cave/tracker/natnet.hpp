#pragma once
// OptiTrack Motive's NatNet stream, read by our own code from the protocol as NaturalPoint's
// SDK sample (PacketClient.cpp) lays it out. Every packet is a little-endian uint16 message
// id and uint16 payload size, then the payload, packed. A client sends NAT_CONNECT to
// Motive's command port (1510) and gets NAT_SERVERINFO back -- the application, its NatNet
// version (which decides the frames' layout), and from NatNet 3.0 on the data port and
// multicast group; NAT_REQUEST_MODELDEF gets the rigid bodies' names. Frames of data
// (NAT_FRAMEOFDATA) come to the multicast group's data port (1511), or in unicast to the
// client's command socket, which then sends NAT_KEEPALIVE now and then. A frame lists, in
// order: marker sets, loose markers, rigid bodies (id, position m, quaternion x y z w, mean
// error, params: bit 0 tracking valid), skeletons, assets (4.1+), labelled markers, force
// plates, devices, then timecode, timestamp (s), three camera clocks, params and an end
// marker. NatNet 4.1 and later put each section's size in bytes after its count. NatNet
// 3.0 to 4.x are read; 2.x (Motive before 2.0) is refused with a clear error.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/hal/device.hpp"
#include "cave/tracker/room_frame.hpp"

namespace cave::natnet {

inline constexpr std::uint16_t default_command_port = 1510, default_data_port = 1511;
inline constexpr const char* default_multicast_group = "239.255.42.99";

enum class MessageId : std::uint16_t {
    connect = 0,
    server_info = 1,
    request = 2,
    response = 3,
    request_model_def = 4,
    model_def = 5,
    request_frame = 6,
    frame_of_data = 7,
    message_string = 8,
    disconnect = 9,
    keep_alive = 10,
    unrecognized_request = 100,
};

struct Version {
    std::uint8_t major = 0, minor = 0;
    bool at_least(int ma, int mi) const { return major > ma || (major == ma && minor >= mi); }
};

struct Packet {
    std::uint16_t id = 0;
    std::span<const std::uint8_t> payload;
};
// The header of a datagram; bytes after the payload the header counts are ignored.
bool split_packet(std::span<const std::uint8_t> datagram, Packet& packet, std::string& error);

struct ServerInfo {
    std::string application;  // "Motive"
    std::uint8_t application_version[4]{};
    std::uint8_t natnet_version[4]{};
    // NatNet 3.0 and later:
    bool has_connection_info = false;
    std::uint64_t clock_frequency = 0;  // of the camera timestamps, ticks per second
    std::uint16_t data_port = 0;
    bool multicast = false;
    std::uint8_t multicast_group[4]{};
    Version version() const { return {natnet_version[0], natnet_version[1]}; }
};
bool parse_server_info(std::span<const std::uint8_t> payload, ServerInfo& info, std::string& error);

struct RigidBody {
    std::int32_t id = 0;
    vec3 position{0.0f};  // m, Motive's frame
    quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
    float mean_error = 0.0f;  // m, the markers' mean residual
    bool tracking_valid = false;
};

struct Frame {
    std::int32_t number = 0;
    std::vector<RigidBody> rigid_bodies;  // the top-level ones (not a skeleton's bones)
    std::size_t marker_sets = 0, labeled_markers = 0, skeletons = 0;
    double timestamp = 0.0;  // s since Motive started
    std::uint64_t mid_exposure = 0, data_received = 0, transmit = 0;  // camera clock ticks (3.0+)
    std::uint16_t params = 0;  // bit 0 recording, bit 1 the tracked models changed
    bool models_changed() const { return (params & 2) != 0; }
};
bool parse_frame(std::span<const std::uint8_t> payload, Version version, Frame& frame, std::string& error);

struct RigidBodyDescription {
    std::string name;
    std::int32_t id = 0, parent = -1;
    vec3 offset{0.0f};
};
struct ModelDefinitions {
    std::vector<RigidBodyDescription> rigid_bodies;
    std::size_t datasets = 0;
    // Before NatNet 4.1 a dataset carries no size: one of a kind this reader does not lay out
    // (force plates, devices, cameras) ends the reading there, with what came before kept.
    bool complete = true;
};
bool parse_model_definitions(std::span<const std::uint8_t> payload, Version version, ModelDefinitions& models, std::string& error);

// The request packets a client sends (header and payload).
std::vector<std::uint8_t> connect_request();  // as the SDK 4 sample: any stream version, the newest
std::vector<std::uint8_t> empty_request(MessageId id);  // request_model_def, keep_alive, ...

struct Options {
    std::string server = "127.0.0.1";  // Motive's machine
    std::uint16_t command_port = default_command_port;
    // The multicast group to join on data_port, or empty for unicast (frames to the command socket).
    std::string multicast = default_multicast_group;
    std::uint16_t data_port = default_data_port;
    std::string local_interface = "0.0.0.0";  // the address of the network Motive streams to (multicast)
    std::optional<std::int32_t> body_id;  // the rigid body by id (Motive's "Streaming ID") ...
    std::string body_name;  // ... or by name
    RoomFrame room;  // Motive streams y up, metres
};

// content/devices/natnet.json: {"server": "ADDRESS", "command_port": 1510, "data_port": 1511,
// "multicast": "239.255.42.99" | null, "local_interface": "ADDRESS", "body": ID | "NAME",
// "up": "y" | "z", "offset": [x, y, z]}. Every field optional (body: 1); ConfigErrors name the
// file and field.
Options load_config(const std::filesystem::path& path);

// `id`.pose: the body's pose in the CAVE frame (confidence 1) in every frame that tracks it.
// Packets that do not parse are counted and said once per tenfold in the log, never a crash.
std::unique_ptr<Device> make_tracker(const std::string& id, const Options& options);

}  // namespace cave::natnet
