#pragma once
// Little-endian encoding for the recording format: a growable writer and a bounds-checked
// reader that never reads past its span (a failed read sets `ok` false and yields zeros),
// so parsing damaged files cannot crash.
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace cave {

class ByteWriter {
public:
    explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
    void u8(std::uint8_t v) { out_.push_back(v); }
    void u16(std::uint16_t v) { put(v, 2); }
    void u32(std::uint32_t v) { put(v, 4); }
    void u64(std::uint64_t v) { put(v, 8); }
    void f32(float v) {
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        u32(bits);
    }
    void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
    void string(std::string_view s) {
        u32(static_cast<std::uint32_t>(s.size()));
        out_.insert(out_.end(), s.begin(), s.end());
    }
    void string_map(const std::map<std::string, std::string>& m);
    // Writes a u64 placeholder and returns its position, for lengths known later.
    std::size_t u64_placeholder() {
        const std::size_t at = out_.size();
        u64(0);
        return at;
    }
    void patch_u64(std::size_t at, std::uint64_t v) { patch(at, v, 8); }
    void patch_u32(std::size_t at, std::uint32_t v) { patch(at, v, 4); }
    std::size_t size() const { return out_.size(); }

private:
    void patch(std::size_t at, std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i) out_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
    }
    void put(std::uint64_t v, int n) {
        for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
    std::vector<std::uint8_t>& out_;
};

class ByteReader {
public:
    explicit ByteReader(std::span<const std::uint8_t> in) : in_(in) {}
    std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
    std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
    std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
    std::uint64_t u64() { return get(8); }
    float f32() {
        const std::uint32_t bits = u32();
        float v;
        std::memcpy(&v, &bits, 4);
        return v;
    }
    std::span<const std::uint8_t> bytes(std::uint64_t n) {
        if (!ok_ || n > remaining()) {
            ok_ = false;
            return {};
        }
        auto s = in_.subspan(pos_, static_cast<std::size_t>(n));
        pos_ += static_cast<std::size_t>(n);
        return s;
    }
    std::string string() {
        const auto b = bytes(u32());
        return std::string(b.begin(), b.end());
    }
    std::map<std::string, std::string> string_map();
    std::span<const std::uint8_t> rest() { return bytes(remaining()); }
    std::size_t remaining() const { return in_.size() - pos_; }
    std::size_t position() const { return pos_; }
    bool ok() const { return ok_; }
    bool at_end() const { return ok_ && pos_ == in_.size(); }

private:
    std::uint64_t get(int n) {
        if (!ok_ || remaining() < static_cast<std::size_t>(n)) {
            ok_ = false;
            return 0;
        }
        std::uint64_t v = 0;
        for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(in_[pos_ + static_cast<std::size_t>(i)]) << (8 * i);
        pos_ += static_cast<std::size_t>(n);
        return v;
    }
    std::span<const std::uint8_t> in_;
    std::size_t pos_ = 0;
    bool ok_ = true;
};

}  // namespace cave
