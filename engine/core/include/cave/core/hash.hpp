#pragma once
// 64-bit state hashing (FNV-1a) for determinism tests: same simulation, same hash.
//
// FNV-1a is simple, has no platform-dependent parts and is fast enough for the amounts
// of state we hash per test. Values are hashed by their bytes, so hash only types whose
// bytes are all meaningful: no padding, and floats that are never -0/NaN-ambiguous in
// ways that matter (a hash mismatch then points at real divergence).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace cave {

class StateHasher {
public:
    static constexpr std::uint64_t offset_basis = 0xcbf29ce484222325ull;
    static constexpr std::uint64_t prime = 0x100000001b3ull;

    StateHasher& bytes(const void* data, std::size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) {
            hash_ ^= p[i];
            hash_ *= prime;
        }
        return *this;
    }

    template <class T>
    StateHasher& value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>, "hash only plain data");
        return bytes(&v, sizeof(T));
    }

    // A span of POD components, with its length so [a][b] and [ab] differ.
    template <class T>
    StateHasher& span(std::span<const T> values) {
        static_assert(std::is_trivially_copyable_v<T>, "hash only plain data");
        value(static_cast<std::uint64_t>(values.size()));
        return bytes(values.data(), values.size_bytes());
    }

    StateHasher& string(std::string_view s) {
        value(static_cast<std::uint64_t>(s.size()));
        return bytes(s.data(), s.size());
    }

    std::uint64_t digest() const { return hash_; }

private:
    std::uint64_t hash_ = offset_basis;
};

inline std::uint64_t fnv1a64(const void* data, std::size_t size) { return StateHasher{}.bytes(data, size).digest(); }
inline std::uint64_t fnv1a64(std::string_view s) { return fnv1a64(s.data(), s.size()); }

// "0x" and sixteen lower-case hex digits: how summaries and reports print a state hash.
inline std::string hex64(std::uint64_t v) {
    static constexpr char digits[] = "0123456789abcdef";
    std::string text = "0x0000000000000000";
    for (int i = 17; i >= 2; --i, v >>= 4) text[static_cast<std::size_t>(i)] = digits[v & 0xf];
    return text;
}

}  // namespace cave
