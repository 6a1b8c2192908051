#include <iostream>
#include <optional>
#include <utility>

#include "cave/render/context.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/render/scene_camera.hpp"
#include "cave/render/stereo_frames.hpp"
#include "cave/scene/animation.hpp"
#include "cave/scene/behaviour.hpp"
#include "cave/scene/gltf_import.hpp"
#include "cave/scene/scene_loader.hpp"
#include "cave/scene/transform.hpp"
#include "cave/options/args.hpp"
#include "commands.hpp"
#include "cave/options/render_options.hpp"
#include "cave/visuals/soft_body_scene.hpp"

namespace cave {

namespace {
constexpr const char* render_usage = R"(usage: cave render --scene FILE --out FILE.png [options]

Renders one frame of a scene (.json) or a glTF model (.gltf, .glb) headless.
A model without a camera gets an automatic camera framing its bounds.

options:
  --scene FILE     what to render (required)
  --out FILE.png   where to write the image (required)
  --size WxH       image size in pixels (default 1024x768; with --display: the display's
                   output, or that scaled to this width)
  --display FILE   render the views of a display rig (content/displays/*.json) instead of a
                   camera; stereo pairs write FILE-left.png and FILE-right.png, anaglyph and
                   column-interleaved modes combine both eyes into FILE
  --head X,Y,Z     with --display: head position in the rig frame (default: the display's)
  --yaw DEG        with --display: head yaw
  --mode M         with --display: tracked (default) or paper
  --camera NAME    the camera entity to look through (default: the primary or first camera)
  --time S         advance animations to S seconds first (default 0)
  --gpu NAME       Vulkan device whose name contains NAME (default: $CAVE_GPU, else a
                   discrete GPU, else integrated, else Mesa lavapipe on the CPU)
  --lighting L     per_pixel (default) or per_vertex (faster on CPU rasterisers)
  --validation     enable the Vulkan validation layers (also CAVE_VALIDATION=1)
  -h, --help       this text
)";
}  // namespace

int cmd_render(const std::vector<std::string>& argv) {
    const cli::Args args(
        argv, {{"scene", "out", "size", "camera", "time", "gpu", "lighting", "display", "head", "yaw", "mode"}, {"help", "validation"}, 0});
    if (args.flag("help")) {
        std::cout << render_usage;
        return 0;
    }
    const auto scene_file = args.value("scene");
    const auto out = args.value("out");
    if (!scene_file) throw cli::UsageError("--scene FILE is required");
    if (!out) throw cli::UsageError("--out FILE.png is required");
    std::optional<DisplayConfig> display;
    if (auto file = args.value("display")) {
        display = load_display_config(*file);
        if (auto size = args.value("size")) display = display->scaled(static_cast<double>(parse_size(*size).first) / display->width);
    }
    const auto [width, height] = display ? std::pair{display->width, display->height} : parse_size(args.value_or("size", "1024x768"));
    const double time = args.number_or("time", 0.0, 0.0, 1e6);

    World world;
    AssetStore assets;
    const BehaviourRegistry behaviours = BehaviourRegistry::with_builtins();
    const std::filesystem::path path = *scene_file;
    const std::string ext = path.extension().string();
    if (ext == ".gltf" || ext == ".glb") {
        const auto model = load_gltf_cached(path, assets);
        const GltfInstance instance = instantiate_gltf(world, *model, null_entity);
        if (!model->animations.empty() && !instance.roots.empty()) add_animator(world, instance.roots[0], *model, instance, 0);
    } else {
        const ComponentReaders components = game_scene_components();
        SceneLoader(world, assets, behaviours, &components).load_file(path);
    }
    if (time > 0.0) update_animators(world, assets, static_cast<float>(time));
    update_world_transforms(world);

    GpuContext gpu(gpu_options(args));
    Renderer renderer(gpu, assets, VK_FORMAT_R8G8B8A8_SRGB, 1, renderer_options(args));
    OffscreenTarget target(gpu, renderer, width, height);
    DrawList draws;
    build_draw_list(world, assets, draws);
    std::vector<std::string> written;
    if (display) {
        const auto views = rig_views(*display, head_pose(args, *display), rig_mode(args));
        StereoFrameWriter frames(stereo_output(display->stereo));
        for (std::uint32_t eye = 0; eye < frames.eyes(); ++eye)
            for (const auto& file : frames.add(*out, eye, target.render(draws, views_of_image(views, eye)))) written.push_back(file.string());
    } else {
        const RenderView view = choose_view(world, draws, {0, 0, width, height}, args.value_or("camera", ""));
        write_png(*out, target.render(draws, std::span<const RenderView>(&view, 1)));
        written.push_back(*out);
    }
    std::cout << "cave render: " << path.string() << " -> " << written.front() << (written.size() > 1 ? " (+ right eye)" : "") << " (" << width << "x"
              << height << ", " << target.last_stats().triangles << " triangles, " << target.last_stats().draw_calls << " draws, "
              << gpu.device_name() << ")\n";
    if (gpu.validation_errors() > 0) {
        std::cerr << "cave render: " << gpu.validation_errors() << " Vulkan validation errors\n";
        return 1;
    }
    return 0;
}

}  // namespace cave
