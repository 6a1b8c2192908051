#pragma once
#include <atomic>
#include <cstdint>
#include <string_view>

namespace cave {

// Readable type names for messages, from the compiler's function signature.
template <class T>
constexpr std::string_view type_name() {
    std::string_view s = __PRETTY_FUNCTION__;
    const auto start = s.find("T = ") + 4;
    const auto end = s.find_first_of(";]", start);
    return s.substr(start, end - start);
}

namespace detail {
inline std::atomic<std::uint32_t> next_type_id{0};
}

// Dense small integers per type, used to index component pools and resources.
template <class T>
std::uint32_t type_id() {
    static const std::uint32_t id = detail::next_type_id.fetch_add(1);
    return id;
}

}  // namespace cave
