#pragma once
// Base64 (RFC 4648, the standard alphabet, padded): how binary rides in JSON -- a report's
// embedded PNGs, a Foxglove RawImage's pixels.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace cave {

std::string base64(std::span<const std::uint8_t> bytes);
inline std::string base64(std::string_view bytes) {
    return base64(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
}

}  // namespace cave
