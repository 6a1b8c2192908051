// Scalar kernels over the solver's structure-of-arrays state: the fallback on processors
// without AVX2, the tails of the vector kernels, and the kernels for sets whose
// constraints repeat a particle. Each line mirrors the serial reference in pbd.cpp.
#include <algorithm>
#include <cmath>

#include "collider_contact.hpp"
#include "pbd_kernels.hpp"

namespace cave::pbd_detail {

namespace {

std::uint64_t stretch(const WorkParticles& s, const StretchSoa& c, std::uint32_t begin, std::uint32_t end, float alpha) {
    std::uint64_t skipped = 0;
    for (std::uint32_t i = begin; i < end; ++i) {
        const std::uint32_t a = c.a[i], b = c.b[i];
        float* pa = s.p + 4 * std::size_t{a};
        float* pb = s.p + 4 * std::size_t{b};
        const float wa = pa[3], wb = pb[3], w = wa + wb;
        if (w == 0.0f) continue;
        const float dx = pa[0] - pb[0], dy = pa[1] - pb[1], dz = pa[2] - pb[2];
        const float len = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (len < degenerate_length) {
            ++skipped;
            continue;
        }
        const float inv_len = 1.0f / len;
        const float nx = dx * inv_len, ny = dy * inv_len, nz = dz * inv_len;
        const float C = len - c.rest[i];
        const float dl = (-C - alpha * c.lambda[i]) / (w + alpha);
        c.lambda[i] += dl;
        const float sa = wa * dl, sb = wb * dl;
        pa[0] += sa * nx;
        pa[1] += sa * ny;
        pa[2] += sa * nz;
        pb[0] -= sb * nx;
        pb[1] -= sb * ny;
        pb[2] -= sb * nz;
    }
    return skipped;
}

std::uint64_t tetra(const WorkParticles& s, const TetraSoa& c, std::uint32_t begin, std::uint32_t end, float alpha) {
    std::uint64_t skipped = 0;
    const float tiny = degenerate_length * degenerate_length;
    for (std::uint32_t i = begin; i < end; ++i) {
        float* q[4];
        for (int k = 0; k < 4; ++k) q[k] = s.p + 4 * std::size_t{c.p[k][i]};
        const float x1 = q[0][0], y1 = q[0][1], z1 = q[0][2];
        const float x21 = q[1][0] - x1, y21 = q[1][1] - y1, z21 = q[1][2] - z1;
        const float x31 = q[2][0] - x1, y31 = q[2][1] - y1, z31 = q[2][2] - z1;
        const float x41 = q[3][0] - x1, y41 = q[3][1] - y1, z41 = q[3][2] - z1;
        // glm::cross(u, v) = (u.y v.z - v.y u.z, u.z v.x - v.z u.x, u.x v.y - v.x u.y)
        float gx[4], gy[4], gz[4];
        constexpr float sixth = 1.0f / 6.0f;
        gx[1] = (y31 * z41 - y41 * z31) * sixth, gy[1] = (z31 * x41 - z41 * x31) * sixth, gz[1] = (x31 * y41 - x41 * y31) * sixth;
        gx[2] = (y41 * z21 - y21 * z41) * sixth, gy[2] = (z41 * x21 - z21 * x41) * sixth, gz[2] = (x41 * y21 - x21 * y41) * sixth;
        const float cx = y21 * z31 - y31 * z21, cy = z21 * x31 - z31 * x21, cz = x21 * y31 - x31 * y21;
        gx[3] = cx * sixth, gy[3] = cy * sixth, gz[3] = cz * sixth;
        gx[0] = -(gx[1] + gx[2] + gx[3]), gy[0] = -(gy[1] + gy[2] + gy[3]), gz[0] = -(gz[1] + gz[2] + gz[3]);
        const float C = (cx * x41 + cy * y41 + cz * z41) * sixth - c.rest[i];
        float denom = 0;
        for (int k = 0; k < 4; ++k) denom += q[k][3] * (gx[k] * gx[k] + gy[k] * gy[k] + gz[k] * gz[k]);
        if (denom < tiny) {
            ++skipped;
            continue;
        }
        const float dl = (-C - alpha * c.lambda[i]) / (denom + alpha);
        c.lambda[i] += dl;
        for (int k = 0; k < 4; ++k) {
            const float sk = q[k][3] * dl;
            q[k][0] += sk * gx[k];
            q[k][1] += sk * gy[k];
            q[k][2] += sk * gz[k];
        }
    }
    return skipped;
}

void collide(const WorkParticles& s, std::span<const ColliderSoa> colliders, float margin, std::uint32_t begin, std::uint32_t end,
             bool last_iteration) {
    for (std::uint32_t i = begin; i < end; ++i) {
        float* pi = s.p + 4 * std::size_t{i};
        const float* prev = s.prev + 4 * std::size_t{i};
        if (pi[3] == 0.0f) continue;
        float x = pi[0], y = pi[1], z = pi[2];
        for (const ColliderSoa& c : colliders) {
            float nx, ny, nz, depth;
            if (c.kind == 0) {
                nx = c.bx, ny = c.by, nz = c.bz;
                depth = margin - ((x - c.ax) * c.bx + (y - c.ay) * c.by + (z - c.az) * c.bz);
            } else if (c.kind >= 3) {
                const vec3 a(c.ax, c.ay, c.az), b(c.bx, c.by, c.bz);
                const Contact k = c.kind == 3 ? box_contact(vec3(x, y, z), a, b, margin) : cylinder_contact(vec3(x, y, z), a, b, c.radius, margin);
                nx = k.normal.x, ny = k.normal.y, nz = k.normal.z;
                depth = k.depth;
            } else {
                float cx = c.ax, cy = c.ay, cz = c.az;
                if (c.kind == 2) {
                    const float t = std::clamp(((x - c.ax) * c.abx + (y - c.ay) * c.aby + (z - c.az) * c.abz) * c.inv_ab_len2, 0.0f, 1.0f);
                    cx = c.ax + t * c.abx, cy = c.ay + t * c.aby, cz = c.az + t * c.abz;
                }
                const float dx = x - cx, dy = y - cy, dz = z - cz;
                const float dd = dx * dx + dy * dy + dz * dz;
                if (dd >= c.reach2) continue;
                const float len = std::sqrt(dd);
                if (len > 1e-9f) {
                    const float inv_len = 1.0f / len;
                    nx = dx * inv_len, ny = dy * inv_len, nz = dz * inv_len;
                } else {
                    nx = 0.0f, ny = 1.0f, nz = 0.0f;
                }
                depth = c.reach - len;
            }
            if (depth <= 0) continue;
            x += depth * nx, y += depth * ny, z += depth * nz;
            if (last_iteration) {
                const float mx = x - prev[0], my = y - prev[1], mz = z - prev[2];
                const float along = mx * nx + my * ny + mz * nz;
                const float tx = mx - along * nx, ty = my - along * ny, tz = mz - along * nz;
                x -= c.friction * tx, y -= c.friction * ty, z -= c.friction * tz;
            }
        }
        pi[0] = x, pi[1] = y, pi[2] = z;
    }
}

// Named scalars, not float p[4] / k[4] arrays: the compiler paired the arrays' 4-byte
// stores into 8-byte reloads, which the processor cannot forward from the stores -- a
// stall per constraint that made this kernel 2.5x slower than the serial reference.
void bending(const WorkParticles& s, const BendingSoa& c, std::uint32_t begin, std::uint32_t end, float alpha) {
    for (std::uint32_t i = begin; i < end; ++i) {
        float* const p0 = s.p + 4 * std::size_t{c.p[0][i]};
        float* const p1 = s.p + 4 * std::size_t{c.p[1][i]};
        float* const p2 = s.p + 4 * std::size_t{c.p[2][i]};
        float* const p3 = s.p + 4 * std::size_t{c.p[3][i]};
        const float k0 = c.k[0][i], k1 = c.k[1][i], k2 = c.k[2][i], k3 = c.k[3][i];
        const float vx = k0 * p0[0] + k1 * p1[0] + k2 * p2[0] + k3 * p3[0];
        const float vy = k0 * p0[1] + k1 * p1[1] + k2 * p2[1] + k3 * p3[1];
        const float vz = k0 * p0[2] + k1 * p1[2] + k2 * p2[2] + k3 * p3[2];
        const float vv = vx * vx + vy * vy + vz * vz;
        const float C = 0.5f * vv;
        const float w0 = p0[3], w1 = p1[3], w2 = p2[3], w3 = p3[3];
        float wk = 0;
        wk += w0 * (k0 * k0);
        wk += w1 * (k1 * k1);
        wk += w2 * (k2 * k2);
        wk += w3 * (k3 * k3);
        const float denom = wk * vv;
        if (denom + alpha < 1e-12f) continue;
        const float dl = (-C - alpha * c.lambda[i]) / (denom + alpha);
        c.lambda[i] += dl;
        const auto move = [vx, vy, vz](float* p, float sj) {
            p[0] += sj * vx;
            p[1] += sj * vy;
            p[2] += sj * vz;
        };
        move(p0, (w0 * dl) * k0);
        move(p1, (w1 * dl) * k1);
        move(p2, (w2 * dl) * k2);
        move(p3, (w3 * dl) * k3);
    }
}

}  // namespace

const Kernels& scalar_kernels() {
    static const Kernels k{"scalar", stretch, tetra, bending, collide};
    return k;
}

}  // namespace cave::pbd_detail
