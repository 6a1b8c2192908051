#pragma once
// SHA-256 (FIPS 180-4), for identifying files by their content: a training record keeps
// its recording's digest, so a record names exactly the bytes it came from. Streaming:
// update() any number of times, then digest() once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace cave {

class Sha256 {
public:
    Sha256();
    void update(const void* data, std::size_t size);
    void update(std::string_view text) { update(text.data(), text.size()); }
    std::array<std::uint8_t, 32> digest();  // call once
    std::string hex_digest();  // the digest as 64 lower-case hex digits

private:
    void block(const std::uint8_t* p);
    std::array<std::uint32_t, 8> h_;
    std::array<std::uint8_t, 64> buffer_{};
    std::size_t buffered_ = 0;
    std::uint64_t length_ = 0;  // bytes so far
};

std::string sha256_hex(std::string_view bytes);
// A file's digest; throws std::runtime_error naming the file when it cannot be read.
std::string sha256_file_hex(const std::filesystem::path& file);

}  // namespace cave
