#pragma once
// CRC-32 as MCAP uses it (IEEE 802.3, reflected polynomial 0xEDB88320, init and final
// xor 0xFFFFFFFF: the zlib/PNG CRC). Incremental: crc32_update(crc32_update(0, a), b)
// equals crc32 of a followed by b.
#include <cstddef>
#include <cstdint>
#include <span>

namespace cave {

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> bytes);
inline std::uint32_t crc32(std::span<const std::uint8_t> bytes) { return crc32_update(0, bytes); }

}  // namespace cave
