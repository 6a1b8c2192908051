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
// reverse of the removal order. Bucket queue: O(V + E).
std::vector<std::uint32_t> smallest_last_order(const Graph& g) {
    const std::size_t n = g.offsets.size() - 1;
    std::vector<std::uint32_t> degree(n);
    std::uint32_t max_degree = 0;
    for (std::size_t v = 0; v < n; ++v) {
        degree[v] = g.offsets[v + 1] - g.offsets[v];
        max_degree = std::max(max_degree, degree[v]);
    }
    // Doubly linked buckets by degree.
    std::vector<std::int64_t> head(max_degree + 1u, -1), next(n, -1), prev(n, -1);
    const auto insert = [&](std::uint32_t v) {
        next[v] = head[degree[v]];
        prev[v] = -1;
        if (head[degree[v]] >= 0) prev[static_cast<std::size_t>(head[degree[v]])] = v;
        head[degree[v]] = v;
    };
    const auto remove = [&](std::uint32_t v) {
        if (prev[v] >= 0) next[static_cast<std::size_t>(prev[v])] = next[v];
        else head[degree[v]] = next[v];
        if (next[v] >= 0) prev[static_cast<std::size_t>(next[v])] = prev[v];
    };
    for (std::size_t v = n; v-- > 0;) insert(static_cast<std::uint32_t>(v));  // so that ties go in input order
    std::vector<char> removed(n, 0);
    std::vector<std::uint32_t> order(n);
    std::uint32_t low = 0;
    for (std::size_t k = n; k-- > 0;) {
        while (head[low] < 0) ++low;
        const auto v = static_cast<std::uint32_t>(head[low]);
        remove(v);
        removed[v] = 1;
        order[k] = v;  // removed last is coloured first
        for (std::uint32_t i = g.offsets[v]; i < g.offsets[v + 1]; ++i) {
            const std::uint32_t u = g.neighbours[i];
            if (removed[u]) continue;
            remove(u);
            --degree[u];
            insert(u);
            low = std::min(low, degree[u]);
        }
    }
    return order;
}

}  // namespace

Colouring colour_constraints(std::span<const std::uint32_t> particles, std::uint32_t arity, std::uint32_t particle_count,
                             ColouringOrder order) {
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
