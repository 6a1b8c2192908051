// libFuzzer: arbitrary bytes as a NatNet datagram (tools/fuzz). The first byte picks the
// stream version the bytes are read as (3.0, 3.1, 4.0, 4.1, 4.2); every packet is tried as a
// server info, a frame of data and model definitions, and the poses it holds are converted.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "cave/tracker/natnet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    static constexpr cave::natnet::Version versions[] = {{3, 0}, {3, 1}, {4, 0}, {4, 1}, {4, 2}};
    const cave::natnet::Version version = versions[data[0] % 5];
    cave::natnet::Packet packet;
    std::string error;
    if (!cave::natnet::split_packet(std::span(data + 1, size - 1), packet, error)) return 0;
    cave::natnet::ServerInfo info;
    (void)cave::natnet::parse_server_info(packet.payload, info, error);
    cave::natnet::ModelDefinitions models;
    (void)cave::natnet::parse_model_definitions(packet.payload, version, models, error);
    cave::natnet::Frame frame;
    if (cave::natnet::parse_frame(packet.payload, version, frame, error))
        for (const cave::natnet::RigidBody& b : frame.rigid_bodies) (void)cave::room_pose_sample(b.position, b.orientation, 1.0f, {});
    return 0;
}
