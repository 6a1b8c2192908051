// The colour-parallel solver: the layout of groups (built once) and the substep (see
// pbd_parallel.hpp for the design).
#include "pbd_parallel.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>
#include <thread>

#include "cave/core/job_system.hpp"
#include "cave/physics/pbd.hpp"

namespace cave::pbd_detail {

namespace {

// Groups below this cost are merged with their neighbours: a claim per few particles
// would cost more than it spreads.
constexpr std::uint64_t min_group_cost = 512;
// Groups from this cost up are cut into slabs, when their constraints allow it.
constexpr std::uint64_t min_slab_group_cost = 32768;
constexpr std::uint32_t max_slabs = 8;
static_assert(max_slabs <= 32, "run_items claims a phase's slabs with one bit each");
// Work per constraint relative to a particle's integration and collisions.
constexpr std::uint64_t stretch_cost = 1, bending_cost = 3, volume_cost = 3;

struct SetView {
    const std::vector<std::uint32_t>& particles;
    const std::vector<std::uint32_t>& colour_start;
    std::uint32_t arity;
    std::uint64_t cost;
    std::size_t size() const { return particles.size() / arity; }
};

// Cuts [0, n) where no constraint of any set spans the cut: reach[i] is the highest
// particle tied to a constraint whose lowest particle is i.
std::vector<std::uint32_t> group_starts(std::uint32_t n, std::initializer_list<SetView> sets, std::vector<std::uint64_t>& particle_cost) {
    std::vector<std::uint32_t> reach(n);
    std::iota(reach.begin(), reach.end(), 0u);
    particle_cost.assign(n, 1);
    for (const SetView& set : sets) {
        for (std::size_t c = 0; c < set.size(); ++c) {
            std::uint32_t lo = set.particles[c * set.arity], hi = lo;
            for (std::uint32_t k = 1; k < set.arity; ++k) {
                lo = std::min(lo, set.particles[c * set.arity + k]);
                hi = std::max(hi, set.particles[c * set.arity + k]);
            }
            reach[lo] = std::max(reach[lo], hi);
            particle_cost[lo] += set.cost;
        }
    }
    std::vector<std::uint32_t> starts;
    std::uint32_t furthest = 0;
    std::uint64_t cost = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (cost == 0) starts.push_back(i);
        furthest = std::max(furthest, reach[i]);
        cost += particle_cost[i];
        if (furthest == i && cost >= min_group_cost) cost = 0;  // a cut after i, once the group is worth a claim
    }
    return starts;
}

// Copies a set into solver order: by group (of its lowest particle), unit (slab or slab
// boundary), colour, then the set's own order (by lowest particle within a colour).
template <class Fill>
void lay_out(const SetView& set, const Partition& partition, ConstraintLayout& out, std::vector<Group>& groups, int type, Range Group::*member,
             Fill&& fill_fields) {
    const std::size_t n = set.size();
    std::vector<std::uint32_t> colour(n);
    for (std::size_t k = 0; k + 1 < set.colour_start.size(); ++k)
        for (std::uint32_t c = set.colour_start[k]; c < set.colour_start[k + 1]; ++c) colour[c] = static_cast<std::uint32_t>(k);
    std::vector<Partition::Place> place(n);
    std::vector<std::uint32_t> order(n);
    for (std::size_t c = 0; c < n; ++c) place[c] = partition.place(&set.particles[c * set.arity], set.arity);
    std::iota(order.begin(), order.end(), 0u);
    const auto key = [&](std::uint32_t c) { return std::tuple(place[c].group, place[c].unit, colour[c]); };
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
    for (std::uint32_t k = 0; k < set.arity; ++k) out.index[k].resize(n);
    out.lambda.assign(n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t c = order[i];
        for (std::uint32_t k = 0; k < set.arity; ++k) {
            out.index[k][i] = set.particles[c * set.arity + k];
            for (std::uint32_t j = 0; j < k; ++j)
                if (out.index[j][i] == out.index[k][i]) out.repeats_particle = true;
        }
        fill_fields(c);
    }
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i;
        while (j < n && key(order[j]) == key(order[i])) ++j;
        const Partition::Place& at = place[order[i]];
        Group& g = groups[at.group];
        const auto run = static_cast<std::uint32_t>(out.colours.size());
        out.colours.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
        Range& whole = g.*member;
        if (whole.begin == whole.end) whole.begin = run;
        whole.end = run + 1;
        if (g.slabs() > 0) {
            Range& unit = g.units[type][at.unit];
            if (unit.begin == unit.end) unit.begin = run;
            unit.end = run + 1;
        }
        i = j;
    }
}

Range span_of(const ConstraintLayout& layout, Range colours) {
    if (colours.begin == colours.end) return {};
    return {layout.colours[colours.begin].begin, layout.colours[colours.end - 1].end};
}

void clear_lambdas(ConstraintLayout& layout, Range colours) {
    const Range r = span_of(layout, colours);
    std::fill(layout.lambda.begin() + r.begin, layout.lambda.begin() + r.end, 0.0f);
}

// The reference's integrate(), for particles [begin, end), into the working arrays.
std::uint64_t integrate_range(SolverState& st, Particles& P, const PbdSettings& settings, float h, std::uint32_t begin, std::uint32_t end) {
    std::uint64_t clamped = 0;
    for (std::uint32_t i = begin; i < end; ++i) {
        const vec3 position = P.position[i];
        P.previous[i] = position;
        float* record = &st.records[4 * std::size_t{i}];
        float* previous = &st.previous[4 * std::size_t{i}];
        previous[0] = position.x, previous[1] = position.y, previous[2] = position.z, previous[3] = 0.0f;
        vec3 x = position;
        if (P.inv_mass[i] != 0.0f) {
            vec3 v = P.velocity[i] + h * (settings.gravity + P.force[i] * P.inv_mass[i] + settings.wind_drag * (settings.wind - P.velocity[i]));
            const float speed = glm::length(v);
            if (!(speed <= settings.max_speed)) {
                v = speed > 0 && std::isfinite(speed) ? v * (settings.max_speed / speed) : vec3(0.0f);
                ++clamped;
            }
            P.velocity[i] = v;
            x += h * v;
        }
        record[0] = x.x, record[1] = x.y, record[2] = x.z, record[3] = P.inv_mass[i];
    }
    return clamped;
}

// The reference's finish_substep(), for particles [begin, end), back into the particles.
void finish_range(SolverState& st, Particles& P, float h, float damping, std::uint32_t begin, std::uint32_t end) {
    for (std::uint32_t i = begin; i < end; ++i) {
        const float* record = &st.records[4 * std::size_t{i}];
        P.position[i] = vec3(record[0], record[1], record[2]);
        P.velocity[i] = P.inv_mass[i] == 0.0f ? vec3(0.0f) : (P.position[i] - P.previous[i]) / h * damping;
    }
}

struct Substep {
    SolverState& st;
    PbdSystem& system;
    const Kernels& kernels;
    WorkParticles soa;
    float h, damping, a_stretch, a_bending, a_volume;
    std::span<const ColliderSoa> colliders;

    StretchSoa stretch() const { return {st.stretch.index[0].data(), st.stretch.index[1].data(), st.stretch.rest.data(), st.stretch.lambda.data()}; }
    TetraSoa volume() const {
        return {{st.volume.index[0].data(), st.volume.index[1].data(), st.volume.index[2].data(), st.volume.index[3].data()},
                st.volume.rest.data(),
                st.volume.lambda.data()};
    }
    BendingSoa bending() const {
        return {{st.bending.index[0].data(), st.bending.index[1].data(), st.bending.index[2].data(), st.bending.index[3].data()},
                {st.bending.k[0].data(), st.bending.k[1].data(), st.bending.k[2].data(), st.bending.k[3].data()},
                st.bending.lambda.data()};
    }
    std::uint64_t project_stretch(std::uint32_t begin, std::uint32_t end) const {
        const Kernels& k = st.stretch.repeats_particle ? scalar_kernels() : kernels;
        return k.stretch(soa, stretch(), begin, end, a_stretch);
    }
    std::uint64_t project_volume(std::uint32_t begin, std::uint32_t end) const {
        const Kernels& k = st.volume.repeats_particle ? scalar_kernels() : kernels;
        return k.tetra(soa, volume(), begin, end, a_volume);
    }
    void project_bending(std::uint32_t begin, std::uint32_t end) const {
        const Kernels& k = st.bending.repeats_particle ? scalar_kernels() : kernels;
        k.bending(soa, bending(), begin, end, a_bending);
    }
    void collide(std::uint32_t begin, std::uint32_t end, bool last) const {
        kernels.collide(soa, colliders, system.settings.collision_margin, begin, end, last);
    }

    // One unit's (or a whole plain group's) constraints for one iteration: per type its
    // colour runs [begin, end), in the reference's type order.
    void project_runs(Range stretch_runs, Range bending_runs, Range volume_runs, std::uint64_t& skipped) const {
        for (std::uint32_t r = stretch_runs.begin; r < stretch_runs.end; ++r)
            skipped += project_stretch(st.stretch.colours[r].begin, st.stretch.colours[r].end);
        for (std::uint32_t r = bending_runs.begin; r < bending_runs.end; ++r) project_bending(st.bending.colours[r].begin, st.bending.colours[r].end);
        for (std::uint32_t r = volume_runs.begin; r < volume_runs.end; ++r)
            skipped += project_volume(st.volume.colours[r].begin, st.volume.colours[r].end);
    }
    void project_unit(const Group& g, std::uint32_t unit, std::uint64_t& skipped) const {
        project_runs(g.units[0][unit], g.units[1][unit], g.units[2][unit], skipped);
    }

    // Slab s at the start of an iteration: integrated (first iteration) or collided for the
    // previous one -- which the reference does after every constraint of that iteration,
    // and nothing has touched these particles since -- then its inner constraints.
    void slab_phase(const Group& g, std::uint32_t slab, int it, std::uint64_t& skipped, std::uint64_t& clamped) const {
        const std::uint32_t b = g.slab_start[slab], e = g.slab_start[slab + 1];
        if (it == 0) clamped += integrate_range(st, system.particles, system.settings, h, b, e);
        else if (!colliders.empty()) collide(b, e, false);
        project_unit(g, slab, skipped);
    }
    void slab_finish(const Group& g, std::uint32_t slab) const {
        const std::uint32_t b = g.slab_start[slab], e = g.slab_start[slab + 1];
        if (!colliders.empty() && system.settings.iterations > 0) collide(b, e, true);
        finish_range(st, system.particles, h, damping, b, e);
    }

    // A group start to end on this thread: what the reference does to its particles.
    void solve_whole(const Group& g, std::uint64_t& skipped, std::uint64_t& clamped) const {
        clear_lambdas(st.stretch, g.stretch);
        clear_lambdas(st.bending, g.bending);
        clear_lambdas(st.volume, g.volume);
        const std::uint32_t slabs = g.slabs();
        if (slabs > 0) {
            for (int it = 0; it < system.settings.iterations; ++it) {
                for (std::uint32_t k = 0; k < slabs; ++k) slab_phase(g, k, it, skipped, clamped);
                for (std::uint32_t parity = 0; parity < 2; ++parity)
                    for (std::uint32_t b = parity; b + 1 < slabs; b += 2) project_unit(g, slabs + b, skipped);
            }
            if (system.settings.iterations <= 0)
                clamped += integrate_range(st, system.particles, system.settings, h, g.first_particle, g.end_particle);
            for (std::uint32_t k = 0; k < slabs; ++k) slab_finish(g, k);
            return;
        }
        clamped += integrate_range(st, system.particles, system.settings, h, g.first_particle, g.end_particle);
        for (int it = 0; it < system.settings.iterations; ++it) {
            project_runs(g.stretch, g.bending, g.volume, skipped);
            if (!colliders.empty()) collide(g.first_particle, g.end_particle, it + 1 == system.settings.iterations);
        }
        finish_range(st, system.particles, h, damping, g.first_particle, g.end_particle);
    }

    // Waits until every item of a phase is done: spin briefly (the other thread is usually
    // a few items behind), then yield the core, which is what lets a thread that was kept
    // off it catch up.
    static void wait_for(const Phase& ph, std::uint32_t size) {
        for (int spin = 0; ph.done.load(std::memory_order_acquire) < size; ++spin) {
            if (spin > 256) std::this_thread::yield();
        }
    }

    // A phase of `count` items (slabs or boundaries; at most 32) claimed one at a time,
    // each thread starting at its own share (thread t of n at item t * count / n) and going
    // round: the same thread takes the same slabs and the boundaries beside them every
    // iteration, so their particles and constraints stay in its core's cache, and a thread
    // held off its core has its items taken by the other. `claimed` is a bit per item.
    template <class Fn>
    void run_items(std::size_t& phase, unsigned thread, unsigned threads, std::uint32_t count, Fn&& fn) const {
        if (threads == 1) {
            for (std::uint32_t k = 0; k < count; ++k) fn(k);
            return;
        }
        Phase& ph = st.phases[phase++];
        const std::uint32_t home = static_cast<std::uint32_t>(std::uint64_t{thread} * count / threads);
        for (std::uint32_t i = 0; i < count; ++i) {
            const std::uint32_t k = (home + i) % count, bit = 1u << k;
            if (ph.claimed.load(std::memory_order_relaxed) & bit) continue;
            if (ph.claimed.fetch_or(bit, std::memory_order_relaxed) & bit) continue;
            fn(k);
            ph.done.fetch_add(1, std::memory_order_release);
        }
        wait_for(ph, count);
    }

    // A slab group by the whole team: per iteration the slabs, then the even boundaries,
    // then the odd ones; then the last collisions and the finish, slab by slab.
    void solve_slabs(const Group& g, std::size_t& phase, unsigned thread, unsigned threads, std::uint64_t& skipped, std::uint64_t& clamped) const {
        const std::uint32_t slabs = g.slabs();
        const std::uint32_t even = slabs / 2, odd = (slabs - 1) / 2;  // boundaries 0, 2, ... and 1, 3, ...
        if (system.settings.iterations <= 0)
            run_items(phase, thread, threads, slabs, [&](std::uint32_t k) {
                clamped += integrate_range(st, system.particles, system.settings, h, g.slab_start[k], g.slab_start[k + 1]);
            });
        for (int it = 0; it < system.settings.iterations; ++it) {
            run_items(phase, thread, threads, slabs, [&](std::uint32_t k) { slab_phase(g, k, it, skipped, clamped); });
            run_items(phase, thread, threads, even, [&](std::uint32_t k) { project_unit(g, slabs + 2 * k, skipped); });
            if (odd > 0) run_items(phase, thread, threads, odd, [&](std::uint32_t k) { project_unit(g, slabs + 2 * k + 1, skipped); });
        }
        run_items(phase, thread, threads, slabs, [&](std::uint32_t k) { slab_finish(g, k); });
    }

    // A group by the whole team: each phase (integration, a colour, the collisions, the
    // finish) split into chunks claimed from the phase's cursor; the next phase starts
    // once every chunk is done -- not once every thread has arrived.
    void solve_shared(const Group& g, std::size_t& phase, unsigned threads, std::uint64_t& skipped, std::uint64_t& clamped) const {
        const auto run = [&](std::uint32_t begin, std::uint32_t end, auto&& fn) {
            if (threads == 1) {
                fn(begin, end);
                return;
            }
            Phase& ph = st.phases[phase++];
            const std::uint32_t size = end - begin;
            // Multiples of 8 (whole vectors), big enough that two threads seldom write one
            // cache line, small enough (8 per thread) to balance a thread that falls behind.
            const std::uint32_t grain = std::max(128u, (size / (threads * 8u) + 7u) & ~7u);
            for (;;) {
                const std::uint32_t first = ph.claimed.fetch_add(grain, std::memory_order_relaxed);
                if (first >= size) break;
                const std::uint32_t last = std::min(size, first + grain);
                fn(begin + first, begin + last);
                ph.done.fetch_add(last - first, std::memory_order_release);
            }
            wait_for(ph, size);
        };
        run(g.first_particle, g.end_particle,
            [&](std::uint32_t b, std::uint32_t e) { clamped += integrate_range(st, system.particles, system.settings, h, b, e); });
        for (int it = 0; it < system.settings.iterations; ++it) {
            for (std::uint32_t r = g.stretch.begin; r < g.stretch.end; ++r)
                run(st.stretch.colours[r].begin, st.stretch.colours[r].end,
                    [&](std::uint32_t b, std::uint32_t e) { skipped += project_stretch(b, e); });
            for (std::uint32_t r = g.bending.begin; r < g.bending.end; ++r)
                run(st.bending.colours[r].begin, st.bending.colours[r].end, [&](std::uint32_t b, std::uint32_t e) { project_bending(b, e); });
            for (std::uint32_t r = g.volume.begin; r < g.volume.end; ++r)
                run(st.volume.colours[r].begin, st.volume.colours[r].end, [&](std::uint32_t b, std::uint32_t e) { skipped += project_volume(b, e); });
            if (!colliders.empty()) {
                const bool last = it + 1 == system.settings.iterations;
                run(g.first_particle, g.end_particle, [&](std::uint32_t b, std::uint32_t e) { collide(b, e, last); });
            }
        }
        run(g.first_particle, g.end_particle, [&](std::uint32_t b, std::uint32_t e) { finish_range(st, system.particles, h, damping, b, e); });
    }

    std::size_t phases_of(const Group& g) const {
        const std::size_t iterations = static_cast<std::size_t>(std::max(system.settings.iterations, 0));
        if (g.slabs() > 0) return (iterations == 0 ? 1 : 0) + iterations * (g.slabs() > 2 ? 3 : 2) + 1;
        const std::size_t colours = (g.stretch.end - g.stretch.begin) + (g.bending.end - g.bending.begin) + (g.volume.end - g.volume.begin);
        return 2 + static_cast<std::size_t>(std::max(system.settings.iterations, 0)) * (colours + (colliders.empty() ? 0 : 1));
    }

    void team(unsigned thread, unsigned threads) const {
        std::uint64_t skipped = 0, clamped = 0;
        for (unsigned offset = 0; offset < st.home_count; ++offset) {  // its own home first, then the others'
            SolverState::Home& home = st.homes[(thread + offset) % st.home_count];
            for (;;) {
                const std::uint32_t k = home.next.fetch_add(1, std::memory_order_relaxed);
                if (k >= home.end) break;
                solve_whole(st.groups[st.whole[k]], skipped, clamped);
            }
        }
        std::size_t phase = 0;
        for (std::uint32_t g : st.shared) {
            if (st.groups[g].slabs() > 0) solve_slabs(st.groups[g], phase, thread, threads, skipped, clamped);
            else solve_shared(st.groups[g], phase, threads, skipped, clamped);
        }
        if (threads > 1 && thread == 0) st.syncs.fetch_add(phase + 1, std::memory_order_relaxed);  // + the team's join
        st.skipped.fetch_add(skipped, std::memory_order_relaxed);
        st.clamped.fetch_add(clamped, std::memory_order_relaxed);
    }
};

}  // namespace

namespace {

std::uint32_t slab_of(const std::vector<std::uint32_t>& slab_start, std::uint32_t particle) {
    return static_cast<std::uint32_t>(std::upper_bound(slab_start.begin(), slab_start.end(), particle) - slab_start.begin()) - 1u;
}

}  // namespace

Partition::Place Partition::place(const std::uint32_t* particles, std::uint32_t arity) const {
    std::uint32_t lo = particles[0], hi = particles[0];
    for (std::uint32_t k = 1; k < arity; ++k) lo = std::min(lo, particles[k]), hi = std::max(hi, particles[k]);
    Place at;
    at.group = group_of[lo];
    const std::vector<std::uint32_t>& slabs = slab_start[at.group];
    if (slabs.empty()) return at;
    const std::uint32_t low_slab = slab_of(slabs, lo), high_slab = slab_of(slabs, hi);
    if (low_slab == high_slab) {
        at.unit = low_slab;
    } else {
        at.unit = static_cast<std::uint32_t>(slabs.size() - 1) + low_slab;
        at.stage = 1 + low_slab % 2;
    }
    return at;
}

Partition partition_particles(const PbdSystem& system) {
    Partition p;
    const auto n = static_cast<std::uint32_t>(system.particles.size());
    const SetView sets[] = {{system.stretch.particles, system.stretch.colour_start, 2, stretch_cost},
                            {system.bending.particles, system.bending.colour_start, 4, bending_cost},
                            {system.volume.particles, system.volume.colour_start, 4, volume_cost}};
    std::vector<std::uint64_t> particle_cost;
    p.group_start = group_starts(n, {sets[0], sets[1], sets[2]}, particle_cost);
    const std::size_t groups = p.group_start.size();
    p.group_of.resize(n);
    p.group_cost.assign(groups, 0);
    p.slab_start.resize(groups);
    for (std::size_t g = 0; g < groups; ++g) {
        const std::uint32_t end = g + 1 < groups ? p.group_start[g + 1] : n;
        for (std::uint32_t i = p.group_start[g]; i < end; ++i) {
            p.group_of[i] = static_cast<std::uint32_t>(g);
            p.group_cost[g] += particle_cost[i];
        }
    }
    for (std::size_t g = 0; g < groups; ++g) {
        if (p.group_cost[g] < min_slab_group_cost) continue;
        const std::uint32_t first = p.group_start[g], end = g + 1 < groups ? p.group_start[g + 1] : n;
        // The most slabs (of equal particle counts) that no constraint of the group spans.
        for (std::uint32_t slabs = max_slabs; slabs >= 2; --slabs) {
            std::vector<std::uint32_t> bounds(slabs + 1);
            for (std::uint32_t k = 0; k <= slabs; ++k)
                bounds[k] = first + static_cast<std::uint32_t>(static_cast<std::uint64_t>(end - first) * k / slabs);
            bool fits = true;
            for (const SetView& set : sets) {
                for (std::size_t c = 0; c < set.size() && fits; ++c) {
                    const std::uint32_t* ids = &set.particles[c * set.arity];
                    std::uint32_t lo = ids[0], hi = ids[0];
                    for (std::uint32_t k = 1; k < set.arity; ++k) lo = std::min(lo, ids[k]), hi = std::max(hi, ids[k]);
                    if (p.group_of[lo] == g && slab_of(bounds, hi) > slab_of(bounds, lo) + 1) fits = false;
                }
            }
            if (fits) {
                p.slab_start[g] = std::move(bounds);
                break;
            }
        }
    }
    return p;
}

std::unique_ptr<SolverState> build_solver_state(const PbdSystem& system, const Partition& partition) {
    auto st = std::make_unique<SolverState>();
    const auto n = static_cast<std::uint32_t>(system.particles.size());
    st->particle_count = n;
    const SetView stretch{system.stretch.particles, system.stretch.colour_start, 2, stretch_cost};
    const SetView bending{system.bending.particles, system.bending.colour_start, 4, bending_cost};
    const SetView volume{system.volume.particles, system.volume.colour_start, 4, volume_cost};
    const std::vector<std::uint32_t>& starts = partition.group_start;
    st->groups.resize(starts.size());
    for (std::size_t g = 0; g < starts.size(); ++g) {
        Group& group = st->groups[g];
        group.first_particle = starts[g];
        group.end_particle = g + 1 < starts.size() ? starts[g + 1] : n;
        group.cost = partition.group_cost[g];
        group.slab_start = partition.slab_start[g];
        if (group.slabs() > 0)
            for (auto& units : group.units) units.assign(2 * group.slabs() - 1, Range{});
        st->total_cost += group.cost;
    }
    lay_out(stretch, partition, st->stretch, st->groups, 0, &Group::stretch,
            [&](std::uint32_t c) { st->stretch.rest.push_back(system.stretch.rest[c]); });
    lay_out(bending, partition, st->bending, st->groups, 1, &Group::bending, [&](std::uint32_t c) {
        for (std::size_t j = 0; j < 4; ++j) st->bending.k[j].push_back(system.bending.k[c][j]);
    });
    lay_out(volume, partition, st->volume, st->groups, 2, &Group::volume, [&](std::uint32_t c) { st->volume.rest.push_back(system.volume.rest[c]); });
    st->by_cost.resize(st->groups.size());
    std::iota(st->by_cost.begin(), st->by_cost.end(), 0u);
    std::stable_sort(st->by_cost.begin(), st->by_cost.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return st->groups[a].cost > st->groups[b].cost; });
    st->records.assign(4 * std::size_t{n}, 0.0f);
    st->previous.assign(4 * std::size_t{n}, 0.0f);
    return st;
}

const Kernels& choose_kernels(const PbdSettings& settings) {
    if (settings.simd != PbdSimd::scalar)
        if (const Kernels* k = avx2_kernels()) return *k;
    return scalar_kernels();
}

void parallel_substep(SolverState& st, PbdSystem& system, float h, JobSystem* jobs, PbdStats& stats) {
    const PbdSettings& settings = system.settings;
    // The collider table, computed as the reference computes it per particle.
    st.colliders.clear();
    for (const Collider& c : system.colliders) {
        ColliderSoa t{};
        t.kind = static_cast<int>(c.kind);  // the enum's order is the kernels' numbering
        t.ax = c.a.x, t.ay = c.a.y, t.az = c.a.z;
        t.bx = c.b.x, t.by = c.b.y, t.bz = c.b.z;
        const vec3 ab = c.b - c.a;
        t.abx = ab.x, t.aby = ab.y, t.abz = ab.z;
        t.inv_ab_len2 = 1.0f / std::max(glm::dot(ab, ab), 1e-12f);
        t.reach = c.radius + settings.collision_margin;
        t.reach2 = t.reach * t.reach;
        t.radius = c.radius;
        t.friction = c.friction;
        st.colliders.push_back(t);
    }
    const float h2 = h * h;
    const Substep step{st,
                       system,
                       choose_kernels(settings),
                       {st.records.data(), st.previous.data()},
                       h,
                       std::clamp(1.0f - settings.damping * h, 0.0f, 1.0f),
                       system.stretch.compliance / h2,
                       system.bending.compliance / h2,
                       system.volume.compliance / h2,
                       st.colliders};

    // The schedule: a group bigger than its fair share of what is left is solved by the
    // team (the largest first); the rest are claimed whole.
    const unsigned threads = jobs ? jobs->thread_count() : 1;
    st.whole.clear();
    st.shared.clear();
    std::uint64_t left = st.total_cost;
    for (std::uint32_t g : st.by_cost) {
        const std::uint64_t cost = st.groups[g].cost;
        if (threads > 1 && st.whole.empty() && cost * threads > left) {
            st.shared.push_back(g);
            left -= cost;
        } else {
            st.whole.push_back(g);
        }
    }
    std::size_t phases = 0;
    for (std::uint32_t g : st.shared) {
        phases += step.phases_of(st.groups[g]);
        const Group& group = st.groups[g];
        clear_lambdas(st.stretch, group.stretch);
        clear_lambdas(st.bending, group.bending);
        clear_lambdas(st.volume, group.volume);
    }
    if (phases > st.phase_capacity) {
        st.phases = std::make_unique<Phase[]>(phases);
        st.phase_capacity = phases;
    }
    for (std::size_t p = 0; p < phases; ++p) {
        st.phases[p].claimed.store(0, std::memory_order_relaxed);
        st.phases[p].done.store(0, std::memory_order_relaxed);
    }
    // Home ranges of about equal cost over the whole groups in particle order.
    std::sort(st.whole.begin(), st.whole.end());
    if (threads > st.home_capacity) {
        st.homes = std::make_unique<SolverState::Home[]>(threads);
        st.home_capacity = threads;
    }
    st.home_count = threads;
    {
        std::uint64_t whole_cost = 0, so_far = 0;
        for (std::uint32_t g : st.whole) whole_cost += st.groups[g].cost;
        std::uint32_t k = 0;
        for (unsigned t = 0; t < threads; ++t) {
            st.homes[t].next.store(k, std::memory_order_relaxed);
            const std::uint64_t target = whole_cost * (t + 1) / threads;
            while (k < st.whole.size() && (t + 1 == threads || so_far + st.groups[st.whole[k]].cost / 2 <= target))
                so_far += st.groups[st.whole[k++]].cost;
            st.homes[t].end = k;
        }
    }
    st.skipped.store(0, std::memory_order_relaxed);
    st.clamped.store(0, std::memory_order_relaxed);
    st.syncs.store(0, std::memory_order_relaxed);
    if (threads > 1) jobs->run_team([&](unsigned thread, unsigned count) { step.team(thread, count); });
    else step.team(0, 1);
    stats.skipped_degenerate += st.skipped.load(std::memory_order_relaxed);
    stats.clamped_speed += st.clamped.load(std::memory_order_relaxed);
    stats.sync_points += st.syncs.load(std::memory_order_relaxed);
}

}  // namespace cave::pbd_detail
