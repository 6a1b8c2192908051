#pragma once
// The frame packet: what the master sends every render node once per presented frame --
// the frame number, the simulation time, the head pose and the rig's place in the world,
// and the render state (the frame's draw list and the vertices of the dynamic meshes that
// changed). Render nodes hold the static scene (meshes, materials, textures) themselves,
// loaded from the same content.
//
// Lossless on purpose: every wall must show the pixels one machine would, bit for bit, so
// nothing is quantised. It is compact anyway: each section (instances, batches, lines,
// particles, lights, one per dynamic mesh) is XORed with the same section of the previous
// packet -- what did not move becomes zeros -- and the whole body is zstd-compressed.
// A key packet (the first, and the first after a resume) XORs with nothing.
//
//   packet  = "CAVF" u32 version, u64 body size, zstd(body)
//   body    = header, then sections: u32 key, u32 size, size bytes (XOR previous)
//
// Pure data and zstd: no MPI here, so the codec is tested without a job.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "cave/display/rig.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

struct FrameHeader {
    std::uint64_t frame = 0;  // the presented frame's number (its images are frame_NNNNN.png)
    double simulation_time = 0;  // seconds
    HeadPose head;  // in the rig frame
    bool head_tracked = false;  // the views follow `head` (else the display's fixed head)
    mat4 rig_to_world{1.0f};  // navigation: where the rig is in the world
    bool end = false;  // the session is over: nodes leave their loop
    bool key = false;  // XORed with nothing: decodable without the packets before it
};

struct PacketStats {
    std::size_t body_bytes = 0;  // before compression
    std::size_t packet_bytes = 0;  // on the wire
    std::size_t dynamic_meshes = 0;  // meshes whose vertices were sent
};

class PacketError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class FramePacketEncoder {
public:
    explicit FramePacketEncoder(int zstd_level = 1);
    ~FramePacketEncoder();
    FramePacketEncoder(const FramePacketEncoder&) = delete;
    FramePacketEncoder& operator=(const FramePacketEncoder&) = delete;

    // The packet for this frame; the bytes stay valid until the next call. Dynamic meshes
    // are sent when their version has moved on since the last packet (all of them in a key
    // packet).
    std::span<const std::byte> encode(FrameHeader header, const DrawList& draws, const AssetStore& assets);
    // The next packet is a key packet (a node that starts over knows nothing).
    void reset();
    const PacketStats& last() const { return stats_; }

private:
    void section(std::uint32_t key, const void* data, std::size_t bytes);
    template <class T>
    void section(std::uint32_t key, const std::vector<T>& v) {
        section(key, v.data(), v.size() * sizeof(T));
    }

    int level_;
    void* cctx_ = nullptr;  // ZSTD_CCtx, reused
    bool key_next_ = true;
    std::vector<std::byte> body_, packet_, scratch_;
    std::unordered_map<std::uint32_t, std::vector<std::byte>> previous_;  // section key -> last bytes sent
    std::unordered_map<std::uint32_t, std::uint64_t> sent_version_;  // dynamic mesh -> version sent
    PacketStats stats_;
};

class FramePacketDecoder {
public:
    FramePacketDecoder();
    ~FramePacketDecoder();
    FramePacketDecoder(const FramePacketDecoder&) = delete;
    FramePacketDecoder& operator=(const FramePacketDecoder&) = delete;

    // Decodes a packet into `draws` (replaced) and writes the dynamic meshes' vertices into
    // `assets` (AssetStore::edit, so the renderer re-uploads them). Throws PacketError for a
    // packet that is damaged, of another version, refers to a mesh `assets` does not hold as
    // dynamic, or is a delta with no key packet before it.
    FrameHeader decode(std::span<const std::byte> packet, DrawList& draws, AssetStore& assets);

private:
    void* dctx_ = nullptr;  // ZSTD_DCtx, reused
    bool have_key_ = false;
    std::vector<std::byte> body_;
    std::unordered_map<std::uint32_t, std::vector<std::byte>> previous_;
};

}  // namespace cave
