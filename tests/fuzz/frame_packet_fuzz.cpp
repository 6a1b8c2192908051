// libFuzzer: the render cluster's frame packets (tools/fuzz). The first byte picks what the
// rest is: even, a packet's body, which the target wraps in a prefix and zstd as the
// encoder does (so mutations reach the sections' parser, past the compression); odd, a
// whole packet as it came off the wire. The decoder must read it or throw PacketError --
// into a node's scene as a node loads it (the codec tests' scene).
#include <zstd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "cave/cluster/frame_packet.hpp"

namespace {
// The scene of the codec's tests (frame_packet_test.cpp), whose packets are the seeds: a
// material, a static mesh and a dynamic one.
cave::AssetStore& node_assets() {
    static cave::AssetStore assets = [] {
        cave::AssetStore a;
        const cave::MaterialHandle material = a.add(cave::Material{});
        cave::Mesh box;
        cave::MeshPrimitive p;
        p.positions = {cave::vec3(0), cave::vec3(1, 0, 0), cave::vec3(0, 1, 0)};
        p.normals.assign(3, cave::vec3(0, 0, 1));
        p.material = material;
        box.primitives.push_back(p);
        a.add(box);
        cave::Mesh cloth = box;
        cloth.dynamic = true;
        cloth.primitives[0].indices = {0, 1, 2};
        a.add(std::move(cloth));
        return a;
    }();
    return assets;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    std::vector<std::byte> packet;
    if (data[0] % 2 == 0) {
        const std::uint32_t magic = 0x46564143u, version = 3;
        const std::uint64_t body = size - 1;
        packet.resize(16 + ZSTD_compressBound(body));
        std::memcpy(packet.data(), &magic, 4);
        std::memcpy(packet.data() + 4, &version, 4);
        std::memcpy(packet.data() + 8, &body, 8);
        const std::size_t z = ZSTD_compress(packet.data() + 16, packet.size() - 16, data + 1, body, 1);
        if (ZSTD_isError(z)) return 0;
        packet.resize(16 + z);
    } else {
        packet.assign(reinterpret_cast<const std::byte*>(data + 1), reinterpret_cast<const std::byte*>(data + size));
    }
    cave::FramePacketDecoder decoder;
    cave::DrawList draws;
    try {
        (void)decoder.decode(packet, draws, node_assets());
    } catch (const cave::PacketError&) {}
    return 0;
}
