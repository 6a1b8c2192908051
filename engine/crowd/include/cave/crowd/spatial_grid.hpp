#pragma once
// A uniform grid over 2-D points for radius queries, rebuilt from scratch each step.
//
// build() counting-sorts the point indices by cell (two passes, no per-point allocation
// once the arrays have grown), so a query walks the few cells a disc overlaps and reads
// each cell's points contiguously. Points inside a cell keep their index order, which
// makes every query's visiting order -- and so everything computed from it -- depend
// only on the positions, never on the thread that asks.
#include <cstdint>
#include <span>
#include <vector>

#include "cave/core/math.hpp"

namespace cave {

class SpatialGrid {
public:
    // cell_size: the query radius most callers use (a query then visits 3x3 cells).
    // Non-finite points are kept out of the grid (never found by a query).
    void build(std::span<const vec2> points, float cell_size);

    // Calls fn(index) for every point within `radius` of `centre` (distance <= radius),
    // cell by cell in row order, in index order inside a cell.
    template <class Fn>
    void for_each_within(vec2 centre, float radius, Fn&& fn) const;

    std::size_t size() const { return points_.size(); }
    float cell_size() const { return cell_; }

private:
    std::int32_t cell_x(float x) const;
    std::int32_t cell_y(float y) const;

    std::span<const vec2> points_;
    float cell_ = 1.0f;
    vec2 origin_{0.0f};
    std::int32_t columns_ = 0, rows_ = 0;
    std::vector<std::uint32_t> cell_start_;  // columns*rows + 1 offsets into sorted_
    std::vector<std::uint32_t> sorted_;      // point indices grouped by cell
    std::vector<std::uint32_t> cell_of_;     // scratch: each point's cell (UINT32_MAX: left out)
};

template <class Fn>
void SpatialGrid::for_each_within(vec2 centre, float radius, Fn&& fn) const {
    if (columns_ == 0) return;
    const float r2 = radius * radius;
    const std::int32_t x0 = cell_x(centre.x - radius), x1 = cell_x(centre.x + radius);
    const std::int32_t y0 = cell_y(centre.y - radius), y1 = cell_y(centre.y + radius);
    for (std::int32_t y = y0; y <= y1; ++y) {
        for (std::int32_t x = x0; x <= x1; ++x) {
            const auto cell = static_cast<std::size_t>(y) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(x);
            for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
                const std::uint32_t i = sorted_[k];
                const vec2 d = points_[i] - centre;
                if (d.x * d.x + d.y * d.y <= r2) fn(i);
            }
        }
    }
}

}  // namespace cave
