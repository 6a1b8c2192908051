#pragma once
// The session's insides, shared by its source files only: the presentation (renderer and
// target), the cluster state (session_cluster.cpp) and the third person's avatar
// (session_third_person.cpp).
#include <algorithm>
#include <future>
#include <optional>
#include <string>
#include <vector>

#include "cave/cluster/frame_packet.hpp"
#include "cave/core/log.hpp"
#include "cave/cluster/screen_assignment.hpp"
#include "cave/glfw_input/glfw_devices.hpp"
#include "cave/render/context.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/render/renderer.hpp"
#include "cave/render/window.hpp"
#include "cave/session/session.hpp"
#include "cave/session/session_input.hpp"
#include "cave/session/session_audio.hpp"
#include "cave/depth/skeleton_tracking_device.hpp"
#include "cave/display/monitor_outputs.hpp"
#include "cave/render/warp_pass.hpp"
#include "cave/warp/correction_files.hpp"
#include "cave/visuals/avatar.hpp"

namespace cave {

// What one window of a windowed session shows: every view as it is (the single window), or
// some screens, placed within their bounds in the output and scaled to the window (a
// projector's monitor, a render cluster's wall window).
struct WindowLayout {
    WindowOptions options;
    std::vector<std::string> screens;  // empty: every view
    PixelRect bounds;
    bool shows(const std::string& screen) const { return std::find(screens.begin(), screens.end(), screen) != screens.end(); }
    void views(std::span<const RenderView> all, VkExtent2D size, std::vector<RenderView>& out) const {
        if (screens.empty()) {
            out.insert(out.end(), all.begin(), all.end());
            return;
        }
        for (RenderView v : all) {
            if (!shows(v.name)) continue;
            v.viewport = place_in_window(v.viewport, bounds, size.width, size.height);
            out.push_back(v);
        }
    }
};

// The windows a session opens (the first is the one with the HUD, the keyboard and the
// mouse). `only`: a render cluster's rank, its own screens within `only_bounds`.
std::vector<WindowLayout> plan_windows(const RenderSettings& settings, const GlfwLibrary& glfw, const std::vector<std::string>* only = nullptr,
                                       PixelRect only_bounds = {});

// The projectors' correction pass for what a target or window shows (every screen, or a
// layout's screens placed in a window of `size`); null when no screen names a correction.
// The display's correction files are read here: their errors name the file and field.
std::shared_ptr<WarpPass> make_warp_pass(GpuContext& gpu, VkFormat format, const RenderSettings& settings, const WindowLayout* layout,
                                         VkExtent2D size);

struct Session::Presentation {
    // Headless: offscreen images read back to PNG.
    Presentation(const RenderSettings& settings, const AssetStore& assets)
        : gpu(settings.gpu),
          renderer(std::make_unique<Renderer>(gpu, assets, VK_FORMAT_R8G8B8A8_SRGB, 2, settings.renderer)),
          target(std::make_unique<OffscreenTarget>(gpu, *renderer, settings.width, settings.height)) {
        if (auto warp = make_warp_pass(gpu, renderer->color_format(), settings, nullptr, {settings.width, settings.height})) target->set_warp(warp);
    }
    // Windowed: GLFW first (the instance needs its extensions), then the swapchain's format;
    // a window per projector's monitor when the screens name them (plan_windows).
    Presentation(const RenderSettings& settings, const AssetStore& assets, std::unique_ptr<GlfwLibrary> library,
                 const std::vector<std::string>* only = nullptr, PixelRect only_bounds = {})
        : glfw(std::move(library)), gpu(window_gpu_options(settings.gpu, only != nullptr)) {
        std::vector<WindowLayout> layouts = plan_windows(settings, *glfw, only, only_bounds);
        layout = layouts.front();
        window = std::make_unique<Window>(gpu, layout.options);
        renderer = std::make_unique<Renderer>(gpu, assets, window->color_format(), window->quad_buffer() ? 4 : 2, settings.renderer);
        if (auto warp = make_warp_pass(gpu, window->color_format(), settings, &layout, window->framebuffer_size())) window->set_warp(warp);
        for (std::size_t i = 1; i < layouts.size(); ++i) {
            Output o;
            o.layout = layouts[i];
            o.window = std::make_unique<Window>(gpu, o.layout.options);
            o.renderer = std::make_unique<Renderer>(gpu, assets, o.window->color_format(), o.window->quad_buffer() ? 4 : 2, settings.renderer);
            if (auto warp = make_warp_pass(gpu, o.window->color_format(), settings, &o.layout, o.window->framebuffer_size()))
                o.window->set_warp(warp);
            more.push_back(std::move(o));
        }
        if (only) {
            // A wall window: the hardware swap barrier beside the MPI one where it is offered.
            if (window->present_barrier())
                log_info("render", "wall window {}: joins the hardware swap barrier (VK_NV_present_barrier) beside the MPI one",
                         layout.options.title);
            else
                log_warn("render", "wall window {}: no hardware swap barrier ({}); the MPI swap barrier alone keeps the walls in step",
                         layout.options.title, window->present_barrier_missing());
        }
    }
    ~Presentation() {
        gpu.wait_idle();
        target.reset();
        more.clear();
        renderer.reset();
        window.reset();
    }
    // Every window of a windowed session draws the views it shows; the screen layer (HUD,
    // menus) only in the first.
    void draw_windows(std::span<const RenderView> views) {
        window->draw(*renderer, draws, [&](VkExtent2D size, std::vector<RenderView>& out) { layout.views(views, size, out); });
        if (more.empty()) return;
        ScreenLayer hud;
        std::swap(hud, draws.screen);
        for (Output& o : more)
            o.window->draw(*o.renderer, draws, [&](VkExtent2D size, std::vector<RenderView>& out) { o.layout.views(views, size, out); });
        std::swap(hud, draws.screen);
    }
    bool any_window_closed() const {
        if (window->should_close()) return true;
        return std::any_of(more.begin(), more.end(), [](const Output& o) { return o.window->should_close(); });
    }
    static GpuOptions window_gpu_options(GpuOptions o, bool wall_window = false) {
        o.instance_extensions = GlfwLibrary::required_instance_extensions();
        o.want_swapchain = true;
        o.want_present_barrier = wall_window;
        return o;
    }
    std::unique_ptr<GlfwLibrary> glfw;
    GpuContext gpu;
    std::unique_ptr<Window> window;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<OffscreenTarget> target;
    WindowLayout layout;  // the first window's
    struct Output {
        WindowLayout layout;
        std::unique_ptr<Window> window;
        std::unique_ptr<Renderer> renderer;  // its own: a renderer's frame slots belong to one swapchain
    };
    std::vector<Output> more;  // the other monitors' windows
    std::vector<RenderView> both_eyes;  // quad-buffer stereo: this frame's views of both eyes
    DrawList draws;
    std::uint64_t written = 0;
};

struct Session::Cluster {
    Cluster(const ClusterSettings& s, const DisplayConfig& display);
    bool draws_screen(const std::string& name) const { return std::find(own_screens.begin(), own_screens.end(), name) != own_screens.end(); }
    // Draws this rank's screens of `views` and waits for the image (the swap barrier needs it done).
    void draw(OffscreenTarget& target, const DrawList& draws, const std::vector<RenderView>& views);

    ClusterSettings settings;
    std::vector<std::string> own_screens;  // what this rank draws
    PixelRect own_rect;  // their bounds in the output (a wall window's extent)
    std::vector<RenderView> own_views;  // this frame's views of those screens
    FramePacketEncoder encoder;  // the master's
    FramePacketDecoder decoder;  // a node's
    std::vector<std::byte> received;
    ImageRgba8 drawn;  // the sink's: this rank's frame, all its screens
    ImageRgba8 showing;  // the frame being written, after its swap barrier
    std::future<void> writing;  // writes `showing` (headless "present": PNG encoding is slow)
    std::optional<std::uint64_t> unswapped;  // the master: sent, its swap barrier still to come
    bool drawn_pending = false;  // `drawn` waits for that barrier
    ClusterResult stats;
    std::uint64_t images = 0;  // wall images this rank wrote
};

struct Session::ThirdPerson {
    const ThirdPersonView& view;  // the session's RenderSettings::third_person
    std::shared_ptr<SkeletonFeed> feed;  // the body camera's bodies; null without one
    std::optional<Avatar> avatar;
    ThirdPersonResult counts;
};

}  // namespace cave
