// The project's JSON grid (correction_files.hpp), and every screen's correction a display names.
#include <cmath>
#include <fstream>
#include <limits>

#include "cave/core/config.hpp"
#include "cave/warp/correction_files.hpp"

namespace cave {

namespace {

constexpr std::uint32_t max_grid = 4096;

void read_grid_size(const ConfigNode& node, std::uint32_t& columns, std::uint32_t& rows) {
    columns = node.get<std::uint32_t>("columns");
    rows = node.get<std::uint32_t>("rows");
    if (columns < 2 || columns > max_grid) node["columns"].fail_expected("2 to 4096 grid columns");
    if (rows < 2 || rows > max_grid) node["rows"].fail_expected("2 to 4096 grid rows");
}

WarpMap read_warp(const ConfigNode& node) {
    node.expect_object();
    node.expect_only({"columns", "rows", "points"});
    WarpMap w;
    read_grid_size(node, w.columns, w.rows);
    const ConfigNode points = node["points"];
    if (points.expect_array().size() != std::size_t{w.columns} * w.rows)
        points.fail("expected " + std::to_string(w.columns) + " x " + std::to_string(w.rows) + " points, got " + std::to_string(points.size()));
    const float nothing = std::numeric_limits<float>::quiet_NaN();
    for (const ConfigNode& p : points.elements()) {
        if (!p.is_array()) {
            if (p.is_string() || p.is_number() || p.is_object()) p.fail_expected("[u, v] (0..1 in the screen's image) or null (nothing shown)");
            w.points.emplace_back(nothing, nothing);  // null
            continue;
        }
        if (p.size() != 2) p.fail_expected("[u, v]");
        const float u = p[0].as_float(), v = p[1].as_float();
        if (!std::isfinite(u) || !std::isfinite(v) || std::abs(u) > 100.0f || std::abs(v) > 100.0f) p.fail_expected("finite [u, v]");
        w.points.emplace_back(u, v);
    }
    return w;
}

BlendMask read_blend(const ConfigNode& node) {
    node.expect_object();
    node.expect_only({"columns", "rows", "weights"});
    BlendMask b;
    read_grid_size(node, b.columns, b.rows);
    const ConfigNode weights = node["weights"];
    if (weights.expect_array().size() != std::size_t{b.columns} * b.rows)
        weights.fail("expected " + std::to_string(b.columns) + " x " + std::to_string(b.rows) + " weights, got " + std::to_string(weights.size()));
    for (const ConfigNode& w : weights.elements()) {
        const float v = w.as_float();
        if (!(v >= 0.0f && v <= 1.0f)) w.fail_expected("a weight from 0 to 1 (linear light)");
        b.weights.push_back(v);
    }
    return b;
}

}  // namespace

ScreenCorrection load_correction_json(const std::filesystem::path& file) {
    const JsonDocument doc = load_json_file(file);
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"description", "warp", "blend"});
    ScreenCorrection c;
    c.source = file.string();
    if (auto w = root.find("warp")) c.warp = read_warp(*w);
    if (auto b = root.find("blend")) c.blend = read_blend(*b);
    return c;
}

void write_correction_json(const std::filesystem::path& file, const ScreenCorrection& c) {
    Json j = Json::object();
    if (c.warp) {
        Json points = Json::array();
        for (const vec2& p : c.warp->points) points.push_back(std::isfinite(p.x) && std::isfinite(p.y) ? Json{p.x, p.y} : Json(nullptr));
        j["warp"] = {{"columns", c.warp->columns}, {"rows", c.warp->rows}, {"points", points}};
    }
    if (c.blend) j["blend"] = {{"columns", c.blend->columns}, {"rows", c.blend->rows}, {"weights", c.blend->weights}};
    std::ofstream out(file);
    out << j.dump() << "\n";
    if (!out) throw ConfigError(file.string(), "", "cannot write the correction");
}

std::map<std::string, ScreenCorrection> load_screen_corrections(const DisplayConfig& display) {
    std::map<std::string, ScreenCorrection> out;
    std::map<std::filesystem::path, std::map<std::string, MpcdiRegion>> exports;  // each MPCDI read once
    for (const Screen& s : display.screens) {
        if (!s.correction) continue;
        const CorrectionRef& ref = *s.correction;
        if (ref.mpcdi_region.empty()) {
            out[s.name] = load_correction_json(ref.file);
            continue;
        }
        auto it = exports.find(ref.file);
        if (it == exports.end()) it = exports.emplace(ref.file, load_mpcdi(ref.file)).first;
        const auto region = it->second.find(ref.mpcdi_region);
        if (region == it->second.end()) {
            std::string ids;
            for (const auto& [id, r] : it->second) ids += (ids.empty() ? "" : ", ") + id;
            throw ConfigError(
                display.name, ref.field + "/region",
                "screen \"" + s.name + "\": " + ref.file.string() + " has no region \"" + ref.mpcdi_region + "\" (it has: " + ids + ")");
        }
        out[s.name] = region->second.correction;
    }
    return out;
}

}  // namespace cave
