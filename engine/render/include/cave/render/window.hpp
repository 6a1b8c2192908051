#pragma once
// Rendering into a GLFW window through a Vulkan swapchain.
//
// The same Renderer::record draws here as in OffscreenTarget. The swapchain is rebuilt
// when the window is resized or the surface goes out of date; a minimised window (zero
// framebuffer size) renders nothing and costs no GPU time. Frames in flight: 2, each with
// its own fence, command buffer and acquire semaphore; a render-finished semaphore per
// swapchain image, so presentation never waits on a semaphore still in use.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cave/core/function_ref.hpp"
#include "cave/core/monitor.hpp"
#include "cave/render/renderer.hpp"
#include "cave/render/warp_pass.hpp"

struct GLFWwindow;

namespace cave {

// GLFW, initialised once for the process (it is process-global by design).
class GlfwLibrary {
public:
    GlfwLibrary();  // throws RenderError without a display ("is DISPLAY set? run under Xvfb")
    ~GlfwLibrary();
    GlfwLibrary(const GlfwLibrary&) = delete;
    GlfwLibrary& operator=(const GlfwLibrary&) = delete;
    // The instance extensions a window surface needs.
    static std::vector<std::string> required_instance_extensions();
    // The monitors there are, in the windowing system's order (GLFW's: the primary first).
    std::vector<MonitorInfo> monitors() const;
};

struct WindowOptions {
    std::uint32_t width = 1280;
    std::uint32_t height = 720;
    std::string title = "cave";
    bool vsync = true;  // FIFO; off: MAILBOX if offered, else IMMEDIATE
    bool resizable = true;
    bool fullscreen = false;  // on the primary monitor at its current mode (none there: a window, logged)
    // Full screen on this monitor (GlfwLibrary::monitors' index) at its current mode: a
    // projector's borderless output. Wins over `fullscreen`.
    std::optional<std::size_t> monitor;
    // A borderless window at this rectangle of the desktop (over several monitors: the
    // paper's one 3072x768 desktop over three projectors). Wins over `fullscreen`.
    std::optional<PixelRect> span;
    // Frame-sequential stereo for shutter glasses: a swapchain of two image layers (left,
    // right) where the surface offers them (maxImageArrayLayers >= 2, as NVIDIA workstation
    // drivers do); quad_buffer() says whether it is used, quad_buffer_missing() why not.
    bool quad_buffer = false;
    // Join the hardware swap barrier (VK_NV_present_barrier) where the device and the surface
    // offer it (the GpuContext asked for it): a render cluster's wall windows.
    bool present_barrier = false;
};

class Window {
public:
    // `gpu` must have been created with GlfwLibrary::required_instance_extensions() and
    // want_swapchain.
    Window(GpuContext& gpu, const WindowOptions& options);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    GLFWwindow* handle() const { return window_; }
    VkFormat color_format() const { return format_.format; }
    bool should_close() const;
    void request_close();
    void poll_events();
    // Current framebuffer size in pixels (0 x 0 while minimised).
    VkExtent2D framebuffer_size() const;

    // Draws and presents a frame with `renderer` (created with color_format()); `views`
    // gets the swapchain's size and fills the views to draw (into a vector the window
    // reuses frame to frame). Returns false when nothing was drawn (minimised, or the
    // swapchain was rebuilt and the frame skipped).
    using ViewsForSize = FunctionRef<void(VkExtent2D, std::vector<RenderView>&)>;
    bool draw(Renderer& renderer, const DrawList& draws, ViewsForSize views);
    // The same, and `before_present` runs once the GPU has finished the frame and before it
    // is presented: a render cluster's swap barrier (every wall shows the frame together).
    // It is not called when nothing was drawn.
    bool draw(Renderer& renderer, const DrawList& draws, ViewsForSize views, FunctionRef<void()> before_present);

    // Frames through the projectors' correction (engine/warp): the views are drawn into an
    // image of their own, then each screen through `warp` into the swapchain's image (not
    // with quad-buffer stereo).
    void set_warp(std::shared_ptr<WarpPass> warp) { warp_ = std::move(warp); }

    bool quad_buffer() const { return layers_ == 2; }
    const std::string& quad_buffer_missing() const { return quad_buffer_missing_; }
    bool present_barrier() const { return present_barrier_; }
    const std::string& present_barrier_missing() const { return present_barrier_missing_; }
    // The surface's maxImageArrayLayers (what quad-buffer stereo needs 2 of).
    std::uint32_t max_image_array_layers() const { return max_layers_; }

    std::uint64_t frames_presented() const { return presented_; }
    std::uint32_t swapchain_rebuilds() const { return rebuilds_; }
    VkExtent2D swapchain_extent() const { return extent_; }
    VkPresentModeKHR present_mode() const { return present_mode_; }

private:
    struct Frame {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        UniqueFence in_flight;
        UniqueSemaphore image_available;
    };
    bool draw_frame(Renderer& renderer, const DrawList& draws, ViewsForSize views, FunctionRef<void()>* before_present);
    void create_swapchain();
    void destroy_swapchain();
    void check_stereo_and_barrier(GpuContext& gpu, const WindowOptions& options);

    GpuContext& gpu_;
    WindowOptions options_;
    GLFWwindow* window_ = nullptr;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkSurfaceFormatKHR format_{};
    VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkExtent2D extent_{0, 0};
    std::vector<VkImage> images_;
    std::vector<UniqueImageView> views_;  // per image and layer: image * layers_ + layer
    std::vector<UniqueSemaphore> render_finished_;  // one per swapchain image
    GpuImage depth_;
    GpuImage depth_right_;  // quad-buffer stereo: the right eye's layer
    GpuImage drawn_;  // with a warp: the views before the correction
    std::shared_ptr<WarpPass> warp_;
    std::uint32_t layers_ = 1, max_layers_ = 1;
    bool present_barrier_ = false;
    std::string quad_buffer_missing_, present_barrier_missing_;
    std::vector<RenderView> right_scratch_;
    UniqueCommandPool pool_;
    std::vector<Frame> frames_;
    std::uint32_t frame_index_ = 0;
    std::uint64_t presented_ = 0;
    std::uint32_t rebuilds_ = 0;
    bool resized_ = false;
    std::vector<RenderView> views_scratch_;
};

}  // namespace cave
