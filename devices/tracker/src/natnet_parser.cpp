// NatNet packets (natnet.hpp): server info, frames of data, model definitions.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "cave/tracker/natnet.hpp"

namespace cave::natnet {
namespace {

constexpr std::size_t max_name = 256;  // MAX_NAMELENGTH
constexpr std::int32_t max_count = 100000;  // far more of anything than a capture volume holds
constexpr std::size_t rigid_body_record = 38;  // id, xyz, quaternion, mean error, params
constexpr std::size_t marker_record = 26;  // id, xyz, size, params, residual

// A cursor over a little-endian payload that says where and why it stopped.
class Reader {
public:
    explicit Reader(std::span<const std::uint8_t> bytes) : b_(bytes) {}

    template <class T>
    bool read(T& value, const char* what) {
        if (!need(sizeof(T), what)) return false;
        std::uint8_t raw[sizeof(T)];
        std::memcpy(raw, b_.data() + at_, sizeof(T));
        if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(T));  // sent little-endian
        std::memcpy(&value, raw, sizeof(T));
        at_ += sizeof(T);
        return true;
    }
    bool real(float& value, const char* what) {
        std::uint32_t bits = 0;
        if (!read(bits, what)) return false;
        value = std::bit_cast<float>(bits);
        return std::isfinite(value) || fail(std::string(what) + " is not a number");
    }
    bool real(double& value, const char* what) {
        std::uint64_t bits = 0;
        if (!read(bits, what)) return false;
        value = std::bit_cast<double>(bits);
        return std::isfinite(value) || fail(std::string(what) + " is not a number");
    }
    bool vec(vec3& v, const char* what) { return real(v.x, what) && real(v.y, what) && real(v.z, what); }
    // An int32 count of things at least `min_size` bytes each, that the payload can hold.
    bool count(std::int32_t& n, std::size_t min_size, const char* what) {
        if (!read(n, what)) return false;
        if (n < 0 || n > max_count) return fail(std::string(what) + " " + std::to_string(n));
        if (static_cast<std::size_t>(n) * min_size > left()) return fail(std::to_string(n) + " " + what + " in " + std::to_string(left()) + " bytes");
        return true;
    }
    // A NUL-terminated name of at most 256 bytes.
    bool name(std::string& s, const char* what) {
        const std::size_t limit = std::min(left(), max_name);
        const void* nul = std::memchr(b_.data() + at_, 0, limit);
        if (!nul) return fail(std::string(what) + " without its NUL within " + std::to_string(limit) + " bytes");
        const std::size_t n = static_cast<std::size_t>(static_cast<const std::uint8_t*>(nul) - (b_.data() + at_));
        s.assign(reinterpret_cast<const char*>(b_.data() + at_), n);
        at_ += n + 1;
        return true;
    }
    bool skip(std::size_t n, const char* what) {
        if (!need(n, what)) return false;
        at_ += n;
        return true;
    }
    bool need(std::size_t n, const char* what) {
        if (n <= left()) return true;
        return fail(std::string(what) + ": the payload ends (" + std::to_string(left()) + " bytes left, " + std::to_string(n) + " needed)");
    }
    bool fail(std::string why) {
        if (why_.empty()) why_ = std::move(why) + " at byte " + std::to_string(at_);
        return false;
    }
    std::size_t at() const { return at_; }
    std::size_t left() const { return b_.size() - at_; }
    const std::string& why() const { return why_; }

private:
    std::span<const std::uint8_t> b_;
    std::size_t at_ = 0;
    std::string why_;
};

bool reject_old(Version v, std::string& error) {
    if (v.major >= 3) return true;
    error = "NatNet " + std::to_string(v.major) + "." + std::to_string(v.minor) + " is not read (3.0 and later are: Motive 2.0 and later)";
    return false;
}

// NatNet 4.1+: a section's size in bytes after its count. Checked against what it holds when
// the records are fixed in size (`record`, 0 when they vary).
bool section_size(Reader& r, Version v, std::int32_t n, std::size_t record, const char* what, std::size_t& size) {
    size = 0;
    if (!v.at_least(4, 1)) return true;
    std::int32_t bytes = 0;
    if (!r.read(bytes, what)) return false;
    if (bytes < 0 || static_cast<std::size_t>(bytes) > r.left())
        return r.fail(std::string(what) + ": a section of " + std::to_string(bytes) + " bytes in " + std::to_string(r.left()));
    if (record && static_cast<std::size_t>(bytes) != static_cast<std::size_t>(n) * record)
        return r.fail(std::string(what) + ": " + std::to_string(n) + " of " + std::to_string(record) + " bytes in a section of " +
                      std::to_string(bytes));
    size = static_cast<std::size_t>(bytes);
    return true;
}

bool rigid_body(Reader& r, RigidBody& b) {
    std::int16_t params = 0;
    if (!r.read(b.id, "a rigid body's id") || !r.vec(b.position, "a rigid body's position")) return false;
    float q[4];
    for (float& c : q)
        if (!r.real(c, "a rigid body's quaternion")) return false;
    b.orientation = quat(q[3], q[0], q[1], q[2]);  // sent x, y, z, w
    if (!r.real(b.mean_error, "a rigid body's mean error") || !r.read(params, "a rigid body's params")) return false;
    b.tracking_valid = (params & 1) != 0;
    if (std::abs(b.position.x) > 1e5f || std::abs(b.position.y) > 1e5f || std::abs(b.position.z) > 1e5f)
        return r.fail("a rigid body at " + std::to_string(b.position.x) + ", " + std::to_string(b.position.y) + ", " + std::to_string(b.position.z) +
                      " m");
    const float norm = glm::length(glm::vec4(q[0], q[1], q[2], q[3]));
    if (b.tracking_valid && (norm < 0.5f || norm > 2.0f)) return r.fail("a tracked rigid body whose quaternion has length " + std::to_string(norm));
    return true;
}

bool rigid_bodies(Reader& r, Version v, const char* what, std::vector<RigidBody>* keep) {
    std::int32_t n = 0;
    std::size_t size = 0;
    if (!r.count(n, rigid_body_record, what) || !section_size(r, v, n, rigid_body_record, what, size)) return false;
    for (std::int32_t i = 0; i < n; ++i) {
        RigidBody b;
        if (!rigid_body(r, b)) return false;
        if (keep) keep->push_back(b);
    }
    return true;
}

// Force plates and devices: per one, an id and channels of float samples.
bool analog_section(Reader& r, Version v, const char* what) {
    std::int32_t n = 0;
    std::size_t size = 0;
    if (!r.count(n, 8, what) || !section_size(r, v, n, 0, what, size)) return false;
    const std::size_t start = r.at();
    for (std::int32_t i = 0; i < n; ++i) {
        std::int32_t id = 0, channels = 0;
        if (!r.read(id, what) || !r.count(channels, 4, what)) return false;
        for (std::int32_t c = 0; c < channels; ++c) {
            std::int32_t frames = 0;
            if (!r.count(frames, 4, what) || !r.skip(static_cast<std::size_t>(frames) * 4, what)) return false;
        }
    }
    if (v.at_least(4, 1) && r.at() - start != size) return r.fail(std::string(what) + ": the section's size says " + std::to_string(size) + " bytes");
    return true;
}

bool read_frame(Reader& r, Version v, Frame& f) {
    std::int32_t n = 0;
    std::size_t size = 0;
    if (!r.read(f.number, "the frame number")) return false;
    // Marker sets: a name, then its markers' positions.
    if (!r.count(n, 5, "marker sets") || !section_size(r, v, n, 0, "marker sets", size)) return false;
    f.marker_sets = static_cast<std::size_t>(n);
    for (std::int32_t i = 0, markers = 0; i < n; ++i) {
        std::string name;
        if (!r.name(name, "a marker set's name") || !r.count(markers, 12, "markers in a set") ||
            !r.skip(static_cast<std::size_t>(markers) * 12, "a marker set"))
            return false;
    }
    if (!r.count(n, 12, "loose markers") || !section_size(r, v, n, 12, "loose markers", size) ||
        !r.skip(static_cast<std::size_t>(n) * 12, "loose markers"))
        return false;
    if (!rigid_bodies(r, v, "rigid bodies", &f.rigid_bodies)) return false;
    if (!r.count(n, 8, "skeletons") || !section_size(r, v, n, 0, "skeletons", size)) return false;
    f.skeletons = static_cast<std::size_t>(n);
    for (std::int32_t i = 0, id = 0, bones = 0; i < n; ++i) {
        if (!r.read(id, "a skeleton's id") || !r.count(bones, rigid_body_record, "a skeleton's bones")) return false;
        for (std::int32_t k = 0; k < bones; ++k) {
            RigidBody bone;
            if (!rigid_body(r, bone)) return false;
        }
    }
    if (v.at_least(4, 1)) {  // assets: an id, rigid bodies, markers
        if (!r.count(n, 12, "assets") || !section_size(r, v, n, 0, "assets", size) || !r.skip(size, "assets")) return false;
    }
    if (!r.count(n, marker_record, "labelled markers") || !section_size(r, v, n, marker_record, "labelled markers", size) ||
        !r.skip(static_cast<std::size_t>(n) * marker_record, "labelled markers"))
        return false;
    f.labeled_markers = static_cast<std::size_t>(n);
    if (!analog_section(r, v, "force plates") || !analog_section(r, v, "devices")) return false;
    std::uint32_t timecode = 0, subframe = 0;
    if (!r.read(timecode, "the timecode") || !r.read(subframe, "the timecode") || !r.real(f.timestamp, "the timestamp") ||
        !r.read(f.mid_exposure, "the camera timestamps") || !r.read(f.data_received, "the camera timestamps") ||
        !r.read(f.transmit, "the camera timestamps"))
        return false;
    if (v.at_least(4, 1) && !r.skip(8, "the precision timestamp")) return false;
    std::int32_t end = 0;
    if (!r.read(f.params, "the frame's params") || !r.read(end, "the end of data")) return false;
    return end == 0 || r.fail("the end of data is " + std::to_string(end) + ", expected 0");
}

// A rigid body's description, to its end (`end`, 4.1+) or as far as the version lays out.
bool read_rigid_body_description(Reader& r, Version v, RigidBodyDescription& d, std::optional<std::size_t> end) {
    if (!r.name(d.name, "a rigid body's name") || !r.read(d.id, "a rigid body's id") || !r.read(d.parent, "a rigid body's parent") ||
        !r.vec(d.offset, "a rigid body's offset"))
        return false;
    if (end) return r.at() <= *end ? r.skip(*end - r.at(), "a rigid body's description") : r.fail("a rigid body's description overruns its size");
    // Before 4.1: the markers' positions and labels (3.0+), and (4.0) their names.
    std::int32_t markers = 0;
    if (!r.count(markers, 16, "a rigid body's markers") || !r.skip(static_cast<std::size_t>(markers) * 16, "a rigid body's markers")) return false;
    if (v.at_least(4, 0))
        for (std::int32_t i = 0; i < markers; ++i) {
            std::string name;
            if (!r.name(name, "a rigid body marker's name")) return false;
        }
    return true;
}

bool read_model_definitions(Reader& r, Version v, ModelDefinitions& m) {
    std::int32_t n = 0;
    if (!r.count(n, 4, "datasets")) return false;
    for (std::int32_t i = 0; i < n; ++i) {
        std::int32_t type = 0;
        if (!r.read(type, "a dataset's type")) return false;
        std::optional<std::size_t> end;
        if (v.at_least(4, 1)) {
            std::int32_t size = 0;
            if (!r.read(size, "a dataset's size")) return false;
            if (size < 0 || static_cast<std::size_t>(size) > r.left()) return r.fail("a dataset of " + std::to_string(size) + " bytes");
            end = r.at() + static_cast<std::size_t>(size);
        }
        ++m.datasets;
        if (type == 1) {
            RigidBodyDescription d;
            if (!read_rigid_body_description(r, v, d, end)) return false;
            m.rigid_bodies.push_back(std::move(d));
        } else if (type == 0 && !end) {  // a marker set: its name and its markers' names
            std::string name;
            std::int32_t markers = 0;
            if (!r.name(name, "a marker set's name") || !r.count(markers, 1, "a marker set's markers")) return false;
            for (std::int32_t k = 0; k < markers; ++k)
                if (!r.name(name, "a marker's name")) return false;
        } else if (type == 2 && !end) {  // a skeleton: its bones (not bodies a session follows)
            std::string name;
            std::int32_t id = 0, bones = 0;
            if (!r.name(name, "a skeleton's name") || !r.read(id, "a skeleton's id") || !r.count(bones, 20, "a skeleton's bones")) return false;
            for (std::int32_t k = 0; k < bones; ++k) {
                RigidBodyDescription bone;
                if (!read_rigid_body_description(r, v, bone, std::nullopt)) return false;
            }
        } else if (end) {
            if (!r.skip(*end - r.at(), "a dataset")) return false;
        } else {
            m.complete = false;  // no size to skip it by: keep what came before
            return true;
        }
    }
    return true;
}

template <class Parse>
bool run(std::span<const std::uint8_t> payload, Version v, std::string& error, const char* what, Parse parse) {
    if (!reject_old(v, error)) return false;
    Reader r(payload);
    if (parse(r)) return true;
    error = std::string(what) + ": " + r.why();
    return false;
}

void put16(std::vector<std::uint8_t>& out, std::uint16_t v) {
    out.push_back(static_cast<std::uint8_t>(v & 0xff));
    out.push_back(static_cast<std::uint8_t>(v >> 8));
}

}  // namespace

bool split_packet(std::span<const std::uint8_t> datagram, Packet& packet, std::string& error) {
    if (datagram.size() < 4) {
        error = "a packet of " + std::to_string(datagram.size()) + " bytes, shorter than its header";
        return false;
    }
    packet.id = static_cast<std::uint16_t>(datagram[0] | datagram[1] << 8);
    const std::size_t size = static_cast<std::size_t>(datagram[2] | datagram[3] << 8);
    if (4 + size > datagram.size()) {
        error = "message " + std::to_string(packet.id) + " says " + std::to_string(size) + " bytes, the datagram holds " +
                std::to_string(datagram.size() - 4);
        return false;
    }
    packet.payload = datagram.subspan(4, size);
    return true;
}

bool parse_server_info(std::span<const std::uint8_t> payload, ServerInfo& info, std::string& error) {
    info = {};
    if (payload.size() < max_name + 8) {
        error = "server info of " + std::to_string(payload.size()) + " bytes, expected at least " + std::to_string(max_name + 8);
        return false;
    }
    const char* name = reinterpret_cast<const char*>(payload.data());
    info.application.assign(name, strnlen(name, max_name));  // what follows its NUL is not ours to read
    std::memcpy(info.application_version, payload.data() + max_name, 4);
    std::memcpy(info.natnet_version, payload.data() + max_name + 4, 4);
    if (info.natnet_version[0] >= 3) {
        Reader r(payload.subspan(max_name + 8));
        std::uint8_t multicast = 0;
        if (!r.read(info.clock_frequency, "the clock frequency") || !r.read(info.data_port, "the data port") ||
            !r.read(multicast, "the multicast flag") || !r.need(4, "the multicast group")) {
            error = "server info (NatNet " + std::to_string(info.natnet_version[0]) + "." + std::to_string(info.natnet_version[1]) + "): " + r.why();
            return false;
        }
        std::memcpy(info.multicast_group, payload.data() + max_name + 8 + 11, 4);
        info.multicast = multicast != 0;
        info.has_connection_info = true;
    }
    return true;
}

bool parse_frame(std::span<const std::uint8_t> payload, Version v, Frame& frame, std::string& error) {
    frame = {};
    return run(payload, v, error, "frame of data", [&](Reader& r) { return read_frame(r, v, frame); });
}

bool parse_model_definitions(std::span<const std::uint8_t> payload, Version v, ModelDefinitions& models, std::string& error) {
    models = {};
    return run(payload, v, error, "model definitions", [&](Reader& r) { return read_model_definitions(r, v, models); });
}

std::vector<std::uint8_t> connect_request() {
    // sSender (a name, two versions: zeros), then the connection options: all data (not only
    // subscribed), stream version 0.0.0.0 -- "the newest" -- and four spare bytes.
    std::vector<std::uint8_t> out;
    put16(out, static_cast<std::uint16_t>(MessageId::connect));
    put16(out, 273);
    out.resize(4 + 273, 0);
    return out;
}

std::vector<std::uint8_t> empty_request(MessageId id) {
    std::vector<std::uint8_t> out;
    put16(out, static_cast<std::uint16_t>(id));
    put16(out, 0);
    return out;
}

}  // namespace cave::natnet
