#pragma once
// One row of the correction table's lookup (private to devices/depth): what the scalar
// and the AVX2 loops share.
#include <cstdint>

namespace cave::detail {

struct CorrectionRow {
    std::uint16_t* pixels;
    std::uint32_t width;
    const std::int16_t* row0;  // the node row above, [4 mm step][node column]
    const std::int16_t* row1;  // and below
    const std::int32_t* column_node;
    const std::int32_t* column_weight;
    std::int32_t nx, cell, wy0, wy1, lo, hi, base;
    int shift;  // log2(4 cell^2)
};

bool cpu_has_avx2();
// Corrects pixels [0, n) of the row, n a multiple of 8, and returns n (the caller does the rest).
std::uint32_t correct_row_avx2(const CorrectionRow& row);

}  // namespace cave::detail
