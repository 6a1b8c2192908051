#pragma once
// Four floats (or ints) handled as one value: GCC/Clang vector types, so the code reads as
// arithmetic and compiles to SSE2 on x86-64 (NEON on ARM, plain loops elsewhere).
//
// Every operation used on them -- + - * /, square root, compare, select -- is correctly
// rounded lane by lane exactly as the scalar operation is, so code written in lanes gives
// the same bits as the same expressions written for one float (no fused multiply-add: the
// project builds with -ffp-contract=off, and nothing here asks for one).
#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace cave::lanes {

constexpr int width = 4;
using Floats = float __attribute__((vector_size(4 * width)));
using Ints = std::int32_t __attribute__((vector_size(4 * width)));  // a comparison's result: -1 (true) or 0

inline Floats sqrt(Floats x) {
#if defined(__SSE2__)
    return std::bit_cast<Floats>(_mm_sqrt_ps(std::bit_cast<__m128>(x)));
#else
    for (int l = 0; l < width; ++l) x[l] = std::sqrt(x[l]);
    return x;
#endif
}

inline Floats abs(Floats x) { return std::bit_cast<Floats>(std::bit_cast<Ints>(x) & 0x7fffffff); }

// Lane by lane: mask ? a : b (mask lanes are all ones or all zeros, as comparisons give).
inline Floats select(Ints mask, Floats a, Floats b) { return mask ? a : b; }

}  // namespace cave::lanes
