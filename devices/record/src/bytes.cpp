#include "cave/record/bytes.hpp"

namespace cave {

void ByteWriter::string_map(const std::map<std::string, std::string>& m) {
    std::uint32_t length = 0;
    for (const auto& [k, v] : m) length += static_cast<std::uint32_t>(8 + k.size() + v.size());
    u32(length);
    for (const auto& [k, v] : m) {
        string(k);
        string(v);
    }
}

std::map<std::string, std::string> ByteReader::string_map() {
    std::map<std::string, std::string> m;
    ByteReader inner(bytes(u32()));
    while (ok_ && inner.ok() && inner.remaining() > 0) {
        std::string k = inner.string();
        std::string v = inner.string();
        if (!inner.ok()) break;
        m.emplace(std::move(k), std::move(v));
    }
    if (!inner.ok()) ok_ = false;
    return m;
}

}  // namespace cave
