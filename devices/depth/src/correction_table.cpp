#include "cave/depth/correction_table.hpp"

#include "correction_row.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace cave {

namespace {

// Version 2 adds the lens's five distortion coefficients after the pinhole; version 1
// files (pinhole only) still load.
constexpr char magic[8] = {'C', 'A', 'V', 'E', 'D', 'L', 'T', '2'};
constexpr char magic_v1[8] = {'C', 'A', 'V', 'E', 'D', 'L', 'T', '1'};

// The cell coordinate of a value along an axis whose cells are `step` apart: the lower
// cell and the weight of the upper one, kept inside [0, cells - 1].
void split(float g, std::uint32_t cells, std::uint32_t& lower, float& upper_weight) {
    const float top = static_cast<float>(cells - 1);
    if (cells < 2 || g <= 0.0f) {
        lower = 0, upper_weight = 0.0f;
        return;
    }
    if (g >= top) {
        lower = cells - 2, upper_weight = 1.0f;
        return;
    }
    const float f = std::floor(g);
    lower = static_cast<std::uint32_t>(f);
    upper_weight = g - f;
}

}  // namespace

template <class F>
void DepthCorrectionTable::for_each_cell_around(float u, float v, float measured_mm, F&& visit) const {
    std::uint32_t i, j, b;
    float fx, fy, fd;
    const auto cell_px = static_cast<float>(layout_.cell_px);
    split(u / cell_px, nx_, i, fx);
    split(v / cell_px, ny_, j, fy);
    split((measured_mm - layout_.min_mm) / layout_.bin_mm - 0.5f, nb_, b, fd);
    for (std::uint32_t dy = 0; dy < 2; ++dy)
        for (std::uint32_t dx = 0; dx < 2; ++dx)
            for (std::uint32_t db = 0; db < 2; ++db) {
                const float w = (dx ? fx : 1.0f - fx) * (dy ? fy : 1.0f - fy) * (db ? fd : 1.0f - fd);
                if (w > 0.0f) visit(cell(i + dx, j + dy, b + db), w);
            }
}

void DepthCorrectionTable::grid(const CorrectionTableLayout& layout, std::uint32_t& nx, std::uint32_t& ny, std::uint32_t& nb) {
    nx = (layout.width - 1 + layout.cell_px - 1) / layout.cell_px + 1;
    ny = (layout.height - 1 + layout.cell_px - 1) / layout.cell_px + 1;
    // (Clamped before the cast: a float past the integer's range has no integer to be.)
    const float bins = std::ceil((layout.max_mm - layout.min_mm) / layout.bin_mm);
    nb = bins >= 2.0f && bins < 1e9f ? static_cast<std::uint32_t>(bins) : bins >= 1e9f ? 1000000000u : 2u;
}

DepthCorrectionTable::DepthCorrectionTable(const CorrectionTableLayout& layout, const DepthIntrinsics& intrinsics)
    : layout_(layout), intrinsics_(intrinsics) {
    if (layout.cell_px == 0 || layout.width < 2 || layout.height < 2 || !(layout.bin_mm > 0.0f) || !(layout.max_mm > layout.min_mm))
        throw std::invalid_argument("depth correction table: a bad layout");
    grid(layout, nx_, ny_, nb_);
    const std::size_t cells = static_cast<std::size_t>(nx_) * ny_ * nb_;
    sum_.assign(cells, 0.0f);
    weight_.assign(cells, 0.0f);
}

void DepthCorrectionTable::add(const DepthObservation& o) {
    const float u = o.pixel.x, v = o.pixel.y, d = o.measured_mm;
    if (!(u >= 0.0f && v >= 0.0f && u <= static_cast<float>(layout_.width - 1) && v <= static_cast<float>(layout_.height - 1))) return;
    if (!(d >= layout_.min_mm && d < layout_.max_mm) || !(o.true_distance_m > 0.0f)) return;
    // Eq. 8 stores the true distance; this table holds z-depth, the frames' quantity.
    const float true_z_mm = 1000.0f * distance_to_z(o.pixel, o.true_distance_m, intrinsics_);
    const float correction = true_z_mm - d;

    for_each_cell_around(u, v, d, [&](std::size_t c, float w) {
        sum_[c] += w * correction;
        weight_[c] += w;
    });
    ++observations_;
}

void DepthCorrectionTable::finish() {
    const float none = std::numeric_limits<float>::quiet_NaN();
    value_.assign(sum_.size(), none);
    for (std::size_t c = 0; c < sum_.size(); ++c)
        if (weight_[c] >= min_weight) value_[c] = sum_[c] / weight_[c];

    // Along depth, per node: linear between observed bins, constant beyond them.
    std::vector<std::uint8_t> has_profile(static_cast<std::size_t>(nx_) * ny_, 0);
    for (std::uint32_t y = 0; y < ny_; ++y)
        for (std::uint32_t x = 0; x < nx_; ++x) {
            float* p = &value_[cell(x, y, 0)];
            int last = -1;
            for (int b = 0; b < static_cast<int>(nb_); ++b) {
                if (std::isnan(p[b])) continue;
                if (last < 0) {
                    for (int k = 0; k < b; ++k) p[k] = p[b];
                } else {
                    for (int k = last + 1; k < b; ++k)
                        p[k] = p[last] + (p[b] - p[last]) * static_cast<float>(k - last) / static_cast<float>(b - last);
                }
                last = b;
            }
            if (last < 0) continue;
            for (int k = last + 1; k < static_cast<int>(nb_); ++k) p[k] = p[last];
            has_profile[static_cast<std::size_t>(y) * nx_ + x] = 1;
        }
    // Nodes no observation reached at any depth: grown in from their neighbours.
    for (bool changed = true; changed;) {
        changed = false;
        std::vector<std::uint8_t> next = has_profile;
        for (std::uint32_t y = 0; y < ny_; ++y)
            for (std::uint32_t x = 0; x < nx_; ++x) {
                if (has_profile[static_cast<std::size_t>(y) * nx_ + x]) continue;
                std::uint32_t sources[4][2];
                int n = 0;
                const int offsets[4][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
                for (const auto& o : offsets) {
                    const int sx = static_cast<int>(x) + o[0], sy = static_cast<int>(y) + o[1];
                    if (sx < 0 || sy < 0 || sx >= static_cast<int>(nx_) || sy >= static_cast<int>(ny_)) continue;
                    if (!has_profile[static_cast<std::size_t>(sy) * nx_ + static_cast<std::size_t>(sx)]) continue;
                    sources[n][0] = static_cast<std::uint32_t>(sx), sources[n][1] = static_cast<std::uint32_t>(sy);
                    ++n;
                }
                if (n == 0) continue;
                for (std::uint32_t b = 0; b < nb_; ++b) {
                    float s = 0.0f;
                    for (int k = 0; k < n; ++k) s += value_[cell(sources[k][0], sources[k][1], b)];
                    value_[cell(x, y, b)] = s / static_cast<float>(n);
                }
                next[static_cast<std::size_t>(y) * nx_ + x] = 1;
                changed = true;
            }
        has_profile.swap(next);
    }
    for (float& v : value_)
        if (std::isnan(v)) v = 0.0f;  // no observations at all: no correction
    build_dense();
}

void DepthCorrectionTable::build_dense() {
    // The dense lookup: every node's profile at 4 mm steps, in quarter millimetres.
    dense_bins_ = static_cast<std::uint32_t>(std::ceil((layout_.max_mm - layout_.min_mm) / dense_step_mm));
    column_node_.resize(layout_.width);
    column_weight_.resize(layout_.width);
    for (std::uint32_t u = 0; u < layout_.width; ++u) {
        std::uint32_t i = u / layout_.cell_px;
        std::int32_t fx = static_cast<std::int32_t>(u % layout_.cell_px);
        if (i >= nx_ - 1) i = nx_ - 2, fx = static_cast<std::int32_t>(layout_.cell_px);
        column_node_[u] = static_cast<std::int32_t>(i);
        column_weight_[u] = fx;
    }
    // Laid out [node row][4 mm step][node column]: the two nodes either side of a pixel at
    // one depth share a cache line.
    dense_.assign(static_cast<std::size_t>(nx_) * ny_ * dense_bins_, 0);
    for (std::uint32_t node = 0; node < nx_ * ny_; ++node) {
        const float* p = &value_[static_cast<std::size_t>(node) * nb_];
        const std::uint32_t node_x = node % nx_, node_y = node / nx_;
        for (std::uint32_t k = 0; k < dense_bins_; ++k) {
            const float d = layout_.min_mm + (static_cast<float>(k) + 0.5f) * dense_step_mm;
            std::uint32_t b;
            float f;
            split((d - layout_.min_mm) / layout_.bin_mm - 0.5f, nb_, b, f);
            const float c = p[b] + (p[b + 1] - p[b]) * f;
            dense_[(static_cast<std::size_t>(node_y) * dense_bins_ + k) * nx_ + node_x] =
                static_cast<std::int16_t>(std::clamp(std::lround(4.0f * c), -32767l, 32767l));
        }
    }
}

void DepthCorrectionTable::apply(std::span<std::uint16_t> mm, bool vectorised) const {
    if (dense_.empty()) throw std::logic_error("depth correction table: apply() before finish()");
    if (mm.size() != static_cast<std::size_t>(layout_.width) * layout_.height)
        throw std::invalid_argument("depth correction table: the frame is not " + std::to_string(layout_.width) + "x" +
                                    std::to_string(layout_.height));
    // Fixed point: weights in 1/C, corrections in quarter millimetres; per column the node
    // and weight are precomputed (column_node_, column_weight_), per row the two node rows.
    const auto C = static_cast<std::int32_t>(layout_.cell_px);
    const std::int32_t scale = 4 * C * C, half = scale / 2;
    const bool power_of_two = (scale & (scale - 1)) == 0;
    const int shift = power_of_two ? std::countr_zero(static_cast<std::uint32_t>(scale)) : 0;
    const auto lo = static_cast<std::int32_t>(std::ceil(layout_.min_mm)), hi = static_cast<std::int32_t>(layout_.max_mm);
    const auto base = static_cast<std::int32_t>(layout_.min_mm);
    const std::size_t row_stride = static_cast<std::size_t>(dense_bins_) * nx_;
    for (std::uint32_t v = 0; v < layout_.height; ++v) {
        std::uint32_t j = v / layout_.cell_px;
        std::int32_t fy = static_cast<std::int32_t>(v % layout_.cell_px);
        if (j >= ny_ - 1) j = ny_ - 2, fy = C;
        const std::int16_t* row0 = &dense_[static_cast<std::size_t>(j) * row_stride];
        const std::int16_t* row1 = row0 + row_stride;
        const std::int32_t wy0 = C - fy, wy1 = fy;
        std::uint16_t* px = mm.data() + static_cast<std::size_t>(v) * layout_.width;
        std::uint32_t u = 0;
        if (vectorised && power_of_two && detail::cpu_has_avx2()) {
            const detail::CorrectionRow row{
                px, layout_.width, row0, row1, column_node_.data(), column_weight_.data(), static_cast<std::int32_t>(nx_), C, wy0, wy1, lo,
                hi, base,          shift};
            u = detail::correct_row_avx2(row);
        }
        for (; u < layout_.width; ++u) {
            const std::int32_t d = px[u];
            if (d < lo || d >= hi) continue;
            const std::size_t a = static_cast<std::size_t>((d - base) >> 2) * nx_ + static_cast<std::size_t>(column_node_[u]);
            const std::int32_t fx = column_weight_[u], wx0 = C - fx;
            const std::int32_t q = (row0[a] * wx0 + row0[a + 1] * fx) * wy0 + (row1[a] * wx0 + row1[a + 1] * fx) * wy1;  // x 4 C^2
            const std::int32_t correction = power_of_two ? (q + half) >> shift : (q + (q >= 0 ? half : -half)) / scale;
            px[u] = static_cast<std::uint16_t>(std::clamp(d + correction, 1, 65535));
        }
    }
}

float DepthCorrectionTable::correction_mm(float u, float v, float measured_mm) const {
    if (value_.empty() || !(measured_mm >= layout_.min_mm && measured_mm < layout_.max_mm)) return 0.0f;
    float c = 0.0f;
    for_each_cell_around(u, v, measured_mm, [&](std::size_t cell_index, float w) { c += w * value_[cell_index]; });
    return c;
}

CorrectionCoverage DepthCorrectionTable::coverage() const {
    CorrectionCoverage c;
    c.cells = static_cast<std::uint32_t>(weight_.size());
    for (float w : weight_) c.observed += w >= min_weight;
    c.observations = observations_;
    return c;
}

void DepthCorrectionTable::save(const std::filesystem::path& path) const {
    if (value_.empty()) throw std::logic_error("depth correction table: save() before finish()");
    std::ofstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path.string() + ": cannot write");
    auto put = [&](const auto& v) { f.write(reinterpret_cast<const char*>(&v), sizeof v); };
    f.write(magic, sizeof magic);
    put(layout_.width), put(layout_.height), put(layout_.cell_px), put(layout_.min_mm), put(layout_.max_mm), put(layout_.bin_mm);
    put(intrinsics_.fx), put(intrinsics_.fy), put(intrinsics_.cx), put(intrinsics_.cy);
    put(intrinsics_.k1), put(intrinsics_.k2), put(intrinsics_.p1), put(intrinsics_.p2), put(intrinsics_.k3);
    put(observations_);
    f.write(reinterpret_cast<const char*>(value_.data()), static_cast<std::streamsize>(value_.size() * sizeof(float)));
    f.write(reinterpret_cast<const char*>(weight_.data()), static_cast<std::streamsize>(weight_.size() * sizeof(float)));
    if (!f) throw std::runtime_error(path.string() + ": write failed");
}

DepthCorrectionTable DepthCorrectionTable::load(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path.string() + ": cannot read");
    char m[8];
    f.read(m, sizeof m);
    const bool v1 = f && std::memcmp(m, magic_v1, sizeof m) == 0;
    if (!f || (!v1 && std::memcmp(m, magic, sizeof m) != 0))
        throw std::runtime_error(path.string() + ": not a depth correction table (no CAVEDLT2 or CAVEDLT1 header)");
    CorrectionTableLayout layout;
    DepthIntrinsics k;
    std::uint64_t observations = 0;
    auto get = [&](auto& v) { f.read(reinterpret_cast<char*>(&v), sizeof v); };
    get(layout.width), get(layout.height), get(layout.cell_px), get(layout.min_mm), get(layout.max_mm), get(layout.bin_mm);
    get(k.fx), get(k.fy), get(k.cx), get(k.cy);
    if (!v1) get(k.k1), get(k.k2), get(k.p1), get(k.p2), get(k.k3);
    get(observations);
    if (!f) throw std::runtime_error(path.string() + ": truncated header");
    if (layout.width < 2 || layout.height < 2 || layout.width > 8192 || layout.height > 8192 || layout.cell_px == 0 || layout.cell_px > 1024 ||
        !(layout.bin_mm >= 1.0f) || !(layout.min_mm >= 0.0f) || !(layout.max_mm - layout.min_mm >= layout.bin_mm) || layout.max_mm > 65535.0f ||
        !(k.fx > 0.0f) || !(k.fy > 0.0f) || !std::isfinite(k.k1 + k.k2 + k.p1 + k.p2 + k.k3))
        throw std::runtime_error(path.string() + ": header: impossible layout or intrinsics");
    // The cells the header promises against the bytes the file holds, before anything is
    // allocated for them: a few bytes of header must not claim gigabytes.
    std::uint32_t nx = 0, ny = 0, nb = 0;
    grid(layout, nx, ny, nb);
    const std::uint64_t cells = std::uint64_t{nx} * ny * nb;
    const auto header_end = f.tellg();
    f.seekg(0, std::ios::end);
    const auto remaining = static_cast<std::uint64_t>(f.tellg() - header_end);
    f.seekg(header_end);
    if (remaining < cells * 2 * sizeof(float))
        throw std::runtime_error(path.string() + ": truncated: the header promises " + std::to_string(cells) + " cells");
    if (remaining > cells * 2 * sizeof(float)) throw std::runtime_error(path.string() + ": trailing bytes after the table");
    DepthCorrectionTable t(layout, k);
    t.observations_ = observations;
    std::vector<float> values(t.sum_.size());
    f.read(reinterpret_cast<char*>(values.data()), static_cast<std::streamsize>(values.size() * sizeof(float)));
    f.read(reinterpret_cast<char*>(t.weight_.data()), static_cast<std::streamsize>(t.weight_.size() * sizeof(float)));
    if (!f) throw std::runtime_error(path.string() + ": truncated: the header promises " + std::to_string(values.size()) + " cells");
    if (f.peek() != std::char_traits<char>::eof()) throw std::runtime_error(path.string() + ": trailing bytes after the table");
    for (std::size_t c = 0; c < values.size(); ++c) {
        if (!std::isfinite(values[c]) || std::abs(values[c]) > 5000.0f || !std::isfinite(t.weight_[c]) || t.weight_[c] < 0.0f)
            throw std::runtime_error(path.string() + ": cell " + std::to_string(c) + " holds an impossible correction");
        t.sum_[c] = values[c] * t.weight_[c];  // so further observations can be added
    }
    t.value_ = std::move(values);  // already interpolated when saved
    t.build_dense();
    return t;
}

}  // namespace cave
