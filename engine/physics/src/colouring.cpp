#include "cave/physics/colouring.hpp"

#include <algorithm>

namespace cave {

namespace {

// Constraint adjacency in CSR form, built through the particle -> constraints incidence.
struct Graph {
    std::vector<std::uint32_t> offsets, neighbours;
};

Graph build_graph(std::span<const std::uint32_t> particles, std::uint32_t arity, std::uint32_t particle_count) {
    const std::size_t n = particles.size() / arity;
    std::vector<std::uint32_t> inc_offsets(particle_count + 1u, 0);
    for (std::uint32_t p : particles) ++inc_offsets[p + 1u];
    for (std::size_t i = 1; i < inc_offsets.size(); ++i) inc_offsets[i] += inc_offsets[i - 1];
    std::vector<std::uint32_t> incidence(particles.size()), fill(inc_offsets.begin(), inc_offsets.end() - 1);
    for (std::size_t c = 0; c < n; ++c)
        for (std::uint32_t k = 0; k < arity; ++k) incidence[fill[particles[c * arity + k]]++] = static_cast<std::uint32_t>(c);
    Graph g;
    g.offsets.assign(n + 1, 0);
    g.neighbours.reserve(n * arity * 8);
    // Rows are appended in constraint order, so CSR comes out directly; a stamp per
    // constraint removes duplicates without sorting.
    std::vector<std::uint32_t> stamp(n, ~0u);
    for (std::size_t c = 0; c < n; ++c) {
        for (std::uint32_t k = 0; k < arity; ++k) {
            const std::uint32_t p = particles[c * arity + k];
            for (std::uint32_t i = inc_offsets[p]; i < inc_offsets[p + 1]; ++i) {
                const std::uint32_t other = incidence[i];
                if (other == c || stamp[other] == c) continue;
                stamp[other] = static_cast<std::uint32_t>(c);
                g.neighbours.push_back(other);
            }
        }
        g.offsets[c + 1] = static_cast<std::uint32_t>(g.neighbours.size());
    }
    return g;
}

// Matula & Beck: repeatedly remove a vertex of minimum remaining degree; colour in the
// reverse of the removal order. Degree buckets as one array sorted by degree with bucket
// starts (Batagelj & Zaversnik's layout): removing a neighbour's edge moves it to the
// front of its bucket and shifts the bucket start, O(1) in contiguous memory, O(V + E)
// in all. A neighbour whose degree falls below the current minimum joins the queue of
// vertices removed next.
std::vector<std::uint32_t> smallest_last_order(const Graph& g) {
    const std::size_t n = g.offsets.size() - 1;
    std::vector<std::uint32_t> degree(n);
    std::uint32_t max_degree = 0;
    for (std::size_t v = 0; v < n; ++v) {
        degree[v] = g.offsets[v + 1] - g.offsets[v];
        max_degree = std::max(max_degree, degree[v]);
    }
    std::vector<std::uint32_t> bin(max_degree + 2u, 0), vert(n), pos(n);
    for (std::size_t v = 0; v < n; ++v) ++bin[degree[v] + 1u];
    for (std::size_t d = 1; d < bin.size(); ++d) bin[d] += bin[d - 1];  // bin[d]: first position of degree d
    {
        std::vector<std::uint32_t> fill(bin.begin(), bin.end() - 1);
        for (std::size_t v = 0; v < n; ++v) {  // stable: ties in input order
            pos[v] = fill[degree[v]]++;
            vert[pos[v]] = static_cast<std::uint32_t>(v);
        }
    }
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t v = vert[i];
        order[n - 1 - i] = v;  // removed last is coloured first
        const std::uint32_t level = degree[v];
        for (std::uint32_t k = g.offsets[v]; k < g.offsets[v + 1]; ++k) {
            const std::uint32_t u = g.neighbours[k];
            if (pos[u] <= i) continue;  // already removed
            const std::uint32_t du = degree[u];
            if (du >= level && du > 0) {
                // Swap u with the first vertex of its bucket, then shrink the bucket from the front.
                const std::uint32_t first = std::max<std::uint32_t>(bin[du], static_cast<std::uint32_t>(i + 1));
                const std::uint32_t w = vert[first];
                if (w != u) {
                    vert[pos[u]] = w;
                    pos[w] = pos[u];
                    vert[first] = u;
                    pos[u] = first;
                }
                bin[du] = first + 1;
            }
            if (du > 0) --degree[u];
        }
    }
    return order;
}

}  // namespace

Colouring colour_constraints(std::span<const std::uint32_t> particles, std::uint32_t arity, std::uint32_t particle_count, ColouringOrder order) {
    const std::size_t n = particles.size() / arity;
    Colouring c;
    c.colour.assign(n, ~0u);
    if (n == 0) return c;
    const Graph g = build_graph(particles, arity, particle_count);
    std::vector<std::uint32_t> sequence;
    if (order == ColouringOrder::smallest_last) {
        sequence = smallest_last_order(g);
    } else {
        sequence.resize(n);
        for (std::size_t i = 0; i < n; ++i) sequence[i] = static_cast<std::uint32_t>(i);
    }
    std::vector<std::uint32_t> mark;  // mark[colour] == v + 1: colour used by a neighbour of v
    for (std::uint32_t v : sequence) {
        for (std::uint32_t i = g.offsets[v]; i < g.offsets[v + 1]; ++i) {
            const std::uint32_t col = c.colour[g.neighbours[i]];
            if (col == ~0u) continue;
            if (col >= mark.size()) mark.resize(col + 1u, 0);
            mark[col] = v + 1;
        }
        std::uint32_t col = 0;
        while (col < mark.size() && mark[col] == v + 1) ++col;
        c.colour[v] = col;
        c.colours = std::max(c.colours, col + 1);
    }
    return c;
}

bool colouring_valid(std::span<const std::uint32_t> particles, std::uint32_t arity, const Colouring& c) {
    std::uint32_t max_particle = 0;
    for (std::uint32_t p : particles) max_particle = std::max(max_particle, p);
    std::vector<std::uint32_t> owner(max_particle + 1u);
    for (std::uint32_t col = 0; col < c.colours; ++col) {
        std::fill(owner.begin(), owner.end(), ~0u);
        for (std::size_t k = 0; k < c.colour.size(); ++k) {
            if (c.colour[k] != col) continue;
            for (std::uint32_t a = 0; a < arity; ++a) {
                std::uint32_t& o = owner[particles[k * arity + a]];
                if (o != ~0u && o != k) return false;
                o = static_cast<std::uint32_t>(k);
            }
        }
    }
    return true;
}

}  // namespace cave
