#include "cave/record/chunk_codec.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <string>

namespace cave {

namespace {

constexpr std::uint64_t max_chunk_uncompressed = 1ull << 30;  // refuse allocation bombs

// The whole of `frame` as one LZ4 frame into exactly `out`; false when it is not one, ends
// early, holds more, or does not fill `out`.
bool decompress_lz4_frame(std::span<const std::uint8_t> frame, std::span<std::uint8_t> out) {
    LZ4F_dctx* dctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) return false;
    std::size_t in_pos = 0, out_pos = 0, hint = 1;
    while (hint != 0 && in_pos < frame.size()) {
        std::size_t in_size = frame.size() - in_pos, out_size = out.size() - out_pos;
        hint = LZ4F_decompress(dctx, out.data() + out_pos, &out_size, frame.data() + in_pos, &in_size, nullptr);
        if (LZ4F_isError(hint) || (in_size == 0 && out_size == 0)) break;
        in_pos += in_size;
        out_pos += out_size;
    }
    LZ4F_freeDecompressionContext(dctx);
    return !LZ4F_isError(hint) && hint == 0 && in_pos == frame.size() && out_pos == out.size();
}

}  // namespace

void compress_chunk(Compression c, std::span<const std::uint8_t> records, std::vector<std::uint8_t>& out, int zstd_level) {
    switch (c) {
        case Compression::none: out.assign(records.begin(), records.end()); return;
        case Compression::zstd: {
            out.resize(ZSTD_compressBound(records.size()));
            const std::size_t n = ZSTD_compress(out.data(), out.size(), records.data(), records.size(), zstd_level);
            if (ZSTD_isError(n)) throw RecordError(std::string("zstd: ") + ZSTD_getErrorName(n));
            out.resize(n);
            return;
        }
        case Compression::lz4: {
            // The content size in the frame header: readers size their buffer by it.
            LZ4F_preferences_t prefs{};
            prefs.frameInfo.contentSize = records.size();
            prefs.frameInfo.blockSizeID = LZ4F_max4MB;
            out.resize(LZ4F_compressFrameBound(records.size(), &prefs));
            const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), records.data(), records.size(), &prefs);
            if (LZ4F_isError(n)) throw RecordError(std::string("lz4: ") + LZ4F_getErrorName(n));
            out.resize(n);
            return;
        }
    }
}

bool decompress_chunk(std::string_view compression, std::span<const std::uint8_t> body, std::uint64_t uncompressed_size,
                      std::vector<std::uint8_t>& out) {
    if (uncompressed_size > max_chunk_uncompressed) return false;
    if (compression.empty()) {
        if (body.size() != uncompressed_size) return false;
        out.assign(body.begin(), body.end());
        return true;
    }
    if (compression == "zstd") {
        // zstd's best case (RLE blocks) is about 1:43000: a bigger claim is a lie.
        if (uncompressed_size > body.size() * 65536 + 4096) return false;
        out.resize(static_cast<std::size_t>(uncompressed_size));
        const std::size_t n = ZSTD_decompress(out.data(), out.size(), body.data(), body.size());
        return !ZSTD_isError(n) && n == uncompressed_size;
    }
    if (compression == "lz4") {
        if (uncompressed_size > body.size() * 256 + 4096) return false;
        out.resize(static_cast<std::size_t>(uncompressed_size));
        return decompress_lz4_frame(body, out);
    }
    return false;  // unknown: not built in
}

}  // namespace cave
