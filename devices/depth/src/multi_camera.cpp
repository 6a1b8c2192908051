#include "cave/depth/multi_camera.hpp"

#include <cmath>

namespace cave {

namespace {

// Horn's closed form (1987): with S[r][c] = sum a_r b_c over the centred points, the
// rotation taking a onto b is the unit quaternion of N's largest eigenvalue; found by power
// iteration on N shifted to be positive definite.
glm::dquat best_rotation(const double S[3][3]) {
    const double sxx = S[0][0], sxy = S[0][1], sxz = S[0][2], syx = S[1][0], syy = S[1][1], syz = S[1][2], szx = S[2][0], szy = S[2][1],
                 szz = S[2][2];
    double n[4][4] = {{sxx + syy + szz, syz - szy, szx - sxz, sxy - syx},
                      {syz - szy, sxx - syy - szz, sxy + syx, szx + sxz},
                      {szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy},
                      {sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz}};
    double shift = 0;
    for (auto& row : n)
        for (double v : row) shift += std::abs(v);
    for (int i = 0; i < 4; ++i) n[i][i] += shift;
    double q[4] = {1, 0.1, 0.1, 0.1};  // not orthogonal to any eigenvector in practice
    for (int it = 0; it < 2000; ++it) {
        double next[4] = {0, 0, 0, 0};
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) next[i] += n[i][j] * q[j];
        const double len = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2] + next[3] * next[3]);
        if (len == 0) break;
        for (int i = 0; i < 4; ++i) q[i] = next[i] / len;
    }
    return glm::dquat(q[0], q[1], q[2], q[3]);  // w, x, y, z
}

}  // namespace

std::optional<PoseFit> fit_camera_pose(std::span<const vec3> in_camera, std::span<const vec3> in_cave) {
    const std::size_t n = std::min(in_camera.size(), in_cave.size());
    if (n < 3) return std::nullopt;
    glm::dvec3 ca{0.0}, cb{0.0};
    for (std::size_t i = 0; i < n; ++i) ca += glm::dvec3(in_camera[i]), cb += glm::dvec3(in_cave[i]);
    ca /= static_cast<double>(n), cb /= static_cast<double>(n);
    double S[3][3] = {};
    double spread = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 a = glm::dvec3(in_camera[i]) - ca, b = glm::dvec3(in_cave[i]) - cb;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) S[r][c] += a[r] * b[c];
        spread += glm::dot(a, a);
    }
    if (spread < 1e-12) return std::nullopt;
    const glm::dquat q = best_rotation(S);
    const glm::dmat3 r = glm::mat3_cast(q);
    // Collinear points leave a rotation about their line undetermined: refuse them.
    glm::dvec3 axis{0.0};
    for (std::size_t i = 1; i < n; ++i) {
        const glm::dvec3 d = glm::dvec3(in_camera[i]) - glm::dvec3(in_camera[0]);
        if (glm::length(d) > glm::length(axis)) axis = d;
    }
    double off_line = 0;
    if (glm::length(axis) > 0)
        for (std::size_t i = 0; i < n; ++i)
            off_line = std::max(off_line, glm::length(glm::cross(glm::dvec3(in_camera[i]) - glm::dvec3(in_camera[0]), glm::normalize(axis))));
    if (off_line < 1e-4) return std::nullopt;
    PoseFit fit;
    fit.pose.rotation = mat3(r);
    fit.pose.position = vec3(cb - r * ca);
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 d = r * glm::dvec3(in_camera[i]) + (cb - r * ca) - glm::dvec3(in_cave[i]);
        sum += glm::dot(d, d);
    }
    fit.rms_m = static_cast<float>(std::sqrt(sum / static_cast<double>(n)));
    fit.points = n;
    return fit;
}

CameraPose relative_pose(const CameraPose& a, const CameraPose& b) {
    const mat3 at = glm::transpose(a.rotation);
    return {at * b.rotation, at * (b.position - a.position)};
}

HeadEstimate fuse_heads(std::span<const HeadEstimate> estimates, float agree_m) {
    const HeadEstimate* best = nullptr;
    for (const HeadEstimate& e : estimates)
        if (e.detected && (!best || e.confidence > best->confidence)) best = &e;
    if (!best) {
        for (const HeadEstimate& e : estimates)
            if (!best || e.confidence > best->confidence) best = &e;
        return best ? *best : HeadEstimate{};
    }
    HeadEstimate fused = *best;
    vec3 position{0.0f}, measured{0.0f};
    float weight = 0.0f, confidence = 0.0f;
    std::uint32_t heads = 0;
    for (const HeadEstimate& e : estimates) {
        heads += e.heads_in_view;
        if (!e.detected || glm::distance(e.measured, best->measured) > agree_m) continue;
        const float w = std::max(e.confidence, 1e-3f);
        position += w * e.position, measured += w * e.measured, weight += w;
        confidence = std::max(confidence, e.confidence);
    }
    fused.position = position / weight;
    fused.measured = measured / weight;
    fused.confidence = confidence;
    fused.heads_in_view = heads;
    return fused;
}

}  // namespace cave
