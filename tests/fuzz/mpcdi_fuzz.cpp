// libFuzzer: arbitrary bytes as an MPCDI export's mpcdi.xml (tools/fuzz), beside a small
// valid warp (w.pfm) and alpha map (a.png) it may name: the reader must read it or say what
// is wrong (a ConfigError naming the file and field), and what it reads must correct an image.
#include <cstddef>
#include <cstdint>
#include <fstream>

#include "cave/core/config.hpp"
#include "cave/warp/correction_files.hpp"
#include "fuzz_file.hpp"

namespace {

// The data files the XML may name, written once.
void write_data_files(const std::filesystem::path& dir) {
    cave::FloatImage pfm{2, 2, 3, {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}};
    cave::write_pfm(dir / "w.pfm", pfm);
    // An 8-bit grey 2 x 2 PNG, as bytes (no encoder here): all white.
    static const unsigned char png[] = {0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
                                        0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x00, 0x00, 0x00, 0x00, 0x57, 0xdd, 0x52, 0xf8, 0x00, 0x00, 0x00,
                                        0x0e, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0xf8, 0xff, 0x9f, 0xe1, 0xff, 0x7f, 0x00, 0x0b, 0xfa, 0x03,
                                        0xfd, 0xe0, 0x25, 0x8a, 0x10, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
    std::ofstream(dir / "a.png", std::ios::binary).write(reinterpret_cast<const char*>(png), sizeof png);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::filesystem::path xml = cave::fuzz::write_input("mpcdi.xml", data, size);
    static const bool written = (write_data_files(xml.parent_path()), true);
    (void)written;
    try {
        const auto regions = cave::load_mpcdi(xml);
        cave::ImageRgba8 image{4, 4, std::vector<std::uint8_t>(64, 128)};
        for (const auto& [id, region] : regions) (void)cave::correct_image(region.correction, image, 4, 4);
    } catch (const cave::ConfigError&) {}
    return 0;
}
