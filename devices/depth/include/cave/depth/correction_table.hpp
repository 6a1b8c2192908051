#pragma once
// Avetisyan et al.'s per-pixel, per-depth lookup table T[x, y, d] (eq. 8): what the depth
// camera measured at a pixel -> what the tracked checkerboard says is true there.
//
// A full 640 x 480 x 1024 table is ~600 MiB and could never be filled by hand-held board
// sweeps, so it is stored sub-sampled: nodes every `cell_px` pixels (16: 41 x 31 nodes) and
// depth bins of `bin_mm` (50 mm, 0.4-6 m: 112 bins), each holding the mean correction (true
// minus measured z, mm) of the observations splatted into it trilinearly. Cells no
// observation reached are interpolated along depth, then from neighbouring nodes. Applying
// it reads a dense copy (4 mm steps, quarter-millimetre integers, ~3.5 MiB) bilinearly in
// the image. The paper stores distances; frames carry z-depth, so observed distances are
// turned into z along the pixel's ray before they go in.
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "cave/depth/checkerboard.hpp"
#include "cave/hal/depth_frame_pool.hpp"

namespace cave {

struct CorrectionTableLayout {
    std::uint32_t width = 640, height = 480;
    std::uint32_t cell_px = 16;
    float min_mm = 400.0f, max_mm = 6000.0f, bin_mm = 50.0f;
};

struct CorrectionCoverage {
    std::uint32_t cells = 0;  // nodes x depth bins
    std::uint32_t observed = 0;  // cells some observation reached
    std::uint64_t observations = 0;
    double fraction() const { return cells ? static_cast<double>(observed) / cells : 0.0; }
};

class DepthCorrectionTable {
public:
    DepthCorrectionTable() = default;
    DepthCorrectionTable(const CorrectionTableLayout& layout, const DepthIntrinsics& intrinsics);

    // Eq. 8, one observation: ignored when its pixel or depth is outside the table.
    void add(const DepthObservation& o);
    void add(std::span<const DepthObservation> observations) {
        for (const auto& o : observations) add(o);
    }
    // Interpolates the cells no observation reached and builds the lookup. Call after the
    // last add() and before apply(); adding more later needs another finish().
    void finish();
    bool finished() const { return !dense_.empty(); }

    // Corrects a frame in place (millimetres, the table's size); readings outside the
    // table's depth range are left as they are. With AVX2 (checked at run time) 8 pixels
    // at a time, the same bit for bit as the scalar loop (`vectorised` false: scalar only).
    void apply(std::span<std::uint16_t> mm, bool vectorised = true) const;
    // The correction (mm) the table gives at a pixel for a measured depth.
    float correction_mm(float u, float v, float measured_mm) const;

    const CorrectionTableLayout& layout() const { return layout_; }
    const DepthIntrinsics& intrinsics() const { return intrinsics_; }
    CorrectionCoverage coverage() const;
    std::uint32_t nodes_x() const { return nx_; }
    std::uint32_t nodes_y() const { return ny_; }
    std::uint32_t bins() const { return nb_; }
    // Was cell (node, bin) reached by an observation (not interpolated)?
    bool observed(std::uint32_t node_x, std::uint32_t node_y, std::uint32_t bin) const { return weight_[cell(node_x, node_y, bin)] >= min_weight; }

    // A binary file (magic "CAVEDLT2"; pinhole-only "CAVEDLT1" files still load); load() throws std::runtime_error naming the file and
    // what is wrong with it.
    void save(const std::filesystem::path& path) const;
    static DepthCorrectionTable load(const std::filesystem::path& path);

private:
    static constexpr float min_weight = 0.05f;
    // The nodes across and down and the depth bins a layout has.
    static void grid(const CorrectionTableLayout& layout, std::uint32_t& nx, std::uint32_t& ny, std::uint32_t& nb);
    static constexpr float dense_step_mm = 4.0f;
    void build_dense();
    // The eight cells about (pixel, measured depth) with their trilinear weights.
    template <class F>
    void for_each_cell_around(float u, float v, float measured_mm, F&& visit) const;
    std::size_t cell(std::uint32_t x, std::uint32_t y, std::uint32_t b) const { return (static_cast<std::size_t>(y) * nx_ + x) * nb_ + b; }

    CorrectionTableLayout layout_;
    DepthIntrinsics intrinsics_;
    std::uint32_t nx_ = 0, ny_ = 0, nb_ = 0;
    std::vector<float> sum_, weight_;  // per cell: weighted corrections and weights
    std::vector<float> value_;  // per cell after finish(): the correction, mm
    std::uint64_t observations_ = 0;
    std::uint32_t dense_bins_ = 0;
    std::vector<std::int16_t> dense_;  // per node, per 4 mm: quarter millimetres
    std::vector<std::int32_t> column_node_;  // per image column: its left node
    std::vector<std::int32_t> column_weight_;  // and the right node's weight, in 1/cell_px
};

}  // namespace cave
