#include "cave/depth/head_detector.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cave {
namespace {

constexpr float pi_f = 3.14159265f;

// One template point: metres to the right of and below (along gravity) the head centre.
struct Offset {
    float right, down;
};

template <std::size_t N>
std::array<Offset, N> ring(float radius, float from_deg, float to_deg) {
    std::array<Offset, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
        const float t = N == 1 ? 0.5f : static_cast<float>(i) / static_cast<float>(N - 1);
        const float a = (from_deg + (to_deg - from_deg) * t) * pi_f / 180.0f;
        out[i] = {radius * std::cos(a), radius * std::sin(a)};
    }
    return out;
}

// The head-and-shoulders template. Angles in the (right, down) plane: -90 deg is straight up.
const std::array<Offset, 5> core_points{{{0, 0}, {0.035f, 0}, {-0.035f, 0}, {0, 0.035f}, {0, -0.035f}}};
const std::array<Offset, 8> ring_points = ring<8>(0.065f, 0.0f, 315.0f);  // head-sized, not fist-sized
const std::array<Offset, 5> above_points = ring<5>(0.19f, -160.0f, -20.0f);  // nothing on top of a head
const std::array<Offset, 2> left_side{{{-0.2f, 0.0f}, {-0.2f, -0.05f}}};  // free beside the head
const std::array<Offset, 2> right_side{{{0.2f, 0.0f}, {0.2f, -0.05f}}};
const std::array<Offset, 2> beside_neck{{{-0.13f, 0.16f}, {0.13f, 0.16f}}};  // the neck is narrow
const std::array<Offset, 1> neck{{{0.0f, 0.15f}}};
// Shoulders -- or, seen from the side, the chest and back -- wider than any forearm.
const std::array<Offset, 3> left_shoulder{{{-0.11f, 0.28f}, {-0.13f, 0.32f}, {-0.10f, 0.36f}}};
const std::array<Offset, 3> right_shoulder{{{0.11f, 0.28f}, {0.13f, 0.32f}, {0.10f, 0.36f}}};

// From the top edge of a head's silhouette to its centre, along gravity.
constexpr float top_to_centre_m = 0.11f;
// A template point is body when the reading there is this close to the point's own depth
// (more in front: a trainee bending forward, away from a camera behind, shows the upper back
// well in front of the head).
constexpr float body_in_front_m = 0.45f, body_behind_m = 0.35f;
// One person's head is the topmost head-like region within this of another: what is
// head-like lower down is a shoulder (people's heads are farther apart than this).
constexpr float one_person_m = 0.40f;
// Refining the centre: the disc its depth is read over, the head's half width at most, and
// its outline's radius (between the 16 cm breadth and 22 cm height of a head).
constexpr float refine_disc_m = 0.06f;
constexpr float head_half_width_limit_m = 0.14f;
constexpr float apparent_radius_m = 0.10f;
// Top edges: the reading above is missing or farther by more than this.
constexpr float edge_jump_m = 0.10f;

class Sampler {
public:
    Sampler(const DepthImage& image, std::span<const std::uint8_t> foreground, const HeadDetectorParams& p)
        : image_(image), foreground_(foreground), min_mm_(p.min_depth_m * 1000.0f), max_mm_(p.max_depth_m * 1000.0f) {}

    // The reading at a pixel in metres, 0 for none, background or outside the image.
    float metres(int u, int v) const {
        if (u < 0 || v < 0 || u >= static_cast<int>(image_.width) || v >= static_cast<int>(image_.height)) return 0.0f;
        const std::size_t i = static_cast<std::size_t>(v) * image_.width + static_cast<std::size_t>(u);
        if (!foreground_.empty() && !foreground_[i]) return 0.0f;
        const float mm = image_.mm[i];
        return mm >= min_mm_ && mm <= max_mm_ ? mm * 0.001f : 0.0f;
    }
    float metres(vec2 px) const { return metres(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y))); }
    const DepthImage& image() const { return image_; }

private:
    const DepthImage& image_;
    std::span<const std::uint8_t> foreground_;
    float min_mm_, max_mm_;
};

// The template's axes at a head centre: gravity, and the horizontal across the view ray.
struct Basis {
    vec3 right, down;
};

Basis basis_at(vec3 centre, vec3 down) {
    const vec3 across = glm::cross(down, glm::normalize(centre));
    return {glm::length(across) > 1e-3f ? glm::normalize(across) : vec3{1.0f, 0.0f, 0.0f}, down};
}

template <std::size_t N>
float body_fraction(const Sampler& s, vec3 centre, const Basis& b, const std::array<Offset, N>& points) {
    int body = 0;
    for (const Offset& o : points) {
        const vec3 p = centre + b.right * o.right + b.down * o.down;
        if (p.z < 0.05f) continue;
        const float z = s.metres(s.image().project(p));
        body += z > 0.0f && z > p.z - body_in_front_m && z < p.z + body_behind_m;
    }
    return static_cast<float>(body) / static_cast<float>(N);
}

// The template's fit at a head centre: 0..1, or -1 when a gate fails.
float head_score(const Sampler& s, vec3 centre, vec3 down) {
    const Basis b = basis_at(centre, down);
    const float core = body_fraction(s, centre, b, core_points);
    if (core < 0.75f) return -1.0f;
    const float size = body_fraction(s, centre, b, ring_points);
    if (size < 0.6f) return -1.0f;
    const float above = 1.0f - body_fraction(s, centre, b, above_points);
    if (above < 0.75f) return -1.0f;
    const float left_free = 1.0f - body_fraction(s, centre, b, left_side);
    const float right_free = 1.0f - body_fraction(s, centre, b, right_side);
    if (std::max(left_free, right_free) < 1.0f) return -1.0f;  // a hand may be raised beside it, not two
    const float has_neck = body_fraction(s, centre, b, neck);
    if (has_neck < 1.0f) return -1.0f;
    const float shoulders = std::min(body_fraction(s, centre, b, left_shoulder), body_fraction(s, centre, b, right_shoulder));
    if (shoulders < 0.6f) return -1.0f;
    const float narrow_neck = 1.0f - body_fraction(s, centre, b, beside_neck);
    const float sides = 0.75f * std::max(left_free, right_free) + 0.25f * std::min(left_free, right_free);
    return (core + size + above + sides + 0.5f * narrow_neck + has_neck + 2.0f * shoulders) / 7.5f;
}

// Moves a head centre to the head's middle: across, the middle of the head's width over a
// band of rows at its height; along the image's up, one head radius below the silhouette's
// top (a sphere's outline has the same radius from any side, so this holds for a camera
// looking down as well as for a level one); in depth, the median reading of the face or
// back of the head pushed behind the surface as for a sphere.
vec3 refine_centre(const Sampler& s, vec3 centre, vec3 down, float head_radius, std::vector<float>& scratch) {
    const DepthImage& img = s.image();
    const float surface_to_centre = std::sqrt(std::max(0.0f, head_radius * head_radius - 0.5f * refine_disc_m * refine_disc_m));
    auto is_head = [&](int u, int v, float z_centre) {
        const float z = s.metres(u, v);
        return z > 0.0f && z > z_centre - 0.25f && z < z_centre + 0.12f;
    };
    for (int iteration = 0; iteration < 4; ++iteration) {
        const vec2 c = img.project(centre);
        const float px_per_m = img.intrinsics.fx / centre.z;
        const vec2 image_down = glm::normalize(img.project(centre + down * 0.1f) - c);
        // Across: the run of head pixels through the centre column, row by row.
        const int half_band = std::max(1, static_cast<int>(0.04f * px_per_m));
        const int reach = static_cast<int>(head_half_width_limit_m * px_per_m);
        const int cu = static_cast<int>(std::lround(c.x)), cv = static_cast<int>(std::lround(c.y));
        double mid_sum = 0;
        int rows = 0;
        for (int v = cv - half_band; v <= cv + half_band; ++v) {
            if (!is_head(cu, v, centre.z)) continue;
            int left = cu, right = cu;
            while (left > cu - reach && is_head(left - 1, v, centre.z)) --left;
            while (right < cu + reach && is_head(right + 1, v, centre.z)) ++right;
            mid_sum += 0.5 * (left + right);
            ++rows;
        }
        if (rows == 0) return centre;
        const float u = static_cast<float>(mid_sum / rows);
        // Up: the silhouette's top along the image's up from the centre, gaps of a pixel allowed.
        vec2 p{u, c.y}, top = p;
        int misses = 0;
        for (int k = 0; k < static_cast<int>(0.3f * px_per_m) && misses < 3; ++k) {
            p -= image_down;
            if (is_head(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)), centre.z)) top = p, misses = 0;
            else ++misses;
        }
        const vec2 middle = top + image_down * (apparent_radius_m * px_per_m);
        // Depth: the median reading over a disc about the middle.
        const float disc_px = refine_disc_m * px_per_m;
        const int step = std::max(1, static_cast<int>(disc_px / 8.0f));
        scratch.clear();
        for (int dv = -static_cast<int>(disc_px); dv <= static_cast<int>(disc_px); dv += step)
            for (int du = -static_cast<int>(disc_px); du <= static_cast<int>(disc_px); du += step) {
                if (static_cast<float>(du * du + dv * dv) > disc_px * disc_px) continue;
                const int x = static_cast<int>(std::lround(middle.x)) + du, y = static_cast<int>(std::lround(middle.y)) + dv;
                if (is_head(x, y, centre.z)) scratch.push_back(s.metres(x, y));
            }
        if (scratch.size() < 5) return centre;
        const auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
        std::nth_element(scratch.begin(), mid, scratch.end());
        const vec3 surface = img.unproject(middle.x, middle.y, *mid);
        const vec3 next = surface + glm::normalize(surface) * surface_to_centre;
        const bool settled = glm::length(next - centre) < 0.002f;
        centre = next;
        if (settled) break;
    }
    return centre;
}

}  // namespace

void HeadDetector::detect(const DepthImage& image, std::span<const std::uint8_t> foreground, std::vector<HeadDetection>& heads) {
    heads.clear();
    candidates_.clear();
    if (image.width == 0 || image.height == 0 || image.mm.size() != static_cast<std::size_t>(image.width) * image.height) return;
    if (!(image.intrinsics.fx > 0.0f) || !(image.intrinsics.fy > 0.0f)) return;
    const Sampler s(image, foreground, p_);
    const vec3 down = glm::normalize(p_.down_in_camera);
    const int step = static_cast<int>(std::max(1u, p_.step));

    // Every top edge on the grid is a candidate head top.
    for (int v = step; v < static_cast<int>(image.height); v += step) {
        for (int u = 0; u < static_cast<int>(image.width); u += step) {
            const float z = s.metres(u, v);
            if (z <= 0.0f) continue;
            const float above = s.metres(u, v - step);
            if (above > 0.0f && above < z + edge_jump_m) continue;
            const vec3 top = image.unproject(static_cast<float>(u), static_cast<float>(v), z);
            const vec3 centre = top + down * top_to_centre_m;
            const float score = head_score(s, centre, down);
            if (score >= p_.min_confidence) candidates_.push_back({centre, score});
        }
    }

    // Topmost first: of the head-like regions of one person, the head is the highest (a
    // shoulder can pass the template when the head is beside and above it).
    std::sort(candidates_.begin(), candidates_.end(), [&](const Candidate& a, const Candidate& b) {
        const float ha = glm::dot(a.centre, down), hb = glm::dot(b.centre, down);
        if (ha != hb) return ha < hb;
        return a.score > b.score;
    });
    const float sep = std::max(p_.separation_m, one_person_m);
    auto near_a_head = [&](vec3 p) {
        for (const HeadDetection& h : heads) {
            const vec3 d = h.position - p;
            if (glm::dot(d, d) < sep * sep) return true;
        }
        return false;
    };
    for (const Candidate& c : candidates_) {
        if (near_a_head(c.centre)) continue;
        const vec3 refined = refine_centre(s, c.centre, down, p_.head_radius_m, scratch_);
        if (near_a_head(refined)) continue;
        const float score = head_score(s, refined, down);
        heads.push_back({image.project(refined), refined, score >= 0.0f ? score : 0.9f * c.score});
    }
    std::stable_sort(heads.begin(), heads.end(), [](const HeadDetection& a, const HeadDetection& b) { return a.confidence > b.confidence; });
}

}  // namespace cave
