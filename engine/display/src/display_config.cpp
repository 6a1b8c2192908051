#include "cave/display/display_config.hpp"

#include <cmath>
#include <cstdio>

namespace cave {

const char* to_string(StereoMode mode) {
    switch (mode) {
        case StereoMode::mono: return "mono";
        case StereoMode::pairs: return "pairs";
        case StereoMode::side_by_side: return "side_by_side";
        case StereoMode::top_bottom: return "top_bottom";
        case StereoMode::anaglyph: return "anaglyph";
        case StereoMode::column_interleaved: return "column_interleaved";
        case StereoMode::mirror: return "mirror";
        case StereoMode::quad_buffer: return "quad_buffer";
    }
    return "?";
}

std::optional<StereoMode> parse_stereo_mode(std::string_view name) {
    for (auto m : {StereoMode::mono, StereoMode::pairs, StereoMode::side_by_side, StereoMode::top_bottom, StereoMode::anaglyph,
                   StereoMode::column_interleaved, StereoMode::mirror, StereoMode::quad_buffer}) {
        if (name == to_string(m)) return m;
    }
    return std::nullopt;
}

StereoOutput stereo_output(StereoMode mode) {
    switch (mode) {
        case StereoMode::pairs:
        case StereoMode::quad_buffer: return StereoOutput::two_images;
        case StereoMode::anaglyph: return StereoOutput::anaglyph;
        case StereoMode::column_interleaved: return StereoOutput::column_interleaved;
        default: return StereoOutput::single;
    }
}

namespace {

std::string number_text(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.0f", v);
    return text;
}

PixelRect read_viewport(const ConfigNode& n, std::uint32_t width, std::uint32_t height) {
    const Json& j = n.json();
    bool ok = j.is_array() && j.size() == 4;
    for (std::size_t i = 0; ok && i < 4; ++i)
        ok = j[i].is_number_integer() || (j[i].is_number() && std::floor(j[i].get<double>()) == j[i].get<double>());
    if (!ok) n.fail_expected("[x, y, width, height] in whole output pixels");
    // Checked against the output as doubles first: a number past an int's range (1e308)
    // would make the casts below undefined (found by the config_files fuzz target).
    const double x = j[0].get<double>(), y = j[1].get<double>(), w = j[2].get<double>(), h = j[3].get<double>();
    if (w <= 0 || h <= 0) n.fail("viewport width and height must be positive");
    if (x < 0 || y < 0 || x + w > width || y + h > height)
        n.fail("viewport [" + number_text(x) + ", " + number_text(y) + ", " + number_text(w) + ", " + number_text(h) + "] leaves the " +
               std::to_string(width) + "x" + std::to_string(height) + " output");
    PixelRect r;
    r.x = static_cast<std::int32_t>(x);
    r.y = static_cast<std::int32_t>(y);
    r.width = static_cast<std::uint32_t>(w);
    r.height = static_cast<std::uint32_t>(h);
    if (r.x < 0 || r.y < 0 || r.x + static_cast<std::int64_t>(r.width) > width || r.y + static_cast<std::int64_t>(r.height) > height) {
        n.fail("viewport [" + std::to_string(r.x) + ", " + std::to_string(r.y) + ", " + std::to_string(r.width) + ", " + std::to_string(r.height) +
               "] leaves the " + std::to_string(width) + "x" + std::to_string(height) + " output");
    }
    return r;
}

}  // namespace

DisplayConfig parse_display_config(const JsonDocument& doc) {
    const ConfigNode root(doc);
    root.expect_object();
    root.expect_only({"name", "description", "output", "stereo", "head", "clip", "screens", "mirror", "audio"});
    DisplayConfig d;
    d.name = root.get_or<std::string>("name", std::filesystem::path(doc.file).stem().string());

    const ConfigNode output = root["output"];
    output.expect_only({"width", "height", "refresh_hz"});
    d.width = output.get<std::uint32_t>("width");
    d.height = output.get<std::uint32_t>("height");
    if (d.width == 0 || d.height == 0 || d.width > 16384 || d.height > 16384) output.fail("width and height must be 1 to 16384 pixels");
    d.refresh_hz = output.get_or<double>("refresh_hz", 60.0);
    if (!(d.refresh_hz > 0)) output["refresh_hz"].fail_expected("a positive rate");

    if (auto stereo = root.find("stereo")) {
        stereo->expect_only({"mode", "ipd"});
        const std::string mode = stereo->get_or<std::string>("mode", "mono");
        const auto parsed = parse_stereo_mode(mode);
        if (!parsed) {
            (*stereo)["mode"].fail(
                "expected \"mono\", \"pairs\", \"side_by_side\", \"top_bottom\", \"anaglyph\", \"column_interleaved\", "
                "\"mirror\" or \"quad_buffer\", got \"" +
                mode + "\"");
        }
        d.stereo = *parsed;
        d.ipd = stereo->get_or<float>("ipd", 0.065f);
        if (!(d.ipd >= 0.0f && d.ipd < 0.2f)) (*stereo)["ipd"].fail("expected an eye separation from 0 to 0.2 m");
    }
    if (auto head = root.find("head")) {
        head->expect_only({"default_position"});
        d.default_head = head->get_or<vec3>("default_position", d.default_head);
    }
    if (auto audio = root.find("audio")) {
        audio->expect_only({"speakers"});
        d.speakers = audio->get_or<std::string>("speakers", d.speakers);
        if (d.speakers != "stereo" && d.speakers != "5.1") (*audio)["speakers"].fail("expected \"stereo\" or \"5.1\"");
    }
    if (auto clip = root.find("clip")) {
        clip->expect_only({"near", "far"});
        d.near_clip = clip->get_or<float>("near", d.near_clip);
        d.far_clip = clip->get_or<float>("far", d.far_clip);
        if (!(d.near_clip > 0.0f) || !(d.far_clip > d.near_clip)) clip->fail("expected 0 < near < far");
    }

    if (auto mirror = root.find("mirror")) {
        mirror->expect_only({"display_width", "display_height", "mirror_width", "nose_distance", "left_window"});
        MirrorSetup m;
        auto positive = [&](const char* key, float fallback) {
            const float v = mirror->get_or<float>(key, fallback);
            if (!(v > 0.0f)) (*mirror)[key].fail_expected("a positive length in metres");
            return v;
        };
        m.display_width = positive("display_width", m.display_width);
        m.display_height = positive("display_height", m.display_height);
        m.mirror_width = positive("mirror_width", m.mirror_width);
        m.nose_distance = positive("nose_distance", m.nose_distance);
        if (mirror->has("left_window")) m.left_window = positive("left_window", 0.1f);
        m.ipd = d.ipd;
        const MirrorGeometry g = mirror_geometry(m);
        if (!g.valid) mirror->fail(std::string("this mirror set-up cannot work: ") + g.why);
        if (d.stereo != StereoMode::mirror) root["stereo"].fail("a display with \"mirror\" needs \"stereo\": {\"mode\": \"mirror\"}");
        d.mirror = m;
        if (!root.has("screens")) return d;
    } else if (d.stereo == StereoMode::mirror) {
        root.fail("stereo mode \"mirror\" needs a \"mirror\" section");
    }

    const ConfigNode screens = root["screens"];
    if (screens.expect_array().size() == 0) screens.fail("a display needs at least one screen");
    for (const ConfigNode& s : screens.elements()) {
        s.expect_object();
        s.expect_only({"name", "lower_left", "lower_right", "upper_left", "viewport", "paper_yaw_deg", "node", "monitor", "correction"});
        Screen screen;
        screen.name = s.get<std::string>("name");
        for (const Screen& other : d.screens) {
            if (other.name == screen.name) s["name"].fail("screen name \"" + screen.name + "\" is used twice");
        }
        screen.lower_left = s.get<vec3>("lower_left");
        screen.lower_right = s.get<vec3>("lower_right");
        screen.upper_left = s.get<vec3>("upper_left");
        const vec3 right = screen.lower_right - screen.lower_left, up = screen.upper_left - screen.lower_left;
        if (glm::length(right) < 1e-4f || glm::length(up) < 1e-4f) s.fail("screen corners are too close together (less than 0.1 mm)");
        if (std::abs(glm::dot(glm::normalize(right), glm::normalize(up))) > 1e-3f) {
            s["upper_left"].fail("the screen's edges are not at right angles (lower_left->lower_right and lower_left->upper_left)");
        }
        screen.viewport = read_viewport(s["viewport"], d.width, d.height);
        if (auto yaw = s.find("paper_yaw_deg")) screen.paper_yaw_deg = yaw->as_float();
        if (auto node = s.find("node")) screen.node = node->as_uint32();
        if (auto monitor = s.find("monitor")) {
            MonitorRef m;
            if (monitor->is_string()) {
                m.name = monitor->as_string();
                if (m.name.empty()) monitor->fail_expected("a monitor's name (as the windowing system names it) or its index");
            } else {
                m.index = monitor->as_uint32();
            }
            screen.monitor = m;
        }
        if (auto c = s.find("correction")) {
            CorrectionRef ref;
            ref.field = c->path();
            const std::filesystem::path here = std::filesystem::path(doc.file).parent_path();
            const auto resolve = [&](const std::string& p) { return std::filesystem::path(p).is_absolute() ? std::filesystem::path(p) : here / p; };
            if (c->is_string()) {
                ref.file = resolve(c->as_string());
            } else {
                c->expect_object();
                c->expect_only({"mpcdi", "region"});
                ref.file = resolve(c->get<std::string>("mpcdi"));
                ref.mpcdi_region = c->get_or<std::string>("region", screen.name);
            }
            screen.correction = ref;
        }
        d.screens.push_back(screen);
    }
    return d;
}

std::string MonitorRef::text() const { return name.empty() ? "#" + std::to_string(index) : "\"" + name + "\""; }

DisplayConfig load_display_config(const std::filesystem::path& path) { return parse_display_config(load_json_file(path)); }

DisplayConfig DisplayConfig::scaled(double factor) const {
    DisplayConfig d = *this;
    auto scale = [&](double v) { return static_cast<std::int64_t>(std::llround(v * factor)); };
    d.width = static_cast<std::uint32_t>(std::max<std::int64_t>(1, scale(width)));
    d.height = static_cast<std::uint32_t>(std::max<std::int64_t>(1, scale(height)));
    for (Screen& s : d.screens) {
        const std::int64_t x0 = scale(s.viewport.x), y0 = scale(s.viewport.y);
        const std::int64_t x1 = scale(s.viewport.x + static_cast<double>(s.viewport.width));
        const std::int64_t y1 = scale(s.viewport.y + static_cast<double>(s.viewport.height));
        s.viewport = {static_cast<std::int32_t>(x0), static_cast<std::int32_t>(y0), static_cast<std::uint32_t>(std::max<std::int64_t>(1, x1 - x0)),
                      static_cast<std::uint32_t>(std::max<std::int64_t>(1, y1 - y0))};
    }
    return d;
}

}  // namespace cave
