// The frame packet codec: what a render node decodes is exactly what the master drew, the
// delta makes an unchanged frame small, and damaged or foreign packets are errors, never a
// crash or a silently wrong frame.
#include <gtest/gtest.h>

#include <zstd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "cave/cluster/frame_packet.hpp"

namespace cave {
namespace {

// A scene's assets as both sides load them: a static box and a dynamic cloth.
AssetStore make_assets() {
    AssetStore assets;
    Material m;
    m.name = "paint";
    const MaterialHandle material = assets.add(m);
    Mesh box;
    box.name = "box";
    MeshPrimitive p;
    p.positions = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0)};
    p.normals = {vec3(0, 0, 1), vec3(0, 0, 1), vec3(0, 0, 1)};
    p.material = material;
    box.primitives.push_back(p);
    assets.add(box);
    Mesh cloth = box;
    cloth.name = "cloth";
    cloth.dynamic = true;
    cloth.primitives[0].indices = {0, 1, 2};
    assets.add(cloth);
    return assets;
}

DrawList make_draws(float t) {
    DrawList d;
    for (int i = 0; i < 50; ++i) {
        InstanceData inst;
        inst.model = glm::translate(mat4(1.0f), vec3(static_cast<float>(i), 0, i == 7 ? t : 0.0f));
        inst.color = vec4(0.1f * static_cast<float>(i % 10), 0.5f, 1, 1);
        d.instances.push_back(inst);
    }
    DrawBatch b;
    b.mesh.index = 0;
    b.material.index = 0;
    b.instance_count = 50;
    d.batches.push_back(b);
    DrawBatch blended = b;
    blended.mesh.index = 1;
    blended.material = MaterialHandle{};
    blended.first_instance = 10;
    blended.instance_count = 5;
    blended.blended = true;
    d.batches.push_back(blended);
    d.lines.push_back({vec3(0), vec4(1)});
    d.lines.push_back({vec3(t, 1, 0), vec4(1, 0, 0, 1)});
    d.overlay_lines.push_back({vec3(2), vec4(0, 1, 0, 1)});
    for (int i = 0; i < static_cast<int>(t * 10); ++i) d.particles[0].push_back({vec4(static_cast<float>(i), t, 0, 0.1f), vec4(1, 0.5f, 0, 0.5f)});
    d.particles[1].push_back({vec4(1, 2, 3, 4), vec4(1)});
    d.lights.directional_direction.push_back(vec4(0, 1, 0, 0));
    d.lights.directional_color.push_back(vec3(1));
    d.lights.point_position.push_back(vec4(1, 2, 3, 10));
    d.lights.point_color.push_back(vec3(2, 1, 0));
    d.smoke.push_back({vec4(0, 1.5f, 0, 3.0f), vec4(5, 2.6f, 4, t)});
    d.triangles = 1234;
    d.bounds.add(vec3(-1));
    d.bounds.add(vec3(t));
    return d;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expect_same(const DrawList& a, const DrawList& b) {
    EXPECT_TRUE(same_bytes(a.instances, b.instances));
    ASSERT_EQ(a.batches.size(), b.batches.size());
    for (std::size_t i = 0; i < a.batches.size(); ++i) {
        EXPECT_EQ(a.batches[i].mesh, b.batches[i].mesh);
        EXPECT_EQ(a.batches[i].primitive, b.batches[i].primitive);
        EXPECT_EQ(a.batches[i].material, b.batches[i].material);
        EXPECT_EQ(a.batches[i].first_instance, b.batches[i].first_instance);
        EXPECT_EQ(a.batches[i].instance_count, b.batches[i].instance_count);
        EXPECT_EQ(a.batches[i].blended, b.batches[i].blended);
        EXPECT_EQ(a.batches[i].skinned, b.batches[i].skinned);
        EXPECT_EQ(a.batches[i].external, b.batches[i].external);
    }
    EXPECT_TRUE(same_bytes(a.joint_matrices, b.joint_matrices));
    EXPECT_TRUE(same_bytes(a.lines, b.lines));
    EXPECT_TRUE(same_bytes(a.overlay_lines, b.overlay_lines));
    EXPECT_TRUE(same_bytes(a.particles[0], b.particles[0]));
    EXPECT_TRUE(same_bytes(a.particles[1], b.particles[1]));
    EXPECT_TRUE(same_bytes(a.lights.directional_direction, b.lights.directional_direction));
    EXPECT_TRUE(same_bytes(a.lights.directional_color, b.lights.directional_color));
    EXPECT_TRUE(same_bytes(a.lights.point_position, b.lights.point_position));
    EXPECT_TRUE(same_bytes(a.lights.point_color, b.lights.point_color));
    EXPECT_TRUE(same_bytes(a.smoke, b.smoke));
    EXPECT_EQ(a.particle_flipbook[0], b.particle_flipbook[0]);
    EXPECT_EQ(a.particle_flipbook[1], b.particle_flipbook[1]);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.bounds.min, b.bounds.min);
    EXPECT_EQ(a.bounds.max, b.bounds.max);
}

TEST(FramePacket, TheFuzzersSeedsAreTheEncodersPackets) {
    // tests/fuzz/corpus/frame_packet/: a key packet and a delta after it, each as a body
    // (mode byte 0: the fuzz target compresses it) and as the packet itself (mode byte 1),
    // written by the encoder when CAVE_WRITE_FUZZ_SEEDS names the folder; here, at least,
    // the seeds as the encoder writes them now decode.
    AssetStore master = make_assets(), node = make_assets();
    FramePacketEncoder encoder;
    FramePacketDecoder decoder;
    const char* dir = std::getenv("CAVE_WRITE_FUZZ_SEEDS");
    for (int k = 0; k < 2; ++k) {
        DrawList draws = make_draws(0.5f + static_cast<float>(k));
        draws.particle_flipbook[1] = TextureHandle{};
        FrameHeader h;
        h.frame = static_cast<std::uint64_t>(k);
        const auto packet = encoder.encode(h, draws, master);
        std::uint64_t body_size = 0;
        std::memcpy(&body_size, packet.data() + 8, 8);
        std::vector<std::byte> body(body_size);
        ASSERT_EQ(ZSTD_decompress(body.data(), body.size(), packet.data() + 16, packet.size() - 16), body_size);
        DrawList decoded;
        EXPECT_NO_THROW((void)decoder.decode(packet, decoded, node));
        if (!dir) continue;
        const std::string name = k == 0 ? "key" : "delta";
        std::ofstream(std::filesystem::path(dir) / (name + "-body"), std::ios::binary)
            .put('\0')
            .write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
        std::ofstream(std::filesystem::path(dir) / (name + "-packet"), std::ios::binary)
            .put('\1')
            .write(reinterpret_cast<const char*>(packet.data()), static_cast<std::streamsize>(packet.size()));
    }
}

TEST(FramePacket, NodesDecodeExactlyWhatTheMasterDrewFrameAfterFrame) {
    AssetStore master = make_assets(), node = make_assets();
    FramePacketEncoder encoder;
    FramePacketDecoder decoder;
    DrawList decoded;
    for (int frame = 0; frame < 6; ++frame) {
        const float t = 0.5f * static_cast<float>(frame);
        // The cloth moves on even frames only: odd frames send no vertices.
        if (frame % 2 == 0) master.edit(MeshHandle{1}).primitives[0].positions[2] = vec3(t, 1, 0);
        FrameHeader h;
        h.frame = static_cast<std::uint64_t>(frame);
        h.simulation_time = t;
        h.head.position = vec3(0.1f, 1.6f, t);
        h.head_tracked = frame > 2;
        h.rig_to_world = glm::translate(mat4(1.0f), vec3(t, 0, -t));
        const DrawList draws = make_draws(t);
        const auto packet = encoder.encode(h, draws, master);
        EXPECT_EQ(encoder.last().dynamic_meshes, frame % 2 == 0 ? 1u : 0u) << frame;
        const std::vector<std::byte> wire(packet.begin(), packet.end());
        const FrameHeader got = decoder.decode(wire, decoded, node);
        EXPECT_EQ(got.frame, h.frame);
        EXPECT_EQ(got.simulation_time, h.simulation_time);
        EXPECT_EQ(got.head.position, h.head.position);
        EXPECT_EQ(got.head.orientation, h.head.orientation);
        EXPECT_EQ(got.head_tracked, h.head_tracked);
        EXPECT_EQ(got.rig_to_world, h.rig_to_world);
        EXPECT_EQ(got.key, frame == 0);
        EXPECT_FALSE(got.end);
        expect_same(draws, decoded);
        EXPECT_EQ(node.get(MeshHandle{1}).primitives[0].positions, master.get(MeshHandle{1}).primitives[0].positions) << frame;
    }
}

TEST(FramePacket, AnUnchangedFrameCostsAFractionOfTheKeyPacket) {
    AssetStore assets = make_assets();
    FramePacketEncoder encoder;
    const DrawList draws = make_draws(1.0f);
    const std::size_t key = encoder.encode(FrameHeader{}, draws, assets).size();
    const std::size_t body = encoder.last().body_bytes;
    const std::size_t same = encoder.encode(FrameHeader{}, draws, assets).size();
    EXPECT_GT(body, 50 * sizeof(InstanceData));
    EXPECT_LT(same, key / 3) << "key " << key << " B, unchanged " << same << " B";
    encoder.reset();
    EXPECT_EQ(encoder.encode(FrameHeader{}, draws, assets).size(), key);  // a key packet again, mesh included
}

TEST(FramePacket, ANodeThatMissedTheKeyPacketSaysSo) {
    AssetStore master = make_assets(), node = make_assets();
    FramePacketEncoder encoder;
    DrawList draws = make_draws(1.0f), out;
    encoder.encode(FrameHeader{}, draws, master);
    const auto delta = encoder.encode(FrameHeader{}, draws, master);
    FramePacketDecoder late;
    try {
        late.decode(std::vector<std::byte>(delta.begin(), delta.end()), out, node);
        FAIL() << "decoded a delta without its key";
    } catch (const PacketError& e) {
        EXPECT_NE(std::string(e.what()).find("no key packet"), std::string::npos) << e.what();
    }
}

TEST(FramePacket, DamagedPacketsAreErrorsNeverCrashes) {
    AssetStore master = make_assets();
    FramePacketEncoder encoder;
    const auto p = encoder.encode(FrameHeader{}, make_draws(2.0f), master);
    const std::vector<std::byte> good(p.begin(), p.end());
    DrawList reference;
    {
        AssetStore node = make_assets();
        FramePacketDecoder d;
        d.decode(good, reference, node);
    }
    // What a damaged packet may do: be an error, or -- where the flip hit bits the
    // compressed stream does not use -- decode to exactly the frame; never a wrong frame.
    auto unharmed = [&](const DrawList& out) {
        return same_bytes(out.instances, reference.instances) && out.batches.size() == reference.batches.size() &&
               same_bytes(out.lines, reference.lines) && same_bytes(out.overlay_lines, reference.overlay_lines) &&
               same_bytes(out.particles[0], reference.particles[0]) && same_bytes(out.particles[1], reference.particles[1]) &&
               same_bytes(out.lights.point_position, reference.lights.point_position) && same_bytes(out.smoke, reference.smoke) &&
               out.triangles == reference.triangles;
    };
    int errors = 0, tries = 0;
    // Truncations, and a flipped byte at many places (the body has a checksum).
    for (std::size_t n = 0; n < good.size(); n += 7) {
        AssetStore node = make_assets();
        FramePacketDecoder d;
        DrawList out;
        ++tries;
        try {
            d.decode(std::span<const std::byte>(good.data(), n), out, node);
        } catch (const PacketError&) {
            ++errors;
        }
    }
    for (std::size_t at = 0; at < good.size(); at += 5) {
        std::vector<std::byte> bad = good;
        bad[at] ^= std::byte{0x5a};
        AssetStore node = make_assets();
        FramePacketDecoder d;
        DrawList out;
        ++tries;
        try {
            d.decode(bad, out, node);
            if (unharmed(out)) ++errors;  // nothing wrong reached the frame
        } catch (const PacketError&) {
            ++errors;
        }
    }
    EXPECT_EQ(errors, tries);
}

TEST(FramePacket, APacketForOtherContentIsRejectedByName) {
    AssetStore master = make_assets();
    AssetStore other;  // the node loaded a different scene: no meshes at all
    FramePacketEncoder encoder;
    const auto p = encoder.encode(FrameHeader{}, make_draws(1.0f), master);
    FramePacketDecoder d;
    DrawList out;
    try {
        d.decode(std::vector<std::byte>(p.begin(), p.end()), out, other);
        FAIL();
    } catch (const PacketError& e) {
        EXPECT_NE(std::string(e.what()).find("not the same content"), std::string::npos) << e.what();
    }
}

TEST(FramePacket, TheEndPacketEndsTheLoop) {
    AssetStore master = make_assets(), node = make_assets();
    FramePacketEncoder encoder;
    FramePacketDecoder decoder;
    FrameHeader end;
    end.end = true;
    DrawList out = make_draws(1.0f);
    const auto p = encoder.encode(end, DrawList{}, master);
    EXPECT_TRUE(decoder.decode(std::vector<std::byte>(p.begin(), p.end()), out, node).end);
    EXPECT_TRUE(out.instances.empty());
}

}  // namespace
}  // namespace cave
