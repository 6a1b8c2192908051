#include "cave/physics/pbd.hpp"

#include "collider_contact.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "cave/core/hash.hpp"
#include "pbd_parallel.hpp"

namespace cave {

namespace {

constexpr float degenerate = 1e-9f;

float cot_between(vec3 u, vec3 v) {
    const float s = glm::length(glm::cross(u, v));
    return s < 1e-12f ? 0.0f : glm::dot(u, v) / s;
}

// Colours each stage's constraints on their own, the stages' colours one after another.
Colouring colour_by_stage(std::span<const std::uint32_t> particles, std::uint32_t arity, std::uint32_t particle_count, ColouringOrder order,
                          const pbd_detail::Partition& partition, std::array<std::uint32_t, 4>& stage_colour_start) {
    const std::size_t n = particles.size() / arity;
    std::vector<std::uint32_t> stage(n);
    bool staged = false;
    for (std::size_t c = 0; c < n; ++c) {
        stage[c] = partition.place(&particles[c * arity], arity).stage;
        staged = staged || stage[c] != 0;
    }
    Colouring all;
    if (!staged) {  // the common case: one colouring of the whole set
        all = colour_constraints(particles, arity, particle_count, order);
        stage_colour_start = {0, all.colours, all.colours, all.colours};
        return all;
    }
    all.colour.assign(n, 0);
    stage_colour_start[0] = 0;
    for (std::uint32_t s = 0; s < 3; ++s) {
        std::vector<std::uint32_t> subset, members;
        for (std::size_t c = 0; c < n; ++c) {
            if (stage[c] != s) continue;
            members.push_back(static_cast<std::uint32_t>(c));
            subset.insert(subset.end(), particles.begin() + static_cast<std::ptrdiff_t>(c * arity),
                          particles.begin() + static_cast<std::ptrdiff_t>((c + 1) * arity));
        }
        const Colouring part = colour_constraints(subset, arity, particle_count, order);
        for (std::size_t i = 0; i < members.size(); ++i) all.colour[members[i]] = all.colours + part.colour[i];
        all.colours += part.colours;
        stage_colour_start[s + 1] = all.colours;
    }
    return all;
}

// Reorders a set's per-constraint arrays by colour (stable within a colour).
template <class Set>
void reorder_by_colour(Set& set, std::uint32_t arity, std::uint32_t particle_count, ColouringOrder order, const pbd_detail::Partition& partition) {
    const Colouring c = colour_by_stage(set.particles, arity, particle_count, order, partition, set.stage_colour_start);
    const std::size_t n = c.colour.size();
    std::vector<std::uint32_t> perm(n);
    std::iota(perm.begin(), perm.end(), 0u);
    // By colour, and within a colour by the lowest particle index: particles are laid out
    // in space order by the generators, so a thread's contiguous chunk of a colour touches
    // one region and two threads seldom write particles on one cache line.
    std::vector<std::uint32_t> lowest(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t m = set.particles[i * arity];
        for (std::uint32_t k = 1; k < arity; ++k) m = std::min(m, set.particles[i * arity + k]);
        lowest[i] = m;
    }
    std::stable_sort(perm.begin(), perm.end(), [&](std::uint32_t a, std::uint32_t b) {
        if (c.colour[a] != c.colour[b]) return c.colour[a] < c.colour[b];
        return lowest[a] < lowest[b];
    });
    std::vector<std::uint32_t> particles(set.particles.size());
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t k = 0; k < arity; ++k) particles[i * arity + k] = set.particles[perm[i] * arity + k];
    set.particles = std::move(particles);
    if constexpr (requires { set.rest; }) {
        std::vector<float> rest(n);
        for (std::size_t i = 0; i < n; ++i) rest[i] = set.rest[perm[i]];
        set.rest = std::move(rest);
    }
    if constexpr (requires { set.k; }) {
        std::vector<std::array<float, 4>> k(n);
        for (std::size_t i = 0; i < n; ++i) k[i] = set.k[perm[i]];
        set.k = std::move(k);
    }
    set.colour_start.assign(c.colours + 1u, 0);
    for (std::uint32_t col : c.colour) ++set.colour_start[col + 1u];
    for (std::size_t k = 1; k < set.colour_start.size(); ++k) set.colour_start[k] += set.colour_start[k - 1];
}

}  // namespace

PbdSystem::PbdSystem() = default;
PbdSystem::~PbdSystem() = default;
PbdSystem::PbdSystem(PbdSystem&&) noexcept = default;
PbdSystem& PbdSystem::operator=(PbdSystem&&) noexcept = default;

std::uint32_t Particles::add(vec3 p, float inv_m) {
    position.push_back(p);
    previous.push_back(p);
    velocity.push_back(vec3(0.0f));
    force.push_back(vec3(0.0f));
    inv_mass.push_back(inv_m);
    return static_cast<std::uint32_t>(position.size() - 1);
}

void PbdSystem::add_stretch(std::uint32_t a, std::uint32_t b) {
    stretch.particles.push_back(a);
    stretch.particles.push_back(b);
    stretch.rest.push_back(glm::length(particles.position.at(a) - particles.position.at(b)));
    finalized_ = false;
}

void PbdSystem::add_bending(std::uint32_t e0, std::uint32_t e1, std::uint32_t o0, std::uint32_t o1) {
    const vec3 x0 = particles.position.at(e0), x1 = particles.position.at(e1), x2 = particles.position.at(o0), x3 = particles.position.at(o1);
    // Bergou et al.: K from the cotangents of the angles at the edge's ends in both
    // triangles; Q = 3 / (A0 + A1) K K^T, positive semi-definite, zero energy when flat.
    const vec3 e_edge = x1 - x0, e02 = x2 - x0, e03 = x3 - x0, e12 = x2 - x1, e13 = x3 - x1;
    const float c01 = cot_between(e_edge, e02), c02 = cot_between(e_edge, e03);
    const float c03 = cot_between(-e_edge, e12), c04 = cot_between(-e_edge, e13);
    const float a0 = 0.5f * glm::length(glm::cross(e_edge, e02)), a1 = 0.5f * glm::length(glm::cross(e_edge, e03));
    const float k[4] = {c03 + c04, c01 + c02, -c01 - c03, -c02 - c04};
    const float root_scale = a0 + a1 > 1e-12f ? std::sqrt(3.0f / (a0 + a1)) : 0.0f;
    for (std::uint32_t p : {e0, e1, o0, o1}) bending.particles.push_back(p);
    bending.k.push_back({root_scale * k[0], root_scale * k[1], root_scale * k[2], root_scale * k[3]});
    finalized_ = false;
}

void PbdSystem::add_tetrahedron(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    const vec3 p1 = particles.position.at(a), p2 = particles.position.at(b), p3 = particles.position.at(c), p4 = particles.position.at(d);
    for (std::uint32_t p : {a, b, c, d}) volume.particles.push_back(p);
    volume.rest.push_back(glm::dot(glm::cross(p2 - p1, p3 - p1), p4 - p1) * (1.0f / 6.0f));  // as the solver computes it: C = 0 at rest
    finalized_ = false;
}

void PbdSystem::finalize(ColouringOrder order) {
    const auto n = static_cast<std::uint32_t>(particles.size());
    const auto check = [n](const std::vector<std::uint32_t>& ids, const char* kind) {
        for (std::uint32_t p : ids)
            if (p >= n) throw std::out_of_range(std::string("PbdSystem: a ") + kind + " constraint names particle " + std::to_string(p));
    };
    check(stretch.particles, "stretch");
    check(bending.particles, "bending");
    check(volume.particles, "volume");
    const pbd_detail::Partition partition = pbd_detail::partition_particles(*this);
    reorder_by_colour(stretch, 2, n, order, partition);
    reorder_by_colour(bending, 4, n, order, partition);
    reorder_by_colour(volume, 4, n, order, partition);
    stretch_lambda_.assign(stretch.size(), 0.0f);
    bending_lambda_.assign(bending.size(), 0.0f);
    volume_lambda_.assign(volume.size(), 0.0f);
    parallel_ = pbd_detail::build_solver_state(*this, partition);
    finalized_ = true;
}

const char* PbdSystem::simd_in_use() const { return pbd_detail::choose_kernels(settings).name; }

std::size_t PbdSystem::independent_groups() const { return parallel_ ? parallel_->groups.size() : 0; }

std::size_t PbdSystem::slabs() const {
    std::size_t n = 0;
    if (parallel_)
        for (const pbd_detail::Group& g : parallel_->groups) n += g.slabs();
    return n;
}

void PbdSystem::step(PbdSolver solver, JobSystem* jobs) {
    // Particles added since finalize() need a place in the parallel layout.
    if (!finalized_ || parallel_->particle_count != particles.size()) finalize();
    const int substeps = std::max(1, settings.substeps);
    const float h = settings.dt / static_cast<float>(substeps);
    for (int s = 0; s < substeps; ++s) substep(h, solver, jobs);
}

void PbdSystem::integrate(float h) {
    Particles& P = particles;
    std::uint64_t clamped = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
        P.previous[i] = P.position[i];
        if (P.inv_mass[i] == 0.0f) continue;
        vec3 v = P.velocity[i] + h * (settings.gravity + P.force[i] * P.inv_mass[i] + settings.wind_drag * (settings.wind - P.velocity[i]));
        const float speed = glm::length(v);
        if (!(speed <= settings.max_speed)) {  // also catches NaN from a caller's force
            v = speed > 0 && std::isfinite(speed) ? v * (settings.max_speed / speed) : vec3(0.0f);
            ++clamped;
        }
        P.velocity[i] = v;
        P.position[i] += h * v;
    }
    stats_.clamped_speed += clamped;
    std::fill(stretch_lambda_.begin(), stretch_lambda_.end(), 0.0f);
    std::fill(bending_lambda_.begin(), bending_lambda_.end(), 0.0f);
    std::fill(volume_lambda_.begin(), volume_lambda_.end(), 0.0f);
}

void PbdSystem::project_stretch(std::uint32_t c, float alpha) {
    Particles& P = particles;
    const std::uint32_t a = stretch.particles[2 * c], b = stretch.particles[2 * c + 1];
    const float wa = P.inv_mass[a], wb = P.inv_mass[b], w = wa + wb;
    if (w == 0.0f) return;
    const vec3 d = P.position[a] - P.position[b];
    const float len = glm::length(d);
    if (len < degenerate) {
        ++skipped_;
        return;
    }
    const vec3 n_ab = d * (1.0f / len);  // one division, not three (the kernels do the same)
    const float C = len - stretch.rest[c];
    const float dl = (-C - alpha * stretch_lambda_[c]) / (w + alpha);
    stretch_lambda_[c] += dl;
    P.position[a] += (wa * dl) * n_ab;
    P.position[b] -= (wb * dl) * n_ab;
}

void PbdSystem::project_bending(std::uint32_t c, float alpha) {
    Particles& P = particles;
    const std::uint32_t* id = &bending.particles[4 * c];
    const std::array<float, 4>& k = bending.k[c];
    const vec3 v = k[0] * P.position[id[0]] + k[1] * P.position[id[1]] + k[2] * P.position[id[2]] + k[3] * P.position[id[3]];
    const float vv = glm::dot(v, v);
    const float C = 0.5f * vv;
    float wk = 0;  // sum_i w_i k_i^2: the denominator is wk |v|^2
    for (int i = 0; i < 4; ++i) wk += P.inv_mass[id[i]] * (k[static_cast<std::size_t>(i)] * k[static_cast<std::size_t>(i)]);
    const float denom = wk * vv;
    if (denom + alpha < 1e-12f) return;  // flat already: no gradient
    const float dl = (-C - alpha * bending_lambda_[c]) / (denom + alpha);
    bending_lambda_[c] += dl;
    for (int i = 0; i < 4; ++i) P.position[id[i]] += ((P.inv_mass[id[i]] * dl) * k[static_cast<std::size_t>(i)]) * v;
}

void PbdSystem::project_volume(std::uint32_t c, float alpha) {
    Particles& P = particles;
    const std::uint32_t* id = &volume.particles[4 * c];
    const vec3 p1 = P.position[id[0]], p2 = P.position[id[1]], p3 = P.position[id[2]], p4 = P.position[id[3]];
    const vec3 p21 = p2 - p1, p31 = p3 - p1, p41 = p4 - p1;
    // Eqs. 11-14.
    constexpr float sixth = 1.0f / 6.0f;  // multiplied, not divided: ten divisions fewer per tetrahedron
    vec3 grad[4];
    grad[1] = glm::cross(p31, p41) * sixth;
    grad[2] = glm::cross(p41, p21) * sixth;
    grad[3] = glm::cross(p21, p31) * sixth;
    grad[0] = -(grad[1] + grad[2] + grad[3]);
    const float C = glm::dot(glm::cross(p21, p31), p41) * sixth - volume.rest[c];  // eq. 5
    float denom = 0;
    for (int i = 0; i < 4; ++i) denom += P.inv_mass[id[i]] * glm::dot(grad[i], grad[i]);
    if (denom < degenerate * degenerate) {
        ++skipped_;
        return;
    }
    const float dl = (-C - alpha * volume_lambda_[c]) / (denom + alpha);  // eq. 10 with masses and compliance
    volume_lambda_[c] += dl;
    for (int i = 0; i < 4; ++i) P.position[id[i]] += (P.inv_mass[id[i]] * dl) * grad[i];
}

vec3 push_out(const Collider& c, vec3 x, float margin) {
    pbd_detail::Contact k;
    switch (c.kind) {
        case Collider::Kind::plane: k = {c.b, margin - glm::dot(x - c.a, c.b)}; break;
        case Collider::Kind::box: k = pbd_detail::box_contact(x, c.a, c.b, margin); break;
        case Collider::Kind::cylinder: k = pbd_detail::cylinder_contact(x, c.a, c.b, c.radius, margin); break;
        case Collider::Kind::sphere:
        case Collider::Kind::capsule: {
            vec3 centre = c.a;
            if (c.kind == Collider::Kind::capsule) {
                const vec3 ab = c.b - c.a;
                centre = c.a + std::clamp(glm::dot(x - c.a, ab) / std::max(glm::dot(ab, ab), 1e-12f), 0.0f, 1.0f) * ab;
            }
            const float len = glm::length(x - centre);
            k = {len > 1e-9f ? (x - centre) / len : vec3(0, 1, 0), c.radius + margin - len};
            break;
        }
    }
    return k.depth > 0 ? x + k.depth * k.normal : x;
}

void PbdSystem::collide(std::uint32_t i, bool last_iteration) {
    Particles& P = particles;
    if (P.inv_mass[i] == 0.0f) return;
    vec3& x = P.position[i];
    for (const Collider& c : colliders) {
        vec3 normal;
        float depth;
        if (c.kind == Collider::Kind::plane) {
            normal = c.b;
            depth = settings.collision_margin - glm::dot(x - c.a, normal);
        } else if (c.kind == Collider::Kind::box || c.kind == Collider::Kind::cylinder) {
            const pbd_detail::Contact k = c.kind == Collider::Kind::box
                                              ? pbd_detail::box_contact(x, c.a, c.b, settings.collision_margin)
                                              : pbd_detail::cylinder_contact(x, c.a, c.b, c.radius, settings.collision_margin);
            normal = k.normal;
            depth = k.depth;
        } else {
            vec3 centre = c.a;
            if (c.kind == Collider::Kind::capsule) {
                const vec3 ab = c.b - c.a;
                const float t = std::clamp(glm::dot(x - c.a, ab) * (1.0f / std::max(glm::dot(ab, ab), 1e-12f)), 0.0f, 1.0f);
                centre = c.a + t * ab;
            }
            const vec3 d = x - centre;
            const float reach = c.radius + settings.collision_margin;
            if (glm::dot(d, d) >= reach * reach) continue;  // outside: no square root needed
            const float len = glm::length(d);
            normal = len > 1e-9f ? d * (1.0f / len) : vec3(0, 1, 0);
            depth = reach - len;
        }
        if (depth <= 0) continue;
        x += depth * normal;
        if (last_iteration) {
            // Friction, once per substep: remove part of the tangential motion.
            const vec3 moved = x - P.previous[i];
            const vec3 tangential = moved - glm::dot(moved, normal) * normal;
            x -= c.friction * tangential;
        }
    }
}

void PbdSystem::solve_iterations(float h) {
    const float h2 = h * h;
    const float a_stretch = stretch.compliance / h2, a_bending = bending.compliance / h2, a_volume = volume.compliance / h2;
    const auto n = static_cast<std::uint32_t>(particles.size());
    // A stage's constraints, whose colours are consecutive, are one range of the set.
    const auto stage_range = [](const auto& set, std::uint32_t stage) {
        if (set.colour_start.empty()) return std::pair<std::uint32_t, std::uint32_t>{0, 0};
        return std::pair{set.colour_start[set.stage_colour_start[stage]], set.colour_start[set.stage_colour_start[stage + 1]]};
    };
    for (int it = 0; it < settings.iterations; ++it) {
        for (std::uint32_t stage = 0; stage < 3; ++stage) {
            for (auto [c, end] = stage_range(stretch, stage); c < end; ++c) project_stretch(c, a_stretch);
            for (auto [c, end] = stage_range(bending, stage); c < end; ++c) project_bending(c, a_bending);
            for (auto [c, end] = stage_range(volume, stage); c < end; ++c) project_volume(c, a_volume);
        }
        if (!colliders.empty()) {
            const bool last = it + 1 == settings.iterations;
            for (std::uint32_t i = 0; i < n; ++i) collide(i, last);
        }
    }
}

void PbdSystem::finish_substep(float h) {
    Particles& P = particles;
    const float damping = std::clamp(1.0f - settings.damping * h, 0.0f, 1.0f);
    for (std::size_t i = 0; i < P.size(); ++i) {
        if (P.inv_mass[i] == 0.0f) {
            P.velocity[i] = vec3(0.0f);
            continue;
        }
        P.velocity[i] = (P.position[i] - P.previous[i]) / h * damping;
    }
    stats_.skipped_degenerate += skipped_;
    skipped_ = 0;
}

void PbdSystem::substep(float h, PbdSolver solver, JobSystem* jobs) {
    if (solver == PbdSolver::colour_parallel) {
        pbd_detail::parallel_substep(*parallel_, *this, h, jobs, stats_);
        return;
    }
    integrate(h);
    solve_iterations(h);
    finish_substep(h);
}

std::uint64_t PbdSystem::state_hash() const {
    StateHasher h;
    h.span(std::span<const vec3>(particles.position)).span(std::span<const vec3>(particles.velocity));
    return h.digest();
}

}  // namespace cave
