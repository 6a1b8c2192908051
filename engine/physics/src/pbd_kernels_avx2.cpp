// AVX2 kernels: eight constraints (their particle records loaded and transposed, computed,
// transposed back and stored) or eight consecutive particles at a time, with the remainder left to the scalar kernels. The functions carry the
// target attribute instead of the file being built with -mavx2, so nothing shared with
// the rest of the program (inline library code) is compiled for AVX2 by accident; they
// are only called after the processor said it has AVX2. No FMA: the reference does not
// fuse, and the lanes must give its bits.
#include "pbd_kernels.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#define CAVE_PBD_HAVE_AVX2 1
#include <immintrin.h>

#include <algorithm>
#endif

namespace cave::pbd_detail {

#ifdef CAVE_PBD_HAVE_AVX2

namespace {

#define CAVE_AVX2 __attribute__((target("avx2")))

// Eight particle records (x, y, z, w) to four registers of eight x, eight y, ... : lanes
// 0-3 from records 0-3 and lanes 4-7 from records 4-7, a 4x4 transpose in each half.
struct Eight {
    __m256 x, y, z, w;
};

CAVE_AVX2 inline Eight transpose_in(__m256 r0, __m256 r1, __m256 r2, __m256 r3) {
    const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);  // x0 x1 y0 y1, z0 z1 w0 w1
    const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
    return {_mm256_shuffle_ps(t0, t2, 0x44), _mm256_shuffle_ps(t0, t2, 0xEE), _mm256_shuffle_ps(t1, t3, 0x44), _mm256_shuffle_ps(t1, t3, 0xEE)};
}

CAVE_AVX2 inline void transpose_out(const Eight& e, __m256& r0, __m256& r1, __m256& r2, __m256& r3) {
    const __m256 t0 = _mm256_unpacklo_ps(e.x, e.y), t1 = _mm256_unpackhi_ps(e.x, e.y);  // x0 y0 x1 y1, x2 y2 x3 y3
    const __m256 t2 = _mm256_unpacklo_ps(e.z, e.w), t3 = _mm256_unpackhi_ps(e.z, e.w);
    r0 = _mm256_shuffle_ps(t0, t2, 0x44), r1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    r2 = _mm256_shuffle_ps(t1, t3, 0x44), r3 = _mm256_shuffle_ps(t1, t3, 0xEE);
}

CAVE_AVX2 inline __m256 pair(const float* low, const float* high) {
    return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(low)), _mm_loadu_ps(high), 1);
}

// The records of eight particles named by index[0..7].
CAVE_AVX2 inline Eight load_records(const float* p, const std::uint32_t* index) {
    const auto at = [p, index](int k) { return p + 4 * std::size_t{index[k]}; };
    return transpose_in(pair(at(0), at(4)), pair(at(1), at(5)), pair(at(2), at(6)), pair(at(3), at(7)));
}

// A colour's lanes name distinct particles, so the stores cannot collide. Lanes that were
// not updated store the record they loaded.
// Written out (not a loop over k): the loop kept the four rows on the stack and went
// back for them and the indices after every store.
CAVE_AVX2 inline void store_records(float* p, const std::uint32_t* index, const Eight& e) {
    __m256 r0, r1, r2, r3;
    transpose_out(e, r0, r1, r2, r3);
    const auto at = [p, index](int k) { return p + 4 * std::size_t{index[k]}; };
    float *const p0 = at(0), *const p1 = at(1), *const p2 = at(2), *const p3 = at(3);
    float *const p4 = at(4), *const p5 = at(5), *const p6 = at(6), *const p7 = at(7);
    _mm_storeu_ps(p0, _mm256_castps256_ps128(r0));
    _mm_storeu_ps(p4, _mm256_extractf128_ps(r0, 1));
    _mm_storeu_ps(p1, _mm256_castps256_ps128(r1));
    _mm_storeu_ps(p5, _mm256_extractf128_ps(r1, 1));
    _mm_storeu_ps(p2, _mm256_castps256_ps128(r2));
    _mm_storeu_ps(p6, _mm256_extractf128_ps(r2, 1));
    _mm_storeu_ps(p3, _mm256_castps256_ps128(r3));
    _mm_storeu_ps(p7, _mm256_extractf128_ps(r3, 1));
}

// Eight consecutive particle records from `first`.
CAVE_AVX2 inline Eight load_run(const float* p) {
    return transpose_in(pair(p, p + 16), pair(p + 4, p + 20), pair(p + 8, p + 24), pair(p + 12, p + 28));
}

CAVE_AVX2 inline void store_run(float* p, const Eight& e) {
    __m256 r0, r1, r2, r3;
    transpose_out(e, r0, r1, r2, r3);
    _mm256_storeu_ps(p, _mm256_permute2f128_ps(r0, r1, 0x20));  // records 0, 1
    _mm256_storeu_ps(p + 8, _mm256_permute2f128_ps(r2, r3, 0x20));  // 2, 3
    _mm256_storeu_ps(p + 16, _mm256_permute2f128_ps(r0, r1, 0x31));  // 4, 5
    _mm256_storeu_ps(p + 24, _mm256_permute2f128_ps(r2, r3, 0x31));  // 6, 7
}

CAVE_AVX2 inline __m256 add(__m256 a, __m256 b) { return _mm256_add_ps(a, b); }
CAVE_AVX2 inline __m256 sub(__m256 a, __m256 b) { return _mm256_sub_ps(a, b); }
CAVE_AVX2 inline __m256 mul(__m256 a, __m256 b) { return _mm256_mul_ps(a, b); }
CAVE_AVX2 inline __m256 div(__m256 a, __m256 b) { return _mm256_div_ps(a, b); }
CAVE_AVX2 inline __m256 neg(__m256 a) { return _mm256_xor_ps(a, _mm256_set1_ps(-0.0f)); }
CAVE_AVX2 inline __m256 dot3(__m256 ax, __m256 ay, __m256 az, __m256 bx, __m256 by, __m256 bz) {
    return add(add(mul(ax, bx), mul(ay, by)), mul(az, bz));
}
CAVE_AVX2 inline __m256 select(__m256 mask, __m256 if_true, __m256 if_false) { return _mm256_blendv_ps(if_false, if_true, mask); }
CAVE_AVX2 inline unsigned lanes(__m256 mask) { return static_cast<unsigned>(__builtin_popcount(static_cast<unsigned>(_mm256_movemask_ps(mask)))); }

CAVE_AVX2 std::uint64_t stretch_avx2(const WorkParticles& s, const StretchSoa& c, std::uint32_t begin, std::uint32_t end, float alpha) {
    std::uint64_t skipped = 0;
    const __m256 zero = _mm256_setzero_ps(), tiny = _mm256_set1_ps(degenerate_length), va = _mm256_set1_ps(alpha);
    std::uint32_t i = begin;
    for (; i + 8 <= end; i += 8) {
        const Eight A = load_records(s.p, c.a + i), B = load_records(s.p, c.b + i);
        const __m256 xa = A.x, ya = A.y, za = A.z, wa = A.w, xb = B.x, yb = B.y, zb = B.z, wb = B.w;
        const __m256 w = add(wa, wb);
        const __m256 active = _mm256_cmp_ps(w, zero, _CMP_NEQ_UQ);  // reference: if (w == 0) skip
        const __m256 dx = sub(xa, xb), dy = sub(ya, yb), dz = sub(za, zb);
        const __m256 len = _mm256_sqrt_ps(dot3(dx, dy, dz, dx, dy, dz));
        const __m256 short_edge = _mm256_cmp_ps(len, tiny, _CMP_LT_OQ);
        skipped += lanes(_mm256_and_ps(active, short_edge));
        const __m256 update = _mm256_andnot_ps(short_edge, active);
        if (_mm256_movemask_ps(update) == 0) continue;
        const __m256 inv_len = div(_mm256_set1_ps(1.0f), len);
        const __m256 nx = mul(dx, inv_len), ny = mul(dy, inv_len), nz = mul(dz, inv_len);
        const __m256 C = sub(len, _mm256_loadu_ps(c.rest + i));
        const __m256 lambda = _mm256_loadu_ps(c.lambda + i);
        const __m256 dl = div(sub(neg(C), mul(va, lambda)), add(w, va));
        _mm256_storeu_ps(c.lambda + i, select(update, add(lambda, dl), lambda));
        const __m256 sa = mul(wa, dl), sb = mul(wb, dl);
        store_records(
            s.p, c.a + i,
            {select(update, add(xa, mul(sa, nx)), xa), select(update, add(ya, mul(sa, ny)), ya), select(update, add(za, mul(sa, nz)), za), wa});
        store_records(
            s.p, c.b + i,
            {select(update, sub(xb, mul(sb, nx)), xb), select(update, sub(yb, mul(sb, ny)), yb), select(update, sub(zb, mul(sb, nz)), zb), wb});
    }
    return skipped + scalar_kernels().stretch(s, c, i, end, alpha);
}

CAVE_AVX2 std::uint64_t tetra_avx2(const WorkParticles& s, const TetraSoa& c, std::uint32_t begin, std::uint32_t end, float alpha) {
    std::uint64_t skipped = 0;
    const __m256 tiny = _mm256_set1_ps(degenerate_length * degenerate_length), va = _mm256_set1_ps(alpha), sixth = _mm256_set1_ps(1.0f / 6.0f);
    std::uint32_t i = begin;
    for (; i + 8 <= end; i += 8) {
        __m256 x[4], y[4], z[4], w[4];
        for (int k = 0; k < 4; ++k) {
            const Eight e = load_records(s.p, c.p[k] + i);
            x[k] = e.x, y[k] = e.y, z[k] = e.z, w[k] = e.w;
        }
        const __m256 x21 = sub(x[1], x[0]), y21 = sub(y[1], y[0]), z21 = sub(z[1], z[0]);
        const __m256 x31 = sub(x[2], x[0]), y31 = sub(y[2], y[0]), z31 = sub(z[2], z[0]);
        const __m256 x41 = sub(x[3], x[0]), y41 = sub(y[3], y[0]), z41 = sub(z[3], z[0]);
        __m256 gx[4], gy[4], gz[4];
        gx[1] = mul(sub(mul(y31, z41), mul(y41, z31)), sixth);
        gy[1] = mul(sub(mul(z31, x41), mul(z41, x31)), sixth);
        gz[1] = mul(sub(mul(x31, y41), mul(x41, y31)), sixth);
        gx[2] = mul(sub(mul(y41, z21), mul(y21, z41)), sixth);
        gy[2] = mul(sub(mul(z41, x21), mul(z21, x41)), sixth);
        gz[2] = mul(sub(mul(x41, y21), mul(x21, y41)), sixth);
        const __m256 cx = sub(mul(y21, z31), mul(y31, z21)), cy = sub(mul(z21, x31), mul(z31, x21)), cz = sub(mul(x21, y31), mul(x31, y21));
        gx[3] = mul(cx, sixth), gy[3] = mul(cy, sixth), gz[3] = mul(cz, sixth);
        gx[0] = neg(add(add(gx[1], gx[2]), gx[3]));
        gy[0] = neg(add(add(gy[1], gy[2]), gy[3]));
        gz[0] = neg(add(add(gz[1], gz[2]), gz[3]));
        const __m256 C = sub(mul(dot3(cx, cy, cz, x41, y41, z41), sixth), _mm256_loadu_ps(c.rest + i));
        __m256 denom = _mm256_setzero_ps();
        for (int k = 0; k < 4; ++k) denom = add(denom, mul(w[k], dot3(gx[k], gy[k], gz[k], gx[k], gy[k], gz[k])));
        const __m256 flat = _mm256_cmp_ps(denom, tiny, _CMP_LT_OQ);
        skipped += lanes(flat);
        const __m256 update = _mm256_cmp_ps(denom, tiny, _CMP_NLT_UQ);
        if (_mm256_movemask_ps(update) == 0) continue;
        const __m256 lambda = _mm256_loadu_ps(c.lambda + i);
        const __m256 dl = div(sub(neg(C), mul(va, lambda)), add(denom, va));
        _mm256_storeu_ps(c.lambda + i, select(update, add(lambda, dl), lambda));
        for (int k = 0; k < 4; ++k) {
            const __m256 sk = mul(w[k], dl);
            store_records(s.p, c.p[k] + i,
                          {select(update, add(x[k], mul(sk, gx[k])), x[k]), select(update, add(y[k], mul(sk, gy[k])), y[k]),
                           select(update, add(z[k], mul(sk, gz[k])), z[k]), w[k]});
        }
    }
    return skipped + scalar_kernels().tetra(s, c, i, end, alpha);
}

CAVE_AVX2 void bending_avx2(const WorkParticles& s, const BendingSoa& c, std::uint32_t begin, std::uint32_t end, float alpha) {
    const __m256 va = _mm256_set1_ps(alpha), half = _mm256_set1_ps(0.5f), tiny = _mm256_set1_ps(1e-12f);
    std::uint32_t i = begin;
    for (; i + 8 <= end; i += 8) {
        Eight p[4];
        __m256 k[4];
        for (int j = 0; j < 4; ++j) p[j] = load_records(s.p, c.p[j] + i), k[j] = _mm256_loadu_ps(c.k[j] + i);
        const __m256 vx = add(add(add(mul(k[0], p[0].x), mul(k[1], p[1].x)), mul(k[2], p[2].x)), mul(k[3], p[3].x));
        const __m256 vy = add(add(add(mul(k[0], p[0].y), mul(k[1], p[1].y)), mul(k[2], p[2].y)), mul(k[3], p[3].y));
        const __m256 vz = add(add(add(mul(k[0], p[0].z), mul(k[1], p[1].z)), mul(k[2], p[2].z)), mul(k[3], p[3].z));
        const __m256 vv = dot3(vx, vy, vz, vx, vy, vz);
        const __m256 C = mul(half, vv);
        __m256 wk = _mm256_setzero_ps();
        for (int j = 0; j < 4; ++j) wk = add(wk, mul(p[j].w, mul(k[j], k[j])));
        const __m256 denom = mul(wk, vv);
        const __m256 update = _mm256_cmp_ps(add(denom, va), tiny, _CMP_NLT_UQ);  // reference: skip if denom + alpha < 1e-12
        if (_mm256_movemask_ps(update) == 0) continue;
        const __m256 lambda = _mm256_loadu_ps(c.lambda + i);
        const __m256 dl = div(sub(neg(C), mul(va, lambda)), add(denom, va));
        _mm256_storeu_ps(c.lambda + i, select(update, add(lambda, dl), lambda));
        for (int j = 0; j < 4; ++j) {
            const __m256 sj = mul(mul(p[j].w, dl), k[j]);
            store_records(s.p, c.p[j] + i,
                          {select(update, add(p[j].x, mul(sj, vx)), p[j].x), select(update, add(p[j].y, mul(sj, vy)), p[j].y),
                           select(update, add(p[j].z, mul(sj, vz)), p[j].z), p[j].w});
        }
    }
    scalar_kernels().bending(s, c, i, end, alpha);
}

CAVE_AVX2 void collide_avx2(const WorkParticles& s, std::span<const ColliderSoa> colliders, float margin, std::uint32_t begin, std::uint32_t end,
                            bool last_iteration) {
    // Boxes and cylinders (a fire blanket's stove and pan: few particles) take the scalar
    // kernel's path, which is the reference's to the bit; the vector code knows the rest.
    if (std::any_of(colliders.begin(), colliders.end(), [](const ColliderSoa& c) { return c.kind >= 3; })) {
        scalar_kernels().collide(s, colliders, margin, begin, end, last_iteration);
        return;
    }
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f), tiny = _mm256_set1_ps(1e-9f), vmargin = _mm256_set1_ps(margin);
    std::uint32_t i = begin;
    for (; i + 8 <= end; i += 8) {
        float* run = s.p + 4 * std::size_t{i};
        const Eight e = load_run(run);
        const __m256 movable = _mm256_cmp_ps(e.w, zero, _CMP_NEQ_UQ);  // reference: pinned particles skip
        if (_mm256_movemask_ps(movable) == 0) continue;
        __m256 x = e.x, y = e.y, z = e.z;
        __m256 moved = _mm256_setzero_ps();  // lanes any collider pushed: the rest need no store
        const Eight prev = last_iteration ? load_run(s.prev + 4 * std::size_t{i}) : Eight{};
        for (const ColliderSoa& c : colliders) {
            const __m256 ax = _mm256_set1_ps(c.ax), ay = _mm256_set1_ps(c.ay), az = _mm256_set1_ps(c.az);
            __m256 nx, ny, nz, depth, apply;
            if (c.kind == 0) {
                nx = _mm256_set1_ps(c.bx), ny = _mm256_set1_ps(c.by), nz = _mm256_set1_ps(c.bz);
                depth = sub(vmargin, dot3(sub(x, ax), sub(y, ay), sub(z, az), nx, ny, nz));
                apply = movable;
            } else {
                __m256 cx = ax, cy = ay, cz = az;
                if (c.kind == 2) {
                    const __m256 abx = _mm256_set1_ps(c.abx), aby = _mm256_set1_ps(c.aby), abz = _mm256_set1_ps(c.abz);
                    __m256 t = mul(dot3(sub(x, ax), sub(y, ay), sub(z, az), abx, aby, abz), _mm256_set1_ps(c.inv_ab_len2));
                    // std::clamp(t, 0, 1): (t < 0) ? 0 : (1 < t) ? 1 : t
                    t = select(_mm256_cmp_ps(t, zero, _CMP_LT_OQ), zero, select(_mm256_cmp_ps(one, t, _CMP_LT_OQ), one, t));
                    cx = add(ax, mul(t, abx)), cy = add(ay, mul(t, aby)), cz = add(az, mul(t, abz));
                }
                const __m256 dx = sub(x, cx), dy = sub(y, cy), dz = sub(z, cz);
                const __m256 dd = dot3(dx, dy, dz, dx, dy, dz);
                apply = _mm256_and_ps(movable, _mm256_cmp_ps(dd, _mm256_set1_ps(c.reach2), _CMP_NGE_UQ));
                if (_mm256_movemask_ps(apply) == 0) continue;
                const __m256 len = _mm256_sqrt_ps(dd);
                const __m256 away = _mm256_cmp_ps(len, tiny, _CMP_GT_OQ);
                const __m256 inv_len = div(one, len);
                nx = select(away, mul(dx, inv_len), zero), ny = select(away, mul(dy, inv_len), one), nz = select(away, mul(dz, inv_len), zero);
                depth = sub(_mm256_set1_ps(c.reach), len);
            }
            apply = _mm256_and_ps(apply, _mm256_cmp_ps(depth, zero, _CMP_NLE_UQ));
            if (_mm256_movemask_ps(apply) == 0) continue;
            __m256 mx = add(x, mul(depth, nx)), my = add(y, mul(depth, ny)), mz = add(z, mul(depth, nz));
            if (last_iteration) {
                const __m256 ux = sub(mx, prev.x), uy = sub(my, prev.y), uz = sub(mz, prev.z);
                const __m256 along = dot3(ux, uy, uz, nx, ny, nz);
                const __m256 tx = sub(ux, mul(along, nx)), ty = sub(uy, mul(along, ny)), tz = sub(uz, mul(along, nz));
                const __m256 f = _mm256_set1_ps(c.friction);
                mx = sub(mx, mul(f, tx)), my = sub(my, mul(f, ty)), mz = sub(mz, mul(f, tz));
            }
            x = select(apply, mx, x), y = select(apply, my, y), z = select(apply, mz, z);
            moved = _mm256_or_ps(moved, apply);
        }
        if (_mm256_movemask_ps(moved) != 0) store_run(run, {x, y, z, e.w});
    }
    scalar_kernels().collide(s, colliders, margin, i, end, last_iteration);
}

}  // namespace

const Kernels* avx2_kernels() {
    static const Kernels k{"avx2", stretch_avx2, tetra_avx2, bending_avx2, collide_avx2};
    static const bool supported = __builtin_cpu_supports("avx2");
    return supported ? &k : nullptr;
}

#else

const Kernels* avx2_kernels() { return nullptr; }

#endif

}  // namespace cave::pbd_detail
