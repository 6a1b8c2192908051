// `cave make-textures`: the game's textures, made from noise by our own code (never
// downloaded): the fire's flame flip-book. The build writes them to build/content/textures.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/options/args.hpp"
#include "cave/tools/tool_commands.hpp"
#include "cave/visuals/flame_flipbook.hpp"

namespace cave {

namespace {
constexpr const char* make_textures_usage = R"(usage: cave make-textures --out DIR [--seed N] [--frames C,R] [--frame-size PX] [--json]

Writes the game's generated textures into DIR (created):
  flames.png   the fire's flip-book: C x R frames (default 8 x 8) of PX x PX pixels (default
               64) of one flame licking upward, looping; premultiplied colour, alpha
  flames.json  its layout: {"columns", "rows", "frames", "frame_size", "fps", "seed"}
Prints what it wrote (--json: as JSON).

options:
  --out DIR          where the files go
  --seed N           the noise's seed (default 1)
  --frames C,R       frames across and down (1..64 each)
  --frame-size PX    a frame's side in pixels (8..256)
  --preview FILE     also the atlas as additive sprites show it: over black, opaque (a PNG)
  --json             print the summary as JSON
  -h, --help         this text
)";
}  // namespace

int cmd_make_textures(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"out", "seed", "frames", "frame-size", "preview"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << make_textures_usage;
        return 0;
    }
    const auto out = args.value("out");
    if (!out) throw cli::UsageError("make-textures needs --out DIR");
    FlameFlipbookSpec spec;
    spec.seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, 1ll << 53));
    spec.frame_size = static_cast<std::uint32_t>(args.integer_or("frame-size", spec.frame_size, 8, 256));
    if (const auto grid = args.number_list("frames", 1, 64)) {
        if (grid->size() != 2 || (*grid)[0] != static_cast<int>((*grid)[0]) || (*grid)[1] != static_cast<int>((*grid)[1]))
            throw cli::UsageError("--frames expects C,R: whole numbers of frames across and down");
        spec.columns = static_cast<std::uint32_t>((*grid)[0]);
        spec.rows = static_cast<std::uint32_t>((*grid)[1]);
    }
    const std::filesystem::path dir(*out);
    std::filesystem::create_directories(dir);
    const ImageRgba8 atlas = make_flame_flipbook(spec);
    write_png(dir / "flames.png", atlas);
    if (const auto preview = args.value("preview")) {
        ImageRgba8 shown = atlas;  // premultiplied colour over black is the colour itself
        for (std::size_t i = 3; i < shown.pixels.size(); i += 4) shown.pixels[i] = 255;
        write_png(*preview, shown);
    }
    const Json layout = {{"columns", spec.columns},       {"rows", spec.rows}, {"frames", spec.frames()},
                         {"frame_size", spec.frame_size}, {"fps", spec.fps},   {"seed", spec.seed}};
    std::ofstream meta(dir / "flames.json");
    if (!meta || !(meta << layout.dump(2) << "\n")) throw std::runtime_error("cannot write " + (dir / "flames.json").string());
    if (args.flag("json")) {
        Json summary = layout;
        summary["png"] = (dir / "flames.png").string();
        summary["width"] = atlas.width;
        summary["height"] = atlas.height;
        std::cout << summary.dump(2) << "\n";
    } else {
        std::printf("flames.png: %u x %u frames of %u px (%u x %u), %g fps\n", spec.columns, spec.rows, spec.frame_size, atlas.width, atlas.height,
                    spec.fps);
    }
    return 0;
}

}  // namespace cave
