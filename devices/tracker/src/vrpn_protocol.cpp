// The VRPN wire format (vrpn.hpp): cookies, message framing, descriptions, tracker reports.
#include <bit>
#include <cmath>
#include <cstring>

#include "cave/tracker/vrpn.hpp"

namespace cave::vrpn {
namespace {

constexpr std::string_view magic = "vrpn: ver. 07.38";  // the version this client was written from
constexpr std::string_view magic_major = "vrpn: ver. 07.";  // what must match
constexpr std::int32_t sender_description = -1, type_description = -2;
constexpr std::size_t max_name = 100;  // vrpn_CNAME, with the NUL
constexpr std::size_t max_descriptions = 10000;  // a server names far fewer
constexpr std::string_view pos_quat_type = "vrpn_Tracker Pos_Quat";

std::uint32_t be32(const std::uint8_t* p) {
    return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 | static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}
double be_double(const std::uint8_t* p) {
    const std::uint64_t bits = static_cast<std::uint64_t>(be32(p)) << 32 | be32(p + 4);
    return std::bit_cast<double>(bits);
}

std::string printable(std::span<const std::uint8_t> bytes) {
    std::string out;
    for (std::uint8_t b : bytes) {
        if (b == 0) break;
        out += b >= 0x20 && b < 0x7f ? static_cast<char>(b) : '?';
    }
    return out;
}

// A sender or type description's payload: uint32 length (with the NUL), then the name.
bool parse_description(std::span<const std::uint8_t> payload, std::string& name, std::string& error) {
    if (payload.size() < 4) {
        error = "a description of " + std::to_string(payload.size()) + " bytes, expected at least 4";
        return false;
    }
    const std::uint32_t n = be32(payload.data());
    if (n == 0 || n > max_name || payload.size() < 4 + std::size_t{n}) {
        error = "a description naming " + std::to_string(n) + " bytes in " + std::to_string(payload.size() - 4);
        return false;
    }
    const char* text = reinterpret_cast<const char*>(payload.data() + 4);
    if (text[n - 1] != '\0') {
        error = "a description whose name has no NUL at its end";
        return false;
    }
    name.assign(text, std::strlen(text));
    return true;
}

}  // namespace

std::string client_cookie() {
    std::string cookie(magic);
    cookie += "  0";  // two spaces, then remote logging: none
    cookie.resize(cookie_size, '\0');
    return cookie;
}

std::string check_cookie(std::span<const std::uint8_t> cookie) {
    if (cookie.size() < cookie_size) return "a cookie of " + std::to_string(cookie.size()) + " bytes, expected " + std::to_string(cookie_size);
    const std::string_view text(reinterpret_cast<const char*>(cookie.data()), cookie_size);
    if (!text.starts_with("vrpn: ver. ")) return "not a VRPN server (it began with \"" + printable(cookie.first(cookie_size)) + "\")";
    if (!text.starts_with(magic_major))
        return "VRPN version " + printable(cookie.subspan(11, 5)) + "; this client speaks 07.xx (\"" + std::string(magic) + "\")";
    if (text[18] < '0' || text[18] > '3') return "a VRPN cookie whose logging mode is not 0 to 3";
    return {};
}

bool parse_address(std::string_view text, Address& address, std::string& error) {
    const std::size_t at = text.rfind('@');
    if (at == std::string_view::npos || at == 0) {
        error = "expected DEVICE@HOST[:PORT] (e.g. Tracker0@localhost), got \"" + std::string(text) + "\"";
        return false;
    }
    address = {};
    address.device = std::string(text.substr(0, at));
    if (address.device.size() >= max_name) {
        error = "a device name longer than " + std::to_string(max_name - 1) + " characters";
        return false;
    }
    std::string_view host = text.substr(at + 1);
    for (std::string_view prefix : {"x-vrpn://", "x-vrpn:", "tcp://", "tcp:"})
        if (host.starts_with(prefix)) {
            host.remove_prefix(prefix.size());
            break;
        }
    if (const std::size_t colon = host.rfind(':'); colon != std::string_view::npos) {
        const std::string_view port = host.substr(colon + 1);
        unsigned value = 0;
        for (char c : port) value = c >= '0' && c <= '9' && value < 100000 ? value * 10 + static_cast<unsigned>(c - '0') : 100000;
        if (port.empty() || value == 0 || value > 65535) {
            error = "port \"" + std::string(port) + "\" in \"" + std::string(text) + "\", expected 1 to 65535";
            return false;
        }
        address.port = static_cast<std::uint16_t>(value);
        host = host.substr(0, colon);
    }
    if (host.empty()) {
        error = "no host in \"" + std::string(text) + "\"";
        return false;
    }
    address.host = std::string(host);
    return true;
}

FrameStatus next_message(std::span<const std::uint8_t> bytes, Message& message, std::size_t& used, std::string& error) {
    if (bytes.size() < header_size) return FrameStatus::need_more;
    const std::uint32_t length = be32(bytes.data());
    if (length < header_size || length - header_size > max_message) {
        error = "a message length of " + std::to_string(length) + " bytes (24 to " + std::to_string(header_size + max_message) + ")";
        return FrameStatus::malformed;
    }
    const std::size_t payload = length - header_size;
    const std::size_t padded = header_size + (payload + 7) / 8 * 8;
    if (bytes.size() < padded) return FrameStatus::need_more;
    message.seconds = static_cast<std::int32_t>(be32(bytes.data() + 4));
    message.microseconds = static_cast<std::int32_t>(be32(bytes.data() + 8));
    message.sender = static_cast<std::int32_t>(be32(bytes.data() + 12));
    message.type = static_cast<std::int32_t>(be32(bytes.data() + 16));
    message.payload = bytes.subspan(header_size, payload);  // the sequence number (word 6) is not needed
    used = padded;
    return FrameStatus::ok;
}

bool parse_pos_quat(std::span<const std::uint8_t> payload, TrackerPose& pose, std::string& error) {
    if (payload.size() != 64) {
        error = "a position report of " + std::to_string(payload.size()) + " bytes, expected 64";
        return false;
    }
    pose.sensor = static_cast<std::int32_t>(be32(payload.data()));  // then a filler word
    double norm = 0.0;
    for (int k = 0; k < 3; ++k) pose.position[k] = be_double(payload.data() + 8 + 8 * k);
    for (int k = 0; k < 4; ++k) {
        pose.quaternion[k] = be_double(payload.data() + 32 + 8 * k);
        norm += pose.quaternion[k] * pose.quaternion[k];
    }
    for (double p : pose.position)
        if (!std::isfinite(p) || std::abs(p) > 1e6) {
            error = "a position report at " + std::to_string(p) + " m";
            return false;
        }
    if (!std::isfinite(norm) || norm < 0.25 || norm > 4.0) {
        error = "a position report whose quaternion is not a rotation (length " + std::to_string(std::sqrt(norm)) + ")";
        return false;
    }
    return true;
}

bool TrackerStream::handle(const Message& m, std::optional<TrackerPose>& pose, std::string& error) {
    pose.reset();
    if (m.type == sender_description || m.type == type_description) {
        std::string name;
        if (!parse_description(m.payload, name, error)) return false;
        if (++names_ > max_descriptions) {
            error = "more than " + std::to_string(max_descriptions) + " descriptions";
            return false;
        }
        // The header's sender word carries the id described.
        if (m.type == sender_description) {
            if (name == device_) tracker_id_ = m.sender;
            else if (tracker_id_ == m.sender) tracker_id_.reset();  // the id now names another
        } else {
            types_[m.sender] = name;
            if (name == pos_quat_type) pos_quat_id_ = m.sender;
            else if (pos_quat_id_ == m.sender) pos_quat_id_.reset();
        }
        return true;
    }
    if (m.type < 0) return true;  // UDP and log descriptions, disconnects: nothing for a TCP client
    if (!tracker_id_ || !pos_quat_id_ || m.sender != *tracker_id_ || m.type != *pos_quat_id_) return true;  // another device's, or velocity
    TrackerPose p;
    if (!parse_pos_quat(m.payload, p, error)) return false;
    if (p.sensor == sensor_) pose = p;
    return true;
}

}  // namespace cave::vrpn
