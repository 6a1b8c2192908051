#include "cave/wiimote/aim.hpp"

#include <cmath>
#include <array>

namespace cave::wiimote {

namespace {

constexpr float deg_to_rad = 0.0174532925199432958f;

float angle_between(vec3 a, vec3 b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); }

// Cyclic Jacobi on a symmetric 4x4 matrix: returns the eigenvector of the largest
// eigenvalue. 4x4 converges in a handful of sweeps; done in double for the small angles.
std::array<double, 4> largest_eigenvector(std::array<std::array<double, 4>, 4> a) {
    std::array<std::array<double, 4>, 4> v{};
    for (int i = 0; i < 4; ++i) v[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] = 1.0;
    for (int sweep = 0; sweep < 30; ++sweep) {
        double off = 0;
        for (std::size_t p = 0; p < 4; ++p)
            for (std::size_t q = p + 1; q < 4; ++q) off += a[p][q] * a[p][q];
        if (off < 1e-24) break;
        for (std::size_t p = 0; p < 4; ++p) {
            for (std::size_t q = p + 1; q < 4; ++q) {
                if (std::fabs(a[p][q]) < 1e-300) continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (std::size_t k = 0; k < 4; ++k) {  // a = J^T a J
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (std::size_t k = 0; k < 4; ++k) {
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for (std::size_t k = 0; k < 4; ++k) {
                    const double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
        }
    }
    std::size_t best = 0;
    for (std::size_t i = 1; i < 4; ++i)
        if (a[i][i] > a[best][best]) best = i;
    return {v[0][best], v[1][best], v[2][best], v[3][best]};
}

}  // namespace

quat shortest_arc(vec3 from, vec3 to) {
    const vec3 axis = glm::cross(from, to);
    const float len = glm::length(axis);
    if (len < 1e-9f) return quat(1, 0, 0, 0);
    return glm::angleAxis(angle_between(from, to), axis / len);
}

float IrCamera::focal() const { return 0.5f * width / std::tan(0.5f * hfov_deg * deg_to_rad); }

std::optional<vec2> IrCamera::project(vec3 d) const {
    if (d.y <= 1e-6f) return std::nullopt;
    const float f = focal();
    const vec2 p{cx + f * d.x / d.y, cy - f * d.z / d.y};
    if (p.x < 0 || p.y < 0 || p.x > width - 1 || p.y > height - 1) return std::nullopt;
    return p;
}

vec3 IrCamera::unproject(vec2 p) const {
    const float f = focal();
    return glm::normalize(vec3((p.x - cx) / f, 1.0f, -(p.y - cy) / f));
}

quat AimEstimate::pose_orientation() const { return body_to_cave * glm::angleAxis(90.0f * deg_to_rad, vec3(1, 0, 0)); }

quat solve_rotation(std::span<const vec3> source, std::span<const vec3> target, std::span<const float> weights) {
    double s[3][3] = {};  // s[a][b] = sum w * source_a * target_b
    for (std::size_t i = 0; i < source.size(); ++i)
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                s[a][b] += static_cast<double>(weights[i]) * static_cast<double>(source[i][a]) * static_cast<double>(target[i][b]);
    const double sxx = s[0][0], sxy = s[0][1], sxz = s[0][2], syx = s[1][0], syy = s[1][1], syz = s[1][2], szx = s[2][0], szy = s[2][1],
                 szz = s[2][2];
    const std::array<std::array<double, 4>, 4> n{{
        {sxx + syy + szz, syz - szy, szx - sxz, sxy - syx},
        {syz - szy, sxx - syy - szz, sxy + syx, szx + sxz},
        {szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy},
        {sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz},
    }};
    const auto e = largest_eigenvector(n);  // (w, x, y, z)
    return glm::normalize(quat(static_cast<float>(e[0]), static_cast<float>(e[1]), static_cast<float>(e[2]), static_cast<float>(e[3])));
}

AimSolver::AimSolver(AimConfig config) : config_(std::move(config)) {}

AimEstimate AimSolver::finish(quat r, std::span<const vec3> bodies, std::span<const int> match) {
    AimEstimate e;
    e.valid = true;
    e.body_to_cave = r;
    e.origin = config_.remote_position;
    e.direction = glm::normalize(r * vec3(0, 1, 0));
    e.dots_used = static_cast<int>(bodies.size());
    float sum = 0;
    for (std::size_t k = 0; k < bodies.size(); ++k) {
        const vec3 w = glm::normalize(config_.emitters[static_cast<std::size_t>(match[k])] - config_.remote_position);
        const float a = angle_between(r * bodies[k], w) / deg_to_rad;
        sum += a * a;
    }
    e.rms_error_deg = bodies.empty() ? 0.0f : std::sqrt(sum / static_cast<float>(bodies.size()));
    last_ = e;
    return e;
}

AimEstimate AimSolver::solve(std::span<const IrDot> dots, std::optional<vec3> accel_g) {
    // Runs 100 times a second on the device thread: fixed-size scratch, no allocation.
    constexpr std::size_t max_dots = 4, max_emitters = 8;  // the camera tracks 4; configs allow 8
    const std::size_t n = std::min(dots.size(), max_dots);
    const std::size_t m = std::min(config_.emitters.size(), max_emitters);
    if (n == 0 || m == 0) return {};
    std::array<vec3, max_dots> bodies{};
    for (std::size_t k = 0; k < n; ++k) bodies[k] = config_.camera.unproject({dots[k].x, dots[k].y});
    std::array<vec3, max_emitters> world{};
    for (std::size_t j = 0; j < m; ++j) world[j] = glm::normalize(config_.emitters[j] - config_.remote_position);
    const vec3 up(0, 1, 0);
    const bool have_gravity = accel_g && glm::length(*accel_g) > 0.3f;
    const vec3 gravity_body = have_gravity ? glm::normalize(*accel_g) : vec3(0, 0, 1);
    const float max_err = config_.max_dot_error_deg * deg_to_rad;

    float best_cost = 1e30f;
    quat best_r{1, 0, 0, 0};
    std::array<int, max_dots> match{}, best_match{};
    bool found = false;
    std::array<bool, max_emitters> used{};
    const auto evaluate = [&]() {
        quat r;
        if (n == 1 && last_.valid) {
            // One dot left: keep the previous roll, turn by the least that moves the dot onto its emitter.
            r = shortest_arc(last_.body_to_cave * bodies[0], world[static_cast<std::size_t>(match[0])]) * last_.body_to_cave;
        } else {
            std::array<vec3, max_dots + 1> src{}, dst{};
            std::array<float, max_dots + 1> w{};
            std::size_t pairs = 0;
            for (std::size_t k = 0; k < n; ++k, ++pairs)
                src[pairs] = bodies[k], dst[pairs] = world[static_cast<std::size_t>(match[k])], w[pairs] = 1.0f;
            if (have_gravity) src[pairs] = gravity_body, dst[pairs] = up, w[pairs++] = n == 1 ? 1.0f : config_.gravity_weight;
            if (pairs < 2) return;
            r = solve_rotation(std::span(src).first(pairs), std::span(dst).first(pairs), std::span(w).first(pairs));
        }
        float cost = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const float a = angle_between(r * bodies[k], world[static_cast<std::size_t>(match[k])]);
            if (a > max_err) return;
            cost += a * a;
        }
        if (have_gravity) cost += config_.gravity_weight * glm::dot(r * gravity_body - up, r * gravity_body - up);
        if (last_.valid) {
            const float turn =
                angle_between(r * vec3(0, 1, 0), last_.direction) + angle_between(r * vec3(0, 0, 1), last_.body_to_cave * vec3(0, 0, 1));
            cost += 0.01f * turn * turn;
        }
        if (cost < best_cost) best_cost = cost, best_r = r, best_match = match, found = true;
    };
    // Every assignment of the dots to distinct emitters.
    const auto assign = [&](const auto& self, std::size_t k) -> void {
        if (k == n) return evaluate();
        for (std::size_t j = 0; j < m; ++j) {
            if (used[j]) continue;
            used[j] = true, match[k] = static_cast<int>(j);
            self(self, k + 1);
            used[j] = false;
        }
    };
    assign(assign, 0);
    if (!found) return {};
    return finish(best_r, std::span(bodies).first(n), std::span(best_match).first(n));
}

}  // namespace cave::wiimote
