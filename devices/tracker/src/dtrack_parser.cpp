#include <charconv>
#include <cmath>

#include "cave/tracker/dtrack.hpp"

namespace cave {
namespace {

// A cursor over one line: numbers and [...] blocks, with the reason it stopped.
class LineReader {
public:
    explicit LineReader(std::string_view text) : s_(text) {}

    bool number(double& v) {
        skip_spaces();
        const char* end = s_.data() + s_.size();
        const auto [ptr, ec] = std::from_chars(s_.data() + at_, end, v);
        if (ec != std::errc() || !std::isfinite(v)) return fail("expected a number");
        at_ = static_cast<std::size_t>(ptr - s_.data());
        return true;
    }
    bool integer(long long& v) {
        skip_spaces();
        const char* end = s_.data() + s_.size();
        const auto [ptr, ec] = std::from_chars(s_.data() + at_, end, v);
        if (ec != std::errc()) return fail("expected an integer");
        at_ = static_cast<std::size_t>(ptr - s_.data());
        return true;
    }
    // "[a b c ...]" with between `min` and `max` numbers into `out`; the count read.
    bool block(double* out, std::size_t min, std::size_t max, std::size_t& count) {
        skip_spaces();
        if (at_ >= s_.size() || s_[at_] != '[') return fail("expected '['");
        ++at_;
        count = 0;
        for (;;) {
            skip_spaces();
            if (at_ < s_.size() && s_[at_] == ']') break;
            if (count == max) return fail("more than " + std::to_string(max) + " numbers in a block");
            if (!number(out[count])) return false;
            ++count;
        }
        ++at_;
        if (count < min) return fail("a block of " + std::to_string(count) + " numbers, expected " + std::to_string(min));
        return true;
    }
    const std::string& why() const { return why_; }
    bool fail(std::string why) {
        why_ = std::move(why) + " at column " + std::to_string(at_ + 1);
        return false;
    }

private:
    void skip_spaces() {
        while (at_ < s_.size() && (s_[at_] == ' ' || s_[at_] == '\t')) ++at_;
    }
    std::string_view s_;
    std::size_t at_ = 0;
    std::string why_;
};

constexpr long long max_bodies = 1000;
// Beyond any room (mm) or a rotation matrix's entries: a corrupt datagram, not a pose.
constexpr double max_location_mm = 1e6, max_matrix_entry = 1.5;

bool parse_6d(LineReader& r, DTrackFrame& frame) {
    long long n = 0;
    if (!r.integer(n)) return false;
    if (n < 0 || n > max_bodies) return r.fail(std::to_string(n) + " bodies");
    for (long long i = 0; i < n; ++i) {
        double head[2], location[6], matrix[9];
        std::size_t count = 0;
        if (!r.block(head, 2, 2, count) || !r.block(location, 3, 6, count)) return false;
        if (count != 3 && count != 6) return r.fail("a location block of " + std::to_string(count) + " numbers, expected x y z (and 3 angles)");
        if (!r.block(matrix, 9, 9, count)) return false;
        if (head[0] < 0 || head[0] > 1e6) return r.fail("body id " + std::to_string(head[0]));
        if (!(head[1] >= -1.0 && head[1] <= 1.0)) return r.fail("quality " + std::to_string(head[1]) + ", expected -1 to 1");
        for (int k = 0; k < 3; ++k)
            if (std::abs(location[k]) > max_location_mm) return r.fail("a position of " + std::to_string(location[k]) + " mm");
        for (double m : matrix)
            if (std::abs(m) > max_matrix_entry) return r.fail("a rotation matrix entry of " + std::to_string(m));
        DTrackBody b;
        b.id = static_cast<int>(head[0]);
        b.quality = static_cast<float>(head[1]);
        b.position_mm = vec3(static_cast<float>(location[0]), static_cast<float>(location[1]), static_cast<float>(location[2]));
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) b.rotation[c][k] = static_cast<float>(matrix[3 * c + k]);  // column by column, as sent
        frame.bodies.push_back(b);
    }
    return true;
}

}  // namespace

bool parse_dtrack(std::string_view datagram, DTrackFrame& frame, std::string& error) {
    frame = {};
    std::size_t line_no = 0;
    while (!datagram.empty()) {
        const std::size_t eol = datagram.find('\n');
        std::string_view line = datagram.substr(0, eol);
        datagram = eol == std::string_view::npos ? std::string_view() : datagram.substr(eol + 1);
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.empty()) continue;
        const std::size_t space = line.find(' ');
        const std::string_view kind = line.substr(0, space);
        LineReader r(space == std::string_view::npos ? std::string_view() : line.substr(space + 1));
        bool ok = true;
        if (kind == "fr") {
            long long n = 0;
            ok = r.integer(n) && (n >= 0 && n <= 0xffffffffLL ? true : r.fail("frame number out of range"));
            if (ok) frame.frame = static_cast<std::uint32_t>(n);
        } else if (kind == "ts") {
            ok = r.number(frame.timestamp);
        } else if (kind == "6d") {
            ok = parse_6d(r, frame);
        }  // other kinds: not ours to read
        if (!ok) {
            error = "line " + std::to_string(line_no) + " (\"" + std::string(kind) + "\"): " + r.why();
            return false;
        }
    }
    return true;
}

}  // namespace cave
