#pragma once
// The `keep` nearest of the points a grid query visits, ordered by distance and then by
// rank: the set, and the order, in which avoidance hands neighbours to ORCA.
//
// Why not an insertion into a sorted array as the points arrive (what RVO2 does)? In a
// crowd about half the visited points are in range and each one's place in the list is a
// coin toss, so that loop was one mispredicted branch after another -- the largest single
// cost of the avoidance step. Here a point is appended without a branch (the counter moves
// on only when it is in range), and the few candidates are then ordered by counting, for
// each, how many others come before it: a fixed amount of branch-free work. The result is
// the same list, bit for bit: distance then rank is a total order (ranks are distinct).
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>

#include "cave/core/lanes.hpp"
#include "cave/core/math.hpp"

namespace cave {

class NearestNeighbours {
public:
    static constexpr std::size_t max_keep = 32;

    explicit NearestNeighbours(std::size_t keep) : keep_(std::min(keep, max_keep)) {}

    // Offers the points of ranks [first, last): those within sqrt(r2) of `centre`, other
    // than `self`, become candidates.
    void offer_run(std::span<const vec2> points, std::uint32_t first, std::uint32_t last, vec2 centre, float r2, std::uint32_t self) {
        for (std::uint32_t k = first; k < last; ++k) {
            if (count_ == capacity) reduce();  // only in very dense crowds
            const vec2 d = points[k] - centre;
            const float d2 = d.x * d.x + d.y * d.y;
            distance_sq_[count_] = d2;
            rank_[count_] = static_cast<std::int32_t>(k);
            count_ += static_cast<std::size_t>((d2 <= r2) & (k != self));
        }
    }

    // Writes the ranks of the nearest candidates (at most keep), nearest first; returns how
    // many it wrote. Ends the query: the next offer starts a new one.
    std::size_t finish(std::uint32_t* ranks) {
        if (count_ > counting_limit) reduce();
        const std::size_t n = count_;
        // Pad to whole vectors with candidates that come after every real one.
        for (std::size_t j = n; j < n + lane_count; ++j) {
            distance_sq_[j] = std::numeric_limits<float>::infinity();
            rank_[j] = 0;
        }
        // A candidate's place is the number of candidates before it (nearer, or as near with
        // a lower rank), counted four at a time; places past keep share one spare slot.
        std::array<std::uint32_t, max_keep + 1> placed;
        for (std::size_t i = 0; i < n; ++i) {
            const float di = distance_sq_[i];
            const std::int32_t ki = rank_[i];
            Ints before{};
            for (std::size_t j = 0; j < n; j += lane_count) {
                Floats dj;
                Ints kj;
                std::memcpy(&dj, &distance_sq_[j], sizeof dj);
                std::memcpy(&kj, &rank_[j], sizeof kj);
                before -= (dj < di) | ((dj == di) & (kj < ki));  // a true lane is -1
            }
            std::int32_t total = 0;
            for (std::size_t l = 0; l < lane_count; ++l) total += before[l];
            placed[std::min(static_cast<std::size_t>(total), keep_)] = static_cast<std::uint32_t>(ki);
        }
        const std::size_t m = std::min(n, keep_);
        std::copy_n(placed.begin(), m, ranks);
        count_ = 0;
        return m;
    }

private:
    static constexpr std::size_t capacity = 256;
    static constexpr std::size_t counting_limit = 24;  // beyond it, a selection first costs less
    static constexpr std::size_t lane_count = lanes::width;
    using Floats = lanes::Floats;
    using Ints = lanes::Ints;

    // Keeps only the keep nearest candidates (in no particular order).
    void reduce() {
        if (count_ <= keep_) return;
        std::array<std::uint64_t, capacity> keys;  // distance bits (non-negative: ordered as the values) above the rank
        for (std::size_t j = 0; j < count_; ++j)
            keys[j] = (std::uint64_t{std::bit_cast<std::uint32_t>(distance_sq_[j])} << 32) | static_cast<std::uint32_t>(rank_[j]);
        std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(keep_), keys.begin() + static_cast<std::ptrdiff_t>(count_));
        for (std::size_t j = 0; j < keep_; ++j) {
            distance_sq_[j] = std::bit_cast<float>(static_cast<std::uint32_t>(keys[j] >> 32));
            rank_[j] = static_cast<std::int32_t>(keys[j] & 0xffffffffu);
        }
        count_ = keep_;
    }

    // Candidates [0, count_), the arrays padded for whole vectors.
    alignas(16) std::array<float, capacity + lane_count> distance_sq_;
    alignas(16) std::array<std::int32_t, capacity + lane_count> rank_;
    std::size_t count_ = 0;
    std::size_t keep_;
};

}  // namespace cave
