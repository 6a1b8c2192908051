#include "cave/cluster/frame_packet.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <type_traits>

namespace cave {

namespace {

constexpr std::uint32_t packet_magic = 0x46564143u;  // "CAVF" little-endian
constexpr std::uint32_t packet_version = 3;  // 2: smoke volumes; 3: particle flip-books
constexpr std::size_t packet_prefix = 16;  // magic, version, body size
constexpr std::uint64_t max_body_bytes = std::uint64_t{1} << 28;  // 256 MB: far past any frame's draw list

// Section keys. Dynamic meshes take the upper half: the flag plus the mesh's index.
enum : std::uint32_t {
    key_instances = 1,
    key_batches,
    key_joints,
    key_lines,
    key_overlay_lines,
    key_particles_alpha,
    key_particles_additive,
    key_light_directional_direction,
    key_light_directional_color,
    key_light_point_position,
    key_light_point_color,
    key_totals,
    key_smoke,
    key_particle_flipbooks,
};
constexpr std::uint32_t key_dynamic_mesh = 0x80000000u;

// What is copied as raw bytes must be plain floats and integers without padding, or the
// padding's garbage would defeat the XOR delta (and the digest tests).
static_assert(std::is_trivially_copyable_v<InstanceData> && sizeof(InstanceData) == 96);
static_assert(std::is_trivially_copyable_v<LineVertex> && sizeof(LineVertex) == 28);
static_assert(std::is_trivially_copyable_v<ParticleInstance> && sizeof(ParticleInstance) == 48);
static_assert(sizeof(mat4) == 64 && sizeof(vec3) == 12 && sizeof(vec4) == 16 && sizeof(quat) == 16 && sizeof(Aabb) == 24);

template <class T>
void put(std::vector<std::byte>& out, const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::byte*>(&v);
    out.insert(out.end(), p, p + sizeof(T));
}
void put_bytes(std::vector<std::byte>& out, const void* data, std::size_t bytes) {
    const auto* p = static_cast<const std::byte*>(data);
    out.insert(out.end(), p, p + bytes);
}

// Reads a body front to back; every read is bounds-checked.
class Reader {
public:
    Reader(std::span<const std::byte> bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
    template <class T>
    T get() {
        T v;
        std::memcpy(&v, take(sizeof(T)).data(), sizeof(T));
        return v;
    }
    std::span<const std::byte> take(std::size_t n) {
        if (n > bytes_.size() - at_)
            throw PacketError("frame packet: " + what_ + " is cut short (" + std::to_string(n) + " bytes wanted at " + std::to_string(at_) + " of " +
                              std::to_string(bytes_.size()) + ")");
        const auto s = bytes_.subspan(at_, n);
        at_ += n;
        return s;
    }
    bool done() const { return at_ == bytes_.size(); }

private:
    std::span<const std::byte> bytes_;
    std::size_t at_ = 0;
    std::string what_;
};

template <class T>
void read_array(std::span<const std::byte> raw, std::vector<T>& out, const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (raw.size() % sizeof(T) != 0)
        throw PacketError(std::string("frame packet: section ") + what + " has " + std::to_string(raw.size()) + " bytes, not a multiple of " +
                          std::to_string(sizeof(T)));
    out.resize(raw.size() / sizeof(T));
    if (!raw.empty()) std::memcpy(out.data(), raw.data(), raw.size());
}

void xor_into(std::span<std::byte> bytes, const std::vector<std::byte>& previous) {
    const std::size_t n = std::min(bytes.size(), previous.size());
    for (std::size_t i = 0; i < n; ++i) bytes[i] ^= previous[i];
}

// One primitive's changeable data: counts, then the arrays, then its bounds.
void put_primitive(std::vector<std::byte>& out, const MeshPrimitive& p) {
    put(out, static_cast<std::uint32_t>(p.positions.size()));
    put(out, static_cast<std::uint32_t>(p.normals.size()));
    put(out, static_cast<std::uint32_t>(p.uvs.size()));
    put(out, static_cast<std::uint32_t>(p.colors.size()));
    put(out, static_cast<std::uint32_t>(p.indices.size()));
    put_bytes(out, p.positions.data(), p.positions.size() * sizeof(vec3));
    put_bytes(out, p.normals.data(), p.normals.size() * sizeof(vec3));
    put_bytes(out, p.uvs.data(), p.uvs.size() * sizeof(vec2));
    put_bytes(out, p.colors.data(), p.colors.size() * sizeof(vec4));
    put_bytes(out, p.indices.data(), p.indices.size() * sizeof(std::uint32_t));
    put(out, p.bounds);
}

template <class T>
void read_same_size(Reader& in, std::vector<T>& v, std::uint32_t count, const std::string& what) {
    if (count != v.size())
        throw PacketError("frame packet: " + what + " has " + std::to_string(count) + " elements, the node's mesh " + std::to_string(v.size()) +
                          " (not the same content?)");
    const auto raw = in.take(v.size() * sizeof(T));
    if (!raw.empty()) std::memcpy(v.data(), raw.data(), raw.size());
}

void read_dynamic_mesh(std::span<const std::byte> raw, std::uint32_t index, AssetStore& assets) {
    const std::string what = "dynamic mesh " + std::to_string(index);
    if (index >= assets.mesh_count() || !assets.get(MeshHandle{index}).dynamic)
        throw PacketError("frame packet: " + what + " is not a dynamic mesh of this node's scene (not the same content?)");
    Mesh& mesh = assets.edit(MeshHandle{index});
    Reader in(raw, what);
    const auto primitives = in.get<std::uint32_t>();
    if (primitives != mesh.primitives.size())
        throw PacketError("frame packet: " + what + " has " + std::to_string(primitives) + " primitives, the node's mesh \"" + mesh.name + "\" " +
                          std::to_string(mesh.primitives.size()));
    for (MeshPrimitive& p : mesh.primitives) {
        std::uint32_t counts[5];
        for (auto& c : counts) c = in.get<std::uint32_t>();
        read_same_size(in, p.positions, counts[0], what + " positions");
        read_same_size(in, p.normals, counts[1], what + " normals");
        read_same_size(in, p.uvs, counts[2], what + " uvs");
        read_same_size(in, p.colors, counts[3], what + " colours");
        read_same_size(in, p.indices, counts[4], what + " indices");
        p.bounds = in.get<Aabb>();
    }
    mesh.bounds = in.get<Aabb>();
    if (!in.done()) throw PacketError("frame packet: " + what + " has bytes left over");
}

struct BatchRecord {  // DrawBatch without padding
    std::uint32_t mesh, primitive, material, first_instance, instance_count, flags;
};

}  // namespace

FramePacketEncoder::FramePacketEncoder(int zstd_level) : level_(zstd_level), cctx_(ZSTD_createCCtx()) {
    auto* c = static_cast<ZSTD_CCtx*>(cctx_);
    ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, level_);
    // A checksum of the body: a damaged packet is an error, never a silently wrong frame.
    ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
}
FramePacketEncoder::~FramePacketEncoder() { ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(cctx_)); }

void FramePacketEncoder::reset() {
    key_next_ = true;
    previous_.clear();
    sent_version_.clear();
}

void FramePacketEncoder::section(std::uint32_t key, const void* data, std::size_t bytes) {
    if (bytes > 0xFFFFFFFFu) throw PacketError("frame packet: section " + std::to_string(key) + " exceeds 4 GiB");
    put(body_, key);
    put(body_, static_cast<std::uint32_t>(bytes));
    const std::size_t at = body_.size();
    put_bytes(body_, data, bytes);
    std::vector<std::byte>& previous = previous_[key];
    xor_into(std::span<std::byte>(body_).subspan(at, bytes), previous);
    const auto* p = static_cast<const std::byte*>(data);
    previous.assign(p, p + bytes);
}

std::span<const std::byte> FramePacketEncoder::encode(FrameHeader header, const DrawList& draws, const AssetStore& assets) {
    header.key = key_next_;
    key_next_ = false;
    body_.clear();
    put(body_, header.frame);
    put(body_, header.simulation_time);
    put(body_, header.head.position);
    put(body_, header.head.orientation);
    put(body_, header.rig_to_world);
    put(body_, static_cast<std::uint8_t>((header.head_tracked ? 1 : 0) | (header.end ? 2 : 0) | (header.key ? 4 : 0)));

    section(key_instances, draws.instances);
    scratch_.clear();  // reused: the per-frame path allocates nothing once warm
    for (const DrawBatch& b : draws.batches)
        put(scratch_, BatchRecord{b.mesh.index, b.primitive, b.material.index, b.first_instance, b.instance_count,
                                  (b.blended ? 1u : 0u) | (b.skinned ? 2u : 0u) | (b.external ? 4u : 0u)});
    section(key_batches, scratch_.data(), scratch_.size());
    section(key_joints, draws.joint_matrices);
    section(key_lines, draws.lines);
    section(key_overlay_lines, draws.overlay_lines);
    section(key_particles_alpha, draws.particles[0]);
    section(key_particles_additive, draws.particles[1]);
    section(key_light_directional_direction, draws.lights.directional_direction);
    section(key_light_directional_color, draws.lights.directional_color);
    section(key_light_point_position, draws.lights.point_position);
    section(key_light_point_color, draws.lights.point_color);
    section(key_smoke, draws.smoke);
    const std::uint32_t flipbooks[2] = {draws.particle_flipbook[0].index, draws.particle_flipbook[1].index};
    section(key_particle_flipbooks, flipbooks, sizeof flipbooks);
    scratch_.clear();
    put(scratch_, draws.triangles);
    put(scratch_, draws.bounds);
    section(key_totals, scratch_.data(), scratch_.size());

    stats_.dynamic_meshes = 0;
    for (std::uint32_t m = 0; m < assets.mesh_count(); ++m) {
        const Mesh& mesh = assets.get(MeshHandle{m});
        if (!mesh.dynamic) continue;
        auto sent = sent_version_.find(m);
        if (sent != sent_version_.end() && sent->second == mesh.version) continue;
        sent_version_[m] = mesh.version;
        scratch_.clear();
        put(scratch_, static_cast<std::uint32_t>(mesh.primitives.size()));
        for (const MeshPrimitive& p : mesh.primitives) put_primitive(scratch_, p);
        put(scratch_, mesh.bounds);
        section(key_dynamic_mesh | m, scratch_.data(), scratch_.size());
        ++stats_.dynamic_meshes;
    }

    packet_.resize(packet_prefix + ZSTD_compressBound(body_.size()));
    const std::uint64_t body_size = body_.size();
    std::memcpy(packet_.data(), &packet_magic, 4);
    std::memcpy(packet_.data() + 4, &packet_version, 4);
    std::memcpy(packet_.data() + 8, &body_size, 8);
    const std::size_t z =
        ZSTD_compress2(static_cast<ZSTD_CCtx*>(cctx_), packet_.data() + packet_prefix, packet_.size() - packet_prefix, body_.data(), body_.size());
    if (ZSTD_isError(z)) throw PacketError(std::string("frame packet: zstd: ") + ZSTD_getErrorName(z));
    packet_.resize(packet_prefix + z);
    stats_.body_bytes = body_.size();
    stats_.packet_bytes = packet_.size();
    return packet_;
}

FramePacketDecoder::FramePacketDecoder() : dctx_(ZSTD_createDCtx()) {}
FramePacketDecoder::~FramePacketDecoder() { ZSTD_freeDCtx(static_cast<ZSTD_DCtx*>(dctx_)); }

FrameHeader FramePacketDecoder::decode(std::span<const std::byte> packet, DrawList& draws, AssetStore& assets) {
    if (packet.size() < packet_prefix) throw PacketError("frame packet: " + std::to_string(packet.size()) + " bytes, shorter than its prefix");
    std::uint32_t magic = 0, version = 0;
    std::uint64_t body_size = 0;
    std::memcpy(&magic, packet.data(), 4);
    std::memcpy(&version, packet.data() + 4, 4);
    std::memcpy(&body_size, packet.data() + 8, 8);
    if (magic != packet_magic) throw PacketError("frame packet: not a frame packet (bad magic)");
    if (version != packet_version)
        throw PacketError("frame packet: version " + std::to_string(version) + ", this node reads " + std::to_string(packet_version) +
                          " (mixed builds in one job?)");
    // What the prefix and the zstd frame say must agree, and be a frame's size, before
    // anything is allocated for it: sixteen bytes must not claim gigabytes.
    if (body_size > max_body_bytes) throw PacketError("frame packet: body of " + std::to_string(body_size) + " bytes is implausible");
    const unsigned long long framed = ZSTD_getFrameContentSize(packet.data() + packet_prefix, packet.size() - packet_prefix);
    if (framed != body_size)
        throw PacketError("frame packet: its prefix says a body of " + std::to_string(body_size) + " bytes, its zstd frame " +
                          (framed == ZSTD_CONTENTSIZE_ERROR     ? std::string("is damaged")
                           : framed == ZSTD_CONTENTSIZE_UNKNOWN ? std::string("does not say")
                                                                : std::to_string(framed)));
    body_.resize(body_size);
    const std::size_t z =
        ZSTD_decompressDCtx(static_cast<ZSTD_DCtx*>(dctx_), body_.data(), body_.size(), packet.data() + packet_prefix, packet.size() - packet_prefix);
    if (ZSTD_isError(z)) throw PacketError(std::string("frame packet: zstd: ") + ZSTD_getErrorName(z));
    if (z != body_size) throw PacketError("frame packet: body is " + std::to_string(z) + " bytes, its prefix says " + std::to_string(body_size));

    Reader in(body_, "the body");
    FrameHeader h;
    h.frame = in.get<std::uint64_t>();
    h.simulation_time = in.get<double>();
    h.head.position = in.get<vec3>();
    h.head.orientation = in.get<quat>();
    h.rig_to_world = in.get<mat4>();
    const auto flags = in.get<std::uint8_t>();
    h.head_tracked = flags & 1;
    h.end = flags & 2;
    h.key = flags & 4;
    if (h.key) {
        previous_.clear();
        have_key_ = true;
    } else if (!have_key_) {
        throw PacketError("frame packet: frame " + std::to_string(h.frame) + " is a delta, but this node has no key packet before it");
    }

    draws.clear();
    // The batches and totals are read from their sections' bytes (kept in previous_) once
    // every section is in: the batches are checked against the instances.
    std::span<const std::byte> batch_bytes, totals;
    bool have_batches = false, have_totals = false;
    while (!in.done()) {
        const auto key = in.get<std::uint32_t>();
        const auto size = in.get<std::uint32_t>();
        if ((key == key_batches && have_batches) || (key == key_totals && have_totals))
            throw PacketError("frame packet: frame " + std::to_string(h.frame) + " has section " + std::to_string(key) + " twice");
        have_batches = have_batches || key == key_batches;
        have_totals = have_totals || key == key_totals;
        const auto delta = in.take(size);
        // In place: the previous bytes of this section become this frame's.
        std::vector<std::byte>& raw = previous_[key];
        const std::size_t old = raw.size();
        raw.resize(size);
        for (std::size_t i = 0; i < size; ++i) raw[i] = i < old ? raw[i] ^ delta[i] : delta[i];
        const std::span<const std::byte> bytes(raw);
        switch (key) {
            case key_instances: read_array(bytes, draws.instances, "instances"); break;
            case key_batches: batch_bytes = bytes; break;
            case key_joints: read_array(bytes, draws.joint_matrices, "joints"); break;
            case key_lines: read_array(bytes, draws.lines, "lines"); break;
            case key_overlay_lines: read_array(bytes, draws.overlay_lines, "overlay lines"); break;
            case key_particles_alpha: read_array(bytes, draws.particles[0], "particles"); break;
            case key_particles_additive: read_array(bytes, draws.particles[1], "additive particles"); break;
            case key_light_directional_direction: read_array(bytes, draws.lights.directional_direction, "lights"); break;
            case key_light_directional_color: read_array(bytes, draws.lights.directional_color, "lights"); break;
            case key_light_point_position: read_array(bytes, draws.lights.point_position, "lights"); break;
            case key_light_point_color: read_array(bytes, draws.lights.point_color, "lights"); break;
            case key_smoke:
                read_array(bytes, draws.smoke, "smoke");
                if (draws.smoke.size() > max_smoke_volumes)
                    throw PacketError("frame packet: frame " + std::to_string(h.frame) + " has " + std::to_string(draws.smoke.size()) +
                                      " smoke volumes (at most " + std::to_string(max_smoke_volumes) + ")");
                break;
            case key_particle_flipbooks: {
                std::vector<std::uint32_t> books;
                read_array(bytes, books, "particle flip-books");
                if (books.size() != 2)
                    throw PacketError("frame packet: frame " + std::to_string(h.frame) + " names " + std::to_string(books.size()) +
                                      " particle flip-books, not 2");
                for (std::size_t b = 0; b < 2; ++b) {
                    if (books[b] != TextureHandle::invalid && books[b] >= assets.texture_count())
                        throw PacketError("frame packet: frame " + std::to_string(h.frame) + " draws particles with texture " +
                                          std::to_string(books[b]) + ", which this node's scene does not hold (not the same content?)");
                    draws.particle_flipbook[b] = TextureHandle{books[b]};
                }
                break;
            }
            case key_totals: totals = bytes; break;
            default:
                if (!(key & key_dynamic_mesh))
                    throw PacketError("frame packet: frame " + std::to_string(h.frame) + " has unknown section " + std::to_string(key));
                read_dynamic_mesh(bytes, key & ~key_dynamic_mesh, assets);
        }
    }
    if (batch_bytes.size() % sizeof(BatchRecord) != 0)
        throw PacketError("frame packet: section batches has " + std::to_string(batch_bytes.size()) + " bytes, not a multiple of " +
                          std::to_string(sizeof(BatchRecord)));
    for (std::size_t at = 0; at < batch_bytes.size(); at += sizeof(BatchRecord)) {
        BatchRecord r;
        std::memcpy(&r, batch_bytes.data() + at, sizeof r);
        if (r.first_instance > draws.instances.size() || r.instance_count > draws.instances.size() - r.first_instance)
            throw PacketError("frame packet: frame " + std::to_string(h.frame) + " has a batch past its instances");
        const bool external = r.flags & 4;
        if (!external && (r.mesh >= assets.mesh_count() || r.primitive >= assets.get(MeshHandle{r.mesh}).primitives.size()))
            throw PacketError("frame packet: frame " + std::to_string(h.frame) + " draws mesh " + std::to_string(r.mesh) + " primitive " +
                              std::to_string(r.primitive) + ", which this node's scene does not hold (not the same content?)");
        if (r.material != MaterialHandle::invalid && r.material >= assets.material_count())
            throw PacketError("frame packet: frame " + std::to_string(h.frame) + " uses material " + std::to_string(r.material) +
                              ", which this node's scene does not hold (not the same content?)");
        DrawBatch b;
        b.mesh.index = r.mesh;
        b.primitive = r.primitive;
        b.material.index = r.material;
        b.first_instance = r.first_instance;
        b.instance_count = r.instance_count;
        b.blended = r.flags & 1;
        b.skinned = r.flags & 2;
        b.external = external;
        draws.batches.push_back(b);
    }
    Reader t(totals, "the totals section");
    draws.triangles = t.get<std::uint64_t>();
    draws.bounds = t.get<Aabb>();
    return h;
}

}  // namespace cave
