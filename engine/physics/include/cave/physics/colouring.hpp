#pragma once
// Graph colouring of constraints for the parallel Gauss-Seidel solver (Fratarcangeli &
// Pellacini 2014, section 4): a node per constraint, an edge where two constraints share a
// particle; constraints of one colour share no particle, so they can be solved at once.
// Greedy first-fit in a vertex order: input order, or the smallest-last order of Matula &
// Beck (1983), which needs at most 1 + max over subgraphs of the minimum degree colours.
#include <cstdint>
#include <span>
#include <vector>

namespace cave {

enum class ColouringOrder { input, smallest_last };

struct Colouring {
    std::vector<std::uint32_t> colour;  // per constraint
    std::uint32_t colours = 0;
};

// `particles` holds `arity` particle indices per constraint (2 for stretch, 4 for bending
// and tetrahedra); `particle_count` bounds them.
Colouring colour_constraints(std::span<const std::uint32_t> particles, std::uint32_t arity, std::uint32_t particle_count, ColouringOrder order);

// True if no two constraints of one colour share a particle.
bool colouring_valid(std::span<const std::uint32_t> particles, std::uint32_t arity, const Colouring& c);

}  // namespace cave
