// PBD against analytic results, conservation laws and the paper's physics claims; the
// colour-parallel solver against the serial one, bit for bit; and abuse.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cave/core/log.hpp"
#include "cave/core/rng.hpp"
#include "cave/physics/cloth.hpp"
#include "cave/physics/grab.hpp"
#include "cave/physics/soft_body.hpp"
#include "cave/physics/pbd.hpp"
#include "cave/physics/voxel_body.hpp"

using namespace cave;

namespace {

PbdSettings still() {
    PbdSettings s;
    s.gravity = vec3(0.0f);
    return s;
}

// A solid block of n^3 voxels, five tetrahedra each, through the library's generator.
void add_block(PbdSystem& s, vec3 origin, float size, int n, float inv_mass) {
    const auto particles = static_cast<float>((n + 1) * (n + 1) * (n + 1));
    add_voxel_body(
        s, origin, size / static_cast<float>(n), glm::ivec3(n), [](vec3) { return true; }, particles / inv_mass);
}

double total_volume(const PbdSystem& s) {
    double v = 0;
    for (std::size_t c = 0; c < s.volume.size(); ++c) {
        const std::uint32_t* id = &s.volume.particles[4 * c];
        const vec3 p1 = s.particles.position[id[0]];
        v += static_cast<double>(
                 glm::dot(glm::cross(s.particles.position[id[1]] - p1, s.particles.position[id[2]] - p1), s.particles.position[id[3]] - p1)) /
             6.0;
    }
    return v;
}

float max_stretch_error(const PbdSystem& s) {
    float worst = 0;
    for (std::size_t c = 0; c < s.stretch.size(); ++c) {
        const float len = glm::length(s.particles.position[s.stretch.particles[2 * c]] - s.particles.position[s.stretch.particles[2 * c + 1]]);
        worst = std::max(worst, std::abs(len - s.stretch.rest[c]) / s.stretch.rest[c]);
    }
    return worst;
}

}  // namespace

TEST(Pbd, OneStretchConstraintProjectsAsEquations3And4WeightedByInverseMass) {
    PbdSystem s;
    s.settings = still();
    s.settings.iterations = 1;
    s.particles.add(vec3(0, 0, 0), 1.0f);
    s.particles.add(vec3(1, 0, 0), 3.0f);
    s.add_stretch(0, 1);
    s.stretch.rest[0] = 0.5f;  // pulled to half its length
    s.finalize();
    s.step(PbdSolver::serial);
    // Correction 0.5 shared 1 : 3 by inverse mass: 0.125 for the first, 0.375 for the second.
    EXPECT_NEAR(s.particles.position[0].x, 0.125f, 1e-6f);
    EXPECT_NEAR(s.particles.position[1].x, 1.0f - 0.375f, 1e-6f);
    EXPECT_NEAR(glm::length(s.particles.position[1] - s.particles.position[0]), 0.5f, 1e-6f);
}

TEST(Pbd, OneTetrahedronRecoversItsVolumeAlongTheGradients) {
    PbdSystem s;
    s.settings = still();
    s.settings.iterations = 16;
    s.particles.add(vec3(0, 0, 0), 1);
    s.particles.add(vec3(1, 0, 0), 1);
    s.particles.add(vec3(0, 1, 0), 1);
    s.particles.add(vec3(0, 0, 1), 1);
    s.add_tetrahedron(0, 1, 2, 3);
    EXPECT_NEAR(s.volume.rest[0], 1.0f / 6.0f, 1e-7f);
    s.volume.rest[0] = 0.25f;
    s.finalize();
    s.step(PbdSolver::serial);
    // Gauss-Seidel on the one constraint converges; the centroid does not move (momentum);
    // the apex moves along +z and symmetrically in x and y, as eq. 13 says.
    EXPECT_NEAR(total_volume(s), 0.25, 1e-5);
    vec3 centroid(0.0f);
    for (const vec3& p : s.particles.position) centroid += p / 4.0f;
    EXPECT_NEAR(glm::length(centroid - vec3(0.25f)), 0.0f, 1e-6f);
    EXPECT_GT(s.particles.position[3].z, 1.0f);
    EXPECT_NEAR(s.particles.position[3].x, s.particles.position[3].y, 1e-6f);
}

TEST(Pbd, LinearAndAngularMomentumAreConservedForEqualMasses) {
    PbdSystem s;
    s.settings = still();
    ClothSpec spec;
    spec.columns = spec.rows = 8;
    add_cloth(s, spec);
    add_block(s, vec3(2, 0, 0), 0.5f, 2, 64.0f);
    for (auto& m : s.particles.inv_mass) m = 64.0f;
    Pcg32 rng = Pcg32::from_seed(5);
    // Random velocities (the constraints then fight them), positions at rest.
    for (auto& v : s.particles.velocity) v = vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const auto momenta = [&] {
        glm::dvec3 linear(0.0), angular(0.0);
        for (std::size_t i = 0; i < s.particles.size(); ++i) {
            const glm::dvec3 v(s.particles.velocity[i]), x(s.particles.position[i]);
            linear += v;
            angular += glm::cross(x, v);
        }
        return std::pair{linear, angular};
    };
    s.finalize();
    s.step(PbdSolver::serial);  // velocities now consistent with the constraints
    const auto [l0, a0] = momenta();
    for (int k = 0; k < 20; ++k) s.step(PbdSolver::serial);
    const auto [l1, a1] = momenta();
    EXPECT_NEAR(glm::length(l1 - l0), 0.0, 1e-3 * std::max(1.0, glm::length(l0)));
    EXPECT_NEAR(glm::length(a1 - a0), 0.0, 2e-3 * std::max(1.0, glm::length(a0)));
}

TEST(Colouring, ValidOnRandomMeshesAndSmallestLastUsesNoMoreColours) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        Pcg32 rng = Pcg32::from_seed(seed);
        const std::uint32_t particles = 500;
        std::vector<std::uint32_t> edges;
        for (int e = 0; e < 3000; ++e) {
            const std::uint32_t a = rng.bounded(particles), b = rng.bounded(particles);
            if (a == b) continue;
            edges.push_back(a);
            edges.push_back(b);
        }
        const Colouring first = colour_constraints(edges, 2, particles, ColouringOrder::input);
        const Colouring sl = colour_constraints(edges, 2, particles, ColouringOrder::smallest_last);
        EXPECT_TRUE(colouring_valid(edges, 2, first));
        EXPECT_TRUE(colouring_valid(edges, 2, sl));
        EXPECT_LE(sl.colours, first.colours + 1);
    }
    // A cloth's stretch constraints as the paper colours them (Table 1: 8 colours).
    PbdSystem s;
    ClothSpec spec;
    spec.columns = 30;
    spec.rows = 30;
    add_cloth(s, spec);
    const Colouring c = colour_constraints(s.stretch.particles, 2, static_cast<std::uint32_t>(s.particles.size()), ColouringOrder::smallest_last);
    EXPECT_TRUE(colouring_valid(s.stretch.particles, 2, c));
    EXPECT_LE(c.colours, 9u);
    EXPECT_GE(c.colours, 6u);  // a vertex of degree 6 needs 6
}

TEST(Cloth, ThePapersCountsForA60By20Cloth) {
    PbdSystem s;
    ClothSpec spec;
    spec.columns = 60;
    spec.rows = 20;
    const ClothRange r = add_cloth(s, spec);
    EXPECT_EQ(r.particle_count, 1200u);
    EXPECT_EQ(r.stretch, 13764u / 4);
    EXPECT_EQ(r.bending, 13140u / 4);
    PbdSystem t;
    spec.columns = spec.rows = 30;
    EXPECT_EQ(add_cloth(t, spec).stretch, 41296u / 16);
}

// A cloth big enough to be solved by the whole team colour by colour, a tetrahedral block
// small enough to be claimed whole, colliders of every kind, wind.
void cloth_and_block(PbdSystem& s) {
    ClothSpec spec;
    spec.columns = 40;
    spec.rows = 30;
    spec.u = vec3(2, 0, 0);
    spec.v = vec3(0, 0, 1.5f);
    spec.origin = vec3(-1, 1, -0.75f);
    spec.pin_first_row = true;
    add_cloth(s, spec);
    add_block(s, vec3(-0.3f, 0.2f, -0.3f), 0.6f, 5, 50.0f);
    s.colliders.push_back({Collider::Kind::plane, vec3(0, 0, 0), vec3(0, 1, 0)});
    s.colliders.push_back({Collider::Kind::capsule, vec3(-1, 0.5f, 0), vec3(1, 0.5f, 0), 0.15f});
    s.colliders.push_back({Collider::Kind::sphere, vec3(0.5f, 0.4f, 0.2f), vec3(0.0f), 0.2f});
    s.colliders.push_back({Collider::Kind::box, vec3(-0.9f, 0.0f, -0.6f), vec3(-0.5f, 0.45f, -0.2f)});
    s.colliders.push_back({Collider::Kind::cylinder, vec3(0.6f, 0.0f, -0.4f), vec3(0.6f, 0.35f, -0.4f), 0.18f});
    s.settings.wind = vec3(2, 0, 1);
    s.settings.wind_drag = 0.5f;
}

// Nine small flags and three small blocks: independent groups claimed by the threads.
void many_bodies(PbdSystem& s) {
    for (int k = 0; k < 9; ++k) {
        ClothSpec spec;
        spec.columns = 9u + static_cast<std::uint32_t>(k);  // odd sizes: colour runs that are not multiples of 8
        spec.rows = 7;
        spec.origin = vec3(-2.0f + 0.45f * static_cast<float>(k), 1.2f, 0);
        spec.u = vec3(0.4f, 0, 0);
        spec.v = vec3(0, 0, 0.3f);
        spec.pin_first_row = k % 2 == 0;
        add_cloth(s, spec);
        if (k % 3 == 0) add_block(s, vec3(-2.0f + 0.45f * static_cast<float>(k), 0.3f, 0.5f), 0.3f, 2 + k / 3, 40.0f);
    }
    s.colliders.push_back({Collider::Kind::plane, vec3(0, 0, 0), vec3(0, 1, 0)});
    s.colliders.push_back({Collider::Kind::capsule, vec3(-2, 0.8f, 0.1f), vec3(2, 0.8f, 0.1f), 0.1f});
    s.stretch.compliance = 1e-4f;
    s.bending.compliance = 1e-2f;
    s.volume.compliance = 1e-5f;
    s.settings.substeps = 2;
}

// One tetrahedral body big enough to be cut into slabs, squashed so every constraint works.
void slab_body(PbdSystem& s) {
    add_block(s, vec3(-0.3f, 0.3f, -0.3f), 0.6f, 12, 50.0f);
    for (vec3& p : s.particles.position) p.y = 0.3f + (p.y - 0.3f) * 0.7f;
    s.colliders.push_back({Collider::Kind::plane, vec3(0, 0.25f, 0), vec3(0, 1, 0)});
    s.colliders.push_back({Collider::Kind::sphere, vec3(0, 0.9f, 0), vec3(0.0f), 0.25f});
    s.volume.compliance = 1e-6f;
}

std::uint64_t run_solver(void (*scene)(PbdSystem&), PbdSolver solver, unsigned threads, PbdSimd simd) {
    PbdSystem s;
    scene(s);
    s.settings.simd = simd;
    s.finalize();
    JobSystem jobs(threads);
    for (int k = 0; k < 30; ++k) s.step(solver, &jobs);
    return s.state_hash();
}

TEST(Pbd, ColourParallelEqualsSerialBitForBitAtAnyThreadCount) {
    for (auto* scene : {&cloth_and_block, &many_bodies, &slab_body}) {
        const std::uint64_t serial = run_solver(scene, PbdSolver::serial, 1, PbdSimd::automatic);
        for (PbdSimd simd : {PbdSimd::scalar, PbdSimd::avx2})
            for (unsigned threads : {1u, 2u, 4u})
                EXPECT_EQ(run_solver(scene, PbdSolver::colour_parallel, threads, simd), serial)
                    << (scene == &many_bodies ? "many bodies"
                        : scene == &slab_body ? "slab body"
                                              : "cloth and block")
                    << ", " << threads << " threads, " << (simd == PbdSimd::scalar ? "scalar" : "avx2");
    }
}

TEST(Pbd, TheParallelSolverCutsIndependentBodiesIntoGroupsAndSyncsOncePerSubstepForThem) {
    PbdSystem s;
    many_bodies(s);
    s.finalize();
    EXPECT_GE(s.independent_groups(), 6u);  // small bodies side by side are merged up to a claim's worth
    JobSystem jobs(2);
    s.step(PbdSolver::colour_parallel, &jobs);
    EXPECT_EQ(s.stats().sync_points, 2u);  // two substeps, one join each: no phase per colour
    PbdSystem probe;
    probe.settings.simd = PbdSimd::scalar;
    EXPECT_STREQ(probe.simd_in_use(), "scalar");
}

TEST(Pbd, ABigBodyIsCutIntoSlabsAndSyncsThreeTimesPerIterationNotOncePerColour) {
    PbdSystem s;
    slab_body(s);
    s.finalize();
    EXPECT_EQ(s.independent_groups(), 1u);
    EXPECT_GE(s.slabs(), 3u);
    // Stage 0 (inside the slabs) and the boundary stages are coloured apart, and every
    // stage's colouring is valid.
    for (const auto* set : {&s.stretch.stage_colour_start, &s.volume.stage_colour_start}) EXPECT_GT((*set)[3], (*set)[1]);
    for (std::uint32_t k = 0; k < s.colours(s.volume.colour_start); ++k)
        for (std::uint32_t a = s.volume.colour_start[k]; a < s.volume.colour_start[k + 1]; ++a)
            for (std::uint32_t b = a + 1; b < s.volume.colour_start[k + 1]; ++b)
                for (std::uint32_t i = 0; i < 4; ++i)
                    for (std::uint32_t j = 0; j < 4; ++j) ASSERT_NE(s.volume.particles[4 * a + i], s.volume.particles[4 * b + j]);
    JobSystem jobs(2);
    s.step(PbdSolver::colour_parallel, &jobs);
    const std::uint64_t per_colour =
        static_cast<std::uint64_t>(s.settings.iterations) * (s.colours(s.stretch.colour_start) + s.colours(s.volume.colour_start) + 1);
    EXPECT_LE(s.stats().sync_points, static_cast<std::uint64_t>(3 * s.settings.iterations + 2));
    EXPECT_GT(per_colour, 10 * s.stats().sync_points);
}

TEST(Pbd, AClothDropsOntoABoxAndACylinderAndRestsOnTheirTopsAtTheMargin) {
    // A fire blanket over a pan on a stove: a cloth laid flat above a box (the stove) with a
    // short cylinder (the pan) on it settles on the pan's top and the box's, its overhang
    // hanging down outside them -- never inside either.
    PbdSystem s;
    ClothSpec spec;
    spec.columns = spec.rows = 13;
    spec.origin = vec3(-0.6f, 1.2f, -0.6f);
    spec.u = vec3(1.2f, 0, 0);
    spec.v = vec3(0, 0, 1.2f);
    add_cloth(s, spec);
    const vec3 lo(-0.3f, 0.0f, -0.3f), hi(0.3f, 0.9f, 0.3f);
    s.colliders.push_back({Collider::Kind::box, lo, hi});
    s.colliders.push_back({Collider::Kind::cylinder, vec3(0, 0.9f, 0), vec3(0, 1.0f, 0), 0.12f});
    s.colliders.push_back({Collider::Kind::plane, vec3(0), vec3(0, 1, 0)});
    s.bending.compliance = 1e-2f;
    s.settings.damping = 1.0f;
    s.finalize();
    for (int k = 0; k < 300; ++k) s.step(PbdSolver::serial);
    const float margin = s.settings.collision_margin;
    float lowest_over_pan = 10, highest_over_pan = -10;
    for (const vec3& p : s.particles.position) {
        const bool in_box = p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y && p.z > lo.z && p.z < hi.z;
        EXPECT_FALSE(in_box) << p.x << " " << p.y << " " << p.z;
        const float r = std::sqrt(p.x * p.x + p.z * p.z);
        EXPECT_FALSE(r < 0.12f && p.y > 0.9f && p.y < 1.0f) << "inside the pan at " << p.x << " " << p.y << " " << p.z;
        if (r < 0.1f) {
            lowest_over_pan = std::min(lowest_over_pan, p.y);
            highest_over_pan = std::max(highest_over_pan, p.y);
        }
    }
    EXPECT_GE(lowest_over_pan, 1.0f + margin * 0.5f);  // resting on the pan's lid of cloth
    EXPECT_LT(highest_over_pan, 1.0f + margin + 0.02f);
    // The same bits from the colour-parallel solver (box and cylinder in its kernels too).
    PbdSystem t;
    add_cloth(t, spec);
    t.colliders = s.colliders;
    t.bending.compliance = s.bending.compliance;
    t.settings = s.settings;
    t.finalize();
    JobSystem jobs(2);
    for (int k = 0; k < 300; ++k) t.step(PbdSolver::colour_parallel, &jobs);
    EXPECT_EQ(t.state_hash(), s.state_hash());
}

TEST(Pbd, AHangingClothSettlesWithin1PercentOfItsRestLengths) {
    PbdSystem s;
    ClothSpec spec;
    spec.columns = spec.rows = 16;
    spec.u = vec3(1, 0, 0);
    spec.v = vec3(0, -1, 0);  // hanging straight down from its pinned first row
    spec.origin = vec3(0, 2, 0);
    spec.pin_first_row = true;
    add_cloth(s, spec);
    s.settings.damping = 2.0f;
    s.settings.substeps = 2;  // 5 ms: what it takes a 16-row chain of stiff PBD edges
    s.finalize();
    for (int k = 0; k < 300; ++k) s.step(PbdSolver::serial);
    EXPECT_LT(max_stretch_error(s), 0.01f);
}

TEST(Pbd, ASquashedTetrahedralBodyRecoversItsVolume) {
    PbdSystem s;
    add_block(s, vec3(0, 0.5f, 0), 0.5f, 4, 125.0f / 2.0f);
    s.colliders.push_back({Collider::Kind::plane, vec3(0, 0, 0), vec3(0, 1, 0)});
    s.finalize();
    const double rest = total_volume(s);
    for (auto& p : s.particles.position) p.y = 0.5f + (p.y - 0.5f) * 0.4f;  // squashed to 40 %
    for (auto& p : s.particles.previous) p = vec3(0.0f);
    EXPECT_LT(total_volume(s), 0.5 * rest);
    s.settings.damping = 1.0f;
    for (int k = 0; k < 100; ++k) s.step(PbdSolver::serial);
    EXPECT_NEAR(total_volume(s) / rest, 1.0, 0.01);
}

TEST(Pbd, XpbdStiffnessDoesNotDependOnTheIterationCount) {
    const auto sag = [](int iterations) {
        PbdSystem s;
        ClothSpec spec;
        spec.columns = 12;
        spec.rows = 12;
        spec.u = vec3(1, 0, 0);
        spec.v = vec3(0, -1, 0);
        spec.origin = vec3(0, 2, 0);
        spec.pin_first_row = true;
        spec.bending = false;
        add_cloth(s, spec);
        s.stretch.compliance = 2e-2f;  // soft: it stretches visibly under its own weight
        s.settings.iterations = iterations;
        s.settings.damping = 3.0f;
        s.finalize();
        for (int k = 0; k < 400; ++k) s.step(PbdSolver::serial);
        float lowest = 10;
        for (const vec3& p : s.particles.position) lowest = std::min(lowest, p.y);
        return 2.0f - lowest;
    };
    const float at4 = sag(4), at16 = sag(16);
    EXPECT_GT(at16, 1.05f);  // longer than the 1 m cloth: the compliance shows
    EXPECT_NEAR(at4 / at16, 1.0f, 0.05f);
}

TEST(Pbd, AbuseStaysFiniteAndBoundedAndBothSolversAgree) {
    const auto abused = [](PbdSolver solver, unsigned threads) {
        PbdSystem s;
        ClothSpec spec;
        spec.columns = spec.rows = 10;
        add_cloth(s, spec);
        add_block(s, vec3(3, 0, 0), 0.5f, 2, 10.0f);
        // Zero-length edges and coincident particles.
        const std::uint32_t a = s.particles.add(vec3(5, 5, 5), 1.0f), b = s.particles.add(vec3(5, 5, 5), 1.0f);
        s.add_stretch(a, b);
        s.add_stretch(a, a);
        s.finalize();
        // Inverted tetrahedra: mirror the block through x.
        for (std::size_t i = 0; i < s.particles.size(); ++i)
            if (s.particles.position[i].x > 2.5f) s.particles.position[i].x = 6.0f - s.particles.position[i].x;
        s.settings.dt = 0.1f;  // ten times the paper's step
        s.particles.force[3] = vec3(0, 1e6f, 0);
        s.particles.force[7] = vec3(std::numeric_limits<float>::quiet_NaN(), 0, 0);
        JobSystem jobs(threads);
        for (int k = 0; k < 50; ++k) s.step(solver, &jobs);
        for (std::size_t i = 0; i < s.particles.size(); ++i) {
            EXPECT_TRUE(std::isfinite(s.particles.position[i].x) && std::isfinite(s.particles.position[i].y) &&
                        std::isfinite(s.particles.position[i].z))
                << i;
            EXPECT_LE(glm::length(s.particles.velocity[i]), s.settings.max_speed * 1.5f) << i;
        }
        EXPECT_GT(s.stats().skipped_degenerate, 0u);
        EXPECT_GT(s.stats().clamped_speed, 0u);
        return std::pair{s.state_hash(), s.stats().skipped_degenerate};
    };
    const auto serial = abused(PbdSolver::serial, 1);
    EXPECT_EQ(abused(PbdSolver::colour_parallel, 1), serial);
    EXPECT_EQ(abused(PbdSolver::colour_parallel, 2), serial);
}

TEST(Grab, PicksTheNearestMovableParticleAlongTheRayAndDragsTheClothAfterIt) {
    PbdSystem s;
    ClothSpec spec;
    spec.columns = spec.rows = 10;
    spec.u = vec3(1, 0, 0);
    spec.v = vec3(0, -1, 0);
    spec.origin = vec3(0, 2, 0);
    spec.pin_first_row = true;
    add_cloth(s, spec);
    s.settings.gravity = vec3(0.0f);
    s.finalize();
    // Looking along -z at the cloth's bottom-right corner (particle 99 at (1, 1, 0)).
    const vec3 eye(1.0f, 1.0f, 3.0f), ahead(0, 0, -1);
    const auto pick = pick_particle(s.particles, eye, ahead, 0.05f);
    ASSERT_TRUE(pick.has_value());
    EXPECT_EQ(pick->particle, 99u);
    EXPECT_NEAR(pick->distance, 3.0f, 1e-5f);
    EXPECT_FALSE(pick_particle(s.particles, eye, -ahead, 0.05f).has_value());  // behind the eye
    EXPECT_FALSE(pick_particle(s.particles, vec3(0.0f, 2.0f, 3.0f), ahead, 0.05f));  // only pinned particles there
    ParticleGrab grab;
    const float inverse_mass = s.particles.inv_mass[99];
    ASSERT_TRUE(grab.grab(s, eye, ahead, 0.05f));
    EXPECT_EQ(s.particles.inv_mass[99], 0.0f);
    // Swing the ray up: the corner follows it at 3 m, folding up; its neighbour is pulled along.
    const vec3 moved_ahead = glm::normalize(vec3(0, 1, -3));
    JobSystem jobs(2);
    for (int k = 0; k < 60; ++k) {
        grab.drag(s, eye, moved_ahead);
        s.step(PbdSolver::colour_parallel, &jobs);
    }
    EXPECT_NEAR(glm::length(s.particles.position[99] - (eye + 3.0f * moved_ahead)), 0.0f, 1e-5f);
    EXPECT_GT(s.particles.position[99].y, 1.9f);
    EXPECT_GT(s.particles.position[98].y, 1.15f);
    grab.release(s);
    EXPECT_FALSE(grab.holding());
    EXPECT_EQ(s.particles.inv_mass[99], inverse_mass);
}

TEST(Grab, TheWorldsGrabTakesTheNearestBodyHoldsWhilePressedAndLetsGo) {
    World world;
    const auto body = [&](float z) {
        auto system = std::make_shared<PbdSystem>();
        ClothSpec spec;
        spec.columns = spec.rows = 6;
        spec.u = vec3(1, 0, 0);
        spec.v = vec3(0, -1, 0);
        spec.origin = vec3(0, 2, z);
        spec.pin_first_row = true;
        add_cloth(*system, spec);
        system->finalize();
        const Entity e = world.create();
        world.add<SoftBody>(e, SoftBody{system, {}, PbdSolver::serial});
        return e;
    };
    const Entity far = body(-1.0f), near = body(0.0f);
    SoftBodyGrab state;
    const vec3 eye(1.0f, 1.0f, 3.0f), ahead(0, 0, -1);
    update_soft_body_grab(world, state, eye, ahead, true);
    ASSERT_TRUE(state.grab.holding());
    EXPECT_EQ(state.body, near);
    EXPECT_EQ(world.try_get<SoftBody>(near)->system->particles.inv_mass[state.grab.particle()], 0.0f);
    update_soft_body_grab(world, state, eye, glm::normalize(vec3(0.2f, 0, -1)), true);
    EXPECT_GT(world.try_get<SoftBody>(near)->system->particles.position[state.grab.particle()].x, 1.3f);
    const std::uint32_t held = state.grab.particle();
    update_soft_body_grab(world, state, eye, ahead, false);
    EXPECT_FALSE(state.grab.holding());
    EXPECT_GT(world.try_get<SoftBody>(near)->system->particles.inv_mass[held], 0.0f);
    EXPECT_TRUE(world.try_get<SoftBody>(far)->system->particles.inv_mass[35] > 0.0f);
    update_soft_body_grab(world, state, eye, vec3(0, 1, 0), true);  // pressed at the sky: nothing
    EXPECT_FALSE(state.grab.holding());
}

TEST(SoftBodySystem, AbuseIsWarnedOfAtTheFirstTimeAndEachTenfoldNotEveryStep) {
    World world;
    auto system = std::make_shared<PbdSystem>();
    const std::uint32_t a = system->particles.add(vec3(0.0f), 1.0f), b = system->particles.add(vec3(0.0f), 1.0f);
    system->add_stretch(a, b);  // zero length: skipped every iteration
    system->particles.force[a] = vec3(0, 1e9f, 0);  // clamped every step
    system->finalize();
    const Entity e = world.create();
    world.add<SoftBody>(e, SoftBody{system, {}, PbdSolver::serial});
    Schedule schedule;
    add_soft_body_systems(schedule);
    std::vector<std::string> warnings;
    const LogSink previous = set_log_sink([&](LogLevel level, std::string_view, std::string_view message) {
        if (level == LogLevel::warn) warnings.emplace_back(message);
    });
    FrameContext step;
    step.dt = 0.01;
    for (int k = 0; k < 100; ++k) schedule.run_phase(Phase::fixed_update, world, step);
    set_log_sink(previous);
    // 100 steps: 16 skips a step (16 iterations), warned at 16, 112, 1008; a clamp a step, warned at 1, 10, 100.
    std::size_t skipped = 0, clamped = 0;
    for (const std::string& w : warnings) {
        if (w.find("degenerate constraints skipped") != std::string::npos) ++skipped;
        if (w.find("speeds clamped") != std::string::npos) ++clamped;
    }
    EXPECT_EQ(skipped, 3u);
    EXPECT_EQ(clamped, 3u);
    EXPECT_EQ(warnings.size(), 6u);
    for (const vec3& p : system->particles.position) EXPECT_TRUE(std::isfinite(p.y));
}
