// The correction table's inner loop with AVX2 (8 pixels at a time, two gathers each: a
// 32-bit load at a node pair reads both nodes' 16-bit values). The same integer arithmetic
// as the scalar loop, so the results are the same bit for bit; chosen at run time.
#include "correction_row.hpp"

#include <immintrin.h>

namespace cave::detail {

bool cpu_has_avx2() {
    static const bool has = __builtin_cpu_supports("avx2");
    return has;
}

__attribute__((target("avx2"))) std::uint32_t correct_row_avx2(const CorrectionRow& r) {
    const __m256i lo_minus_1 = _mm256_set1_epi32(r.lo - 1), hi = _mm256_set1_epi32(r.hi), base = _mm256_set1_epi32(r.base);
    const __m256i nx = _mm256_set1_epi32(r.nx), c = _mm256_set1_epi32(r.cell), wy0 = _mm256_set1_epi32(r.wy0), wy1 = _mm256_set1_epi32(r.wy1);
    const __m256i half = _mm256_set1_epi32(1 << (r.shift - 1)), one = _mm256_set1_epi32(1), top = _mm256_set1_epi32(65535);
    const auto* row0 = reinterpret_cast<const int*>(r.row0);
    const auto* row1 = reinterpret_cast<const int*>(r.row1);
    std::uint32_t u = 0;
    for (; u + 8 <= r.width; u += 8) {
        const __m256i d = _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(r.pixels + u)));
        const __m256i valid = _mm256_and_si256(_mm256_cmpgt_epi32(d, lo_minus_1), _mm256_cmpgt_epi32(hi, d));
        if (_mm256_testz_si256(valid, valid)) continue;
        const __m256i node = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.column_node + u));
        const __m256i fx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r.column_weight + u));
        // Invalid pixels gather from index 0 (always inside the table).
        const __m256i k = _mm256_srai_epi32(_mm256_sub_epi32(d, base), 2);
        const __m256i a = _mm256_and_si256(_mm256_add_epi32(_mm256_mullo_epi32(k, nx), node), valid);
        const __m256i g0 = _mm256_i32gather_epi32(row0, a, 2), g1 = _mm256_i32gather_epi32(row1, a, 2);
        const __m256i left0 = _mm256_srai_epi32(_mm256_slli_epi32(g0, 16), 16), right0 = _mm256_srai_epi32(g0, 16);
        const __m256i left1 = _mm256_srai_epi32(_mm256_slli_epi32(g1, 16), 16), right1 = _mm256_srai_epi32(g1, 16);
        const __m256i wx0 = _mm256_sub_epi32(c, fx);
        const __m256i top_row = _mm256_add_epi32(_mm256_mullo_epi32(left0, wx0), _mm256_mullo_epi32(right0, fx));
        const __m256i bottom_row = _mm256_add_epi32(_mm256_mullo_epi32(left1, wx0), _mm256_mullo_epi32(right1, fx));
        const __m256i q = _mm256_add_epi32(_mm256_mullo_epi32(top_row, wy0), _mm256_mullo_epi32(bottom_row, wy1));
        const __m256i correction = _mm256_srai_epi32(_mm256_add_epi32(q, half), r.shift);
        const __m256i corrected = _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(d, correction), one), top);
        const __m256i out = _mm256_blendv_epi8(d, corrected, valid);
        const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi32(out, out), 0x08);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(r.pixels + u), _mm256_castsi256_si128(packed));
    }
    return u;
}

}  // namespace cave::detail
