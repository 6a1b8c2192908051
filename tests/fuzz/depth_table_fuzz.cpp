// libFuzzer: arbitrary bytes as a depth-correction table file, CAVEDLT1 or CAVEDLT2
// (tools/fuzz): load() must read it or throw std::runtime_error naming the file; a table
// it reads must correct a pixel without trouble.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cave/depth/correction_table.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto file = cave::fuzz::write_input("table.dlt", data, size);
    try {
        const cave::DepthCorrectionTable table = cave::DepthCorrectionTable::load(file);
        const auto& layout = table.layout();
        (void)table.correction_mm(0.5f * static_cast<float>(layout.width), 0.5f * static_cast<float>(layout.height), 1500.0f);
        (void)table.coverage();
        if (std::uint64_t{layout.width} * layout.height <= (1u << 20)) {
            std::vector<std::uint16_t> frame(std::size_t{layout.width} * layout.height, 1500);
            table.apply(frame);
        }
    } catch (const std::runtime_error&) {}
    return 0;
}
