// `cave warp-check`: each screen's projector correction seen on a test pattern -- the grid,
// crosshairs and colour ramps an installer aligns projectors with -- as the projector would
// be sent it (DIR/NAME.png), beside the pattern uncorrected (DIR/NAME-pattern.png).
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/options/args.hpp"
#include "cave/render/image.hpp"
#include "cave/tools/tool_commands.hpp"
#include "cave/warp/correction_files.hpp"

namespace cave {

namespace {

constexpr const char* warp_check_usage = R"(usage: cave warp-check --display FILE --out DIR [--json]

Draws a test pattern (a grid every 64 px, crosshairs at the centre and the quarter points,
red, green, blue and grey ramps) at each screen's viewport size and sends it through the
screen's correction ("correction" in the display: a JSON grid or an MPCDI region), as the
projector would show it: DIR/NAME.png, and DIR/NAME-pattern.png without the correction.
Screens without a correction are written as the pattern. Errors in the correction files
name the file and field (exit 1).

options:
  --display FILE   a display configuration (content/displays/*.json)
  --out DIR        where the images go
  --json           print {"screens": [{"name", "correction", "warp", "blend", "image"}]}
  -h, --help       this text
)";

}  // namespace

int cmd_warp_check(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"display", "out"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << warp_check_usage;
        return 0;
    }
    const auto display_file = args.value("display");
    const auto out = args.value("out");
    if (!display_file || !out) throw cli::UsageError("warp-check needs --display FILE and --out DIR");
    const DisplayConfig display = load_display_config(*display_file);
    const std::map<std::string, ScreenCorrection> corrections = load_screen_corrections(display);
    std::filesystem::create_directories(*out);
    Json screens = Json::array();
    for (const Screen& s : display.screens) {
        const ImageRgba8 pattern = make_test_pattern(s.viewport.width, s.viewport.height);
        const auto it = corrections.find(s.name);
        const std::filesystem::path image = std::filesystem::path(*out) / (s.name + ".png");
        write_png(std::filesystem::path(*out) / (s.name + "-pattern.png"), pattern);
        write_png(image, it == corrections.end() ? pattern : correct_image(it->second, pattern, s.viewport.width, s.viewport.height));
        const bool warp = it != corrections.end() && it->second.warp, blend = it != corrections.end() && it->second.blend;
        screens.push_back({{"name", s.name},
                           {"correction", it == corrections.end() ? Json(nullptr) : Json(it->second.source)},
                           {"warp", warp},
                           {"blend", blend},
                           {"image", image.string()}});
        if (!args.flag("json"))
            std::cout << "cave warp-check: " << s.name << ": " << (it == corrections.end() ? "no correction" : it->second.source)
                      << (warp ? ", warp" : "") << (blend ? ", blend" : "") << " -> " << image.string() << "\n";
    }
    if (args.flag("json")) std::cout << Json{{"screens", screens}}.dump(2) << "\n";
    return 0;
}

}  // namespace cave
