#include "cave/hal/lens_model.hpp"

#include <cmath>

namespace cave {

vec2 LensModel::distort_normalised(vec2 ideal) const {
    const float x = ideal.x, y = ideal.y;
    const float r2 = x * x + y * y;
    const float radial = 1.0f + r2 * (k1 + r2 * (k2 + r2 * k3));
    return {x * radial + 2.0f * p1 * x * y + p2 * (r2 + 2.0f * x * x), y * radial + p1 * (r2 + 2.0f * y * y) + 2.0f * p2 * x * y};
}

vec2 LensModel::undistort(vec2 pixel) const {
    const vec2 measured{(pixel.x - cx) / fx, (pixel.y - cy) / fy};
    if (!distorted()) return pixel;
    vec2 ideal = measured;
    for (int iteration = 0; iteration < 20; ++iteration) {
        // ideal = (measured - tangential(ideal)) / radial(ideal)
        const float x = ideal.x, y = ideal.y;
        const float r2 = x * x + y * y;
        const float radial = 1.0f + r2 * (k1 + r2 * (k2 + r2 * k3));
        const vec2 tangential{2.0f * p1 * x * y + p2 * (r2 + 2.0f * x * x), p1 * (r2 + 2.0f * y * y) + 2.0f * p2 * x * y};
        if (!(radial > 0.0f)) break;  // far outside the lens's calibrated field: keep the last estimate
        const vec2 next = (measured - tangential) / radial;
        if (!std::isfinite(next.x) || !std::isfinite(next.y)) break;  // diverging (absurd coefficients): the same
        ideal = next;
    }
    return {fx * ideal.x + cx, fy * ideal.y + cy};
}

LensModel read_lens_model(const ConfigNode& n) {
    n.expect_only({"fx", "fy", "cx", "cy", "distortion", "width", "height", "rms_px", "views_used"});
    LensModel lens;
    lens.fx = n.get<float>("fx");
    lens.fy = n.get<float>("fy");
    if (!(lens.fx > 0.0f)) n["fx"].fail("must be more than zero");
    if (!(lens.fy > 0.0f)) n["fy"].fail("must be more than zero");
    lens.cx = n.get<float>("cx");
    lens.cy = n.get<float>("cy");
    if (auto d = n.find("distortion")) {
        if (!d->is_array() || d->size() != 5) d->fail_expected("[k1, k2, p1, p2, k3]");
        float* k[5] = {&lens.k1, &lens.k2, &lens.p1, &lens.p2, &lens.k3};
        for (std::size_t i = 0; i < 5; ++i) {
            *k[i] = (*d)[i].as_float();
            if (!std::isfinite(*k[i])) (*d)[i].fail("must be a finite number");
        }
    }
    return lens;
}

LensModel load_lens_model(const std::filesystem::path& path) {
    const JsonDocument doc = load_json_file(path);
    return read_lens_model(ConfigNode(doc));
}

Json lens_model_json(const LensModel& lens) {
    return Json{{"fx", lens.fx}, {"fy", lens.fy}, {"cx", lens.cx}, {"cy", lens.cy}, {"distortion", {lens.k1, lens.k2, lens.p1, lens.p2, lens.k3}}};
}

}  // namespace cave
