#pragma once
// The navigation graph walkers plan on (the paper's "graph-mesh with static way points
// and several destiny nodes"): nodes on the floor plane, undirected edges weighted by
// their length, and A* with the straight-line distance as heuristic (admissible and
// consistent, so the first time the goal is popped its path is optimal).
//
// A node may be a *portal*: a door or a gap between two end points (the jambs) rather
// than one point. Walkers then head for the part of the opening they can pass through,
// not for its middle -- a crowd funnelling into a door uses the whole width, and nobody
// pressed against the wall beside it turns back to reach a point in front of it.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cave/core/math.hpp"

namespace cave {

class NavigationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class WaypointGraph {
public:
    using Node = std::uint32_t;

    Node add_node(vec2 position);
    // A portal between its end points a and b (a door's jambs); its position is the middle.
    // Throws NavigationError for non-finite or coincident end points.
    Node add_portal(vec2 a, vec2 b);
    // An undirected edge; cost = its length unless given (>= the length keeps A* optimal).
    // Throws NavigationError for an unknown node or a negative/non-finite cost.
    void add_edge(Node a, Node b, std::optional<float> cost = std::nullopt);
    void add_destination(Node n);

    std::size_t node_count() const { return positions_.size(); }
    vec2 position(Node n) const { return positions_[n]; }
    bool is_portal(Node n) const { return ends_[n][0] != ends_[n][1]; }
    // A portal's end points; a plain node's are both its position.
    vec2 end_a(Node n) const { return ends_[n][0]; }
    vec2 end_b(Node n) const { return ends_[n][1]; }
    std::span<const Node> destinations() const { return destinations_; }
    // Every undirected edge once, as (lower node, higher node), in node order.
    std::vector<std::pair<Node, Node>> edge_list() const;

    // The node nearest to p (ties: the lower index); nullopt for an empty graph.
    std::optional<Node> nearest(vec2 p) const;

    // The cheapest path from `from` to `to`, both included; empty if `to` is unreachable.
    std::vector<Node> find_path(Node from, Node to) const;
    float path_cost(std::span<const Node> path) const;
    // The cost of the cheapest path from every node to `to` (infinity where unreachable):
    // Dijkstra from `to` over the undirected edges.
    std::vector<float> costs_to(Node to) const;

    // Nodes from which no destination can be reached (a walker placed there would never
    // arrive). Empty when every node reaches some destination.
    std::vector<Node> nodes_without_destination() const;

private:
    struct Edge {
        Node to;
        float cost;
    };
    std::vector<vec2> positions_;
    std::vector<std::array<vec2, 2>> ends_;
    std::vector<std::vector<Edge>> edges_;
    std::vector<Node> destinations_;
};

}  // namespace cave
