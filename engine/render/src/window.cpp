#include "cave/render/window.hpp"

#include <algorithm>
#include <chrono>
#include <thread>
#include <cstdlib>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include "cave/core/log.hpp"

namespace cave {

namespace {
constexpr std::uint32_t frames_in_flight = 2;
std::string g_glfw_error;

void on_glfw_error(int code, const char* text) { g_glfw_error = std::string(text ? text : "unknown") + " (GLFW error " + std::to_string(code) + ")"; }
}  // namespace

GlfwLibrary::GlfwLibrary() {
    glfwSetErrorCallback(on_glfw_error);
    // A display that is there can still refuse a connection for a moment (a busy X server:
    // seen under parallel tests when a process opens its second window): tried a few times.
    bool initialised = glfwInit() == GLFW_TRUE;
    for (int attempt = 0; attempt < 10 && !initialised && std::getenv("DISPLAY") && *std::getenv("DISPLAY"); ++attempt) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        initialised = glfwInit() == GLFW_TRUE;
    }
    if (!initialised) {
        const char* display = std::getenv("DISPLAY");
        throw RenderError("cannot open a window: " + g_glfw_error +
                          (display && *display ? "" : "; DISPLAY is not set (run under Xvfb, or use headless rendering)"));
    }
    if (!glfwVulkanSupported()) {
        glfwTerminate();
        throw RenderError("GLFW finds no Vulkan loader/driver for windows (install mesa-vulkan-drivers)");
    }
}

GlfwLibrary::~GlfwLibrary() { glfwTerminate(); }

std::vector<std::string> GlfwLibrary::required_instance_extensions() {
    std::uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    std::vector<std::string> out;
    for (std::uint32_t i = 0; i < count; ++i) out.emplace_back(names[i]);
    return out;
}

std::vector<MonitorInfo> GlfwLibrary::monitors() const {
    int count = 0;
    GLFWmonitor** list = glfwGetMonitors(&count);
    std::vector<MonitorInfo> out;
    for (int i = 0; i < count; ++i) {
        MonitorInfo m;
        const char* name = glfwGetMonitorName(list[i]);
        m.name = name ? name : "";
        const GLFWvidmode* mode = glfwGetVideoMode(list[i]);
        glfwGetMonitorPos(list[i], &m.desktop.x, &m.desktop.y);
        if (mode) m.desktop.width = static_cast<std::uint32_t>(mode->width), m.desktop.height = static_cast<std::uint32_t>(mode->height);
        m.primary = list[i] == glfwGetPrimaryMonitor();
        out.push_back(std::move(m));
    }
    return out;
}

namespace {

// GLFW's monitor at `index` of glfwGetMonitors (GlfwLibrary::monitors), with its mode.
GLFWmonitor* monitor_at(std::size_t index, const GLFWvidmode*& mode) {
    int count = 0;
    GLFWmonitor** list = glfwGetMonitors(&count);
    if (index >= static_cast<std::size_t>(count))
        throw RenderError("full screen on monitor " + std::to_string(index) + ": there are " + std::to_string(count));
    mode = glfwGetVideoMode(list[index]);
    if (!mode) throw RenderError(std::string("full screen on monitor \"") + glfwGetMonitorName(list[index]) + "\": it reports no video mode");
    return list[index];
}

}  // namespace

Window::Window(GpuContext& gpu, const WindowOptions& options) : gpu_(gpu), options_(options) {
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, options.resizable && !options.span ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_DECORATED, options.span ? GLFW_FALSE : GLFW_TRUE);
    const GLFWvidmode* mode = nullptr;
    GLFWmonitor* monitor = nullptr;
    if (options.monitor) {
        monitor = monitor_at(*options.monitor, mode);
        // The monitor's own mode: a borderless full-screen window, no mode switch.
        glfwWindowHint(GLFW_RED_BITS, mode->redBits);
        glfwWindowHint(GLFW_GREEN_BITS, mode->greenBits);
        glfwWindowHint(GLFW_BLUE_BITS, mode->blueBits);
        glfwWindowHint(GLFW_REFRESH_RATE, mode->refreshRate);
    } else if (options.fullscreen && !options.span) {
        monitor = glfwGetPrimaryMonitor();
        mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
        if (!mode) log_warn("render", "full screen: no monitor reports a video mode; a window instead");
    }
    if (options.span) {
        window_ =
            glfwCreateWindow(static_cast<int>(options.span->width), static_cast<int>(options.span->height), options.title.c_str(), nullptr, nullptr);
        if (window_) glfwSetWindowPos(window_, options.span->x, options.span->y);
    } else if (mode) {
        window_ = glfwCreateWindow(mode->width, mode->height, options.title.c_str(), monitor, nullptr);
    } else {
        window_ = glfwCreateWindow(static_cast<int>(options.width), static_cast<int>(options.height), options.title.c_str(), nullptr, nullptr);
    }
    glfwDefaultWindowHints();
    if (!window_) throw RenderError("cannot create a window: " + g_glfw_error);
    glfwSetWindowUserPointer(window_, this);
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { static_cast<Window*>(glfwGetWindowUserPointer(w))->resized_ = true; });
    if (glfwCreateWindowSurface(gpu.instance(), window_, nullptr, &surface_) != VK_SUCCESS) {
        glfwDestroyWindow(window_);
        throw RenderError("cannot create a Vulkan surface for the window: " + g_glfw_error);
    }
    VkBool32 supported = VK_FALSE;
    vkGetPhysicalDeviceSurfaceSupportKHR(gpu.physical_device(), gpu.queue_family(), surface_, &supported);
    if (!supported) {
        vkDestroySurfaceKHR(gpu.instance(), surface_, nullptr);
        glfwDestroyWindow(window_);
        throw RenderError(gpu.device_name() + " cannot present to this window");
    }

    // sRGB BGRA or RGBA, the renderer writes linear colour into an sRGB target.
    std::uint32_t count = 0;
    vkGetPhysicalDeviceSurfaceFormatsKHR(gpu.physical_device(), surface_, &count, nullptr);
    std::vector<VkSurfaceFormatKHR> formats(count);
    vkGetPhysicalDeviceSurfaceFormatsKHR(gpu.physical_device(), surface_, &count, formats.data());
    format_ = formats.empty() ? VkSurfaceFormatKHR{VK_FORMAT_B8G8R8A8_SRGB, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR} : formats[0];
    for (const auto& f : formats) {
        if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
            format_ = f;
            break;
        }
    }
    check_stereo_and_barrier(gpu, options);
    vkGetPhysicalDeviceSurfacePresentModesKHR(gpu.physical_device(), surface_, &count, nullptr);
    std::vector<VkPresentModeKHR> modes(count);
    vkGetPhysicalDeviceSurfacePresentModesKHR(gpu.physical_device(), surface_, &count, modes.data());
    present_mode_ = VK_PRESENT_MODE_FIFO_KHR;  // always available: vsync
    if (!options.vsync) {
        auto has = [&](VkPresentModeKHR m) { return std::find(modes.begin(), modes.end(), m) != modes.end(); };
        if (has(VK_PRESENT_MODE_MAILBOX_KHR)) present_mode_ = VK_PRESENT_MODE_MAILBOX_KHR;
        else if (has(VK_PRESENT_MODE_IMMEDIATE_KHR)) present_mode_ = VK_PRESENT_MODE_IMMEDIATE_KHR;
    }

    pool_ = make_command_pool(gpu, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT);
    frames_.resize(frames_in_flight);
    for (auto& f : frames_) {
        f.cmd = allocate_command_buffer(gpu, pool_.get());
        f.in_flight = make_fence(gpu, true);
        f.image_available = make_semaphore(gpu);
    }
    create_swapchain();
}

Window::~Window() {
    gpu_.wait_idle();
    frames_.clear();
    destroy_swapchain();
    if (surface_) vkDestroySurfaceKHR(gpu_.instance(), surface_, nullptr);
    if (window_) glfwDestroyWindow(window_);
}

void Window::check_stereo_and_barrier(GpuContext& gpu, const WindowOptions& options) {
    VkSurfaceCapabilitiesKHR caps;
    vk_check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(gpu.physical_device(), surface_, &caps), "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    max_layers_ = caps.maxImageArrayLayers;
    if (options.quad_buffer) {
        if (caps.maxImageArrayLayers >= 2) layers_ = 2;
        else
            quad_buffer_missing_ = gpu.device_name() + " offers no stereo presentation to this window (the surface's maxImageArrayLayers is " +
                                   std::to_string(caps.maxImageArrayLayers) + "; quad-buffer stereo needs 2)";
    }
    if (!options.present_barrier) return;
    if (!gpu.present_barrier()) {
        present_barrier_missing_ = gpu.present_barrier_missing().empty() ? "the Vulkan device was not asked for it" : gpu.present_barrier_missing();
        return;
    }
    // The surface must support it too (VK_KHR_get_surface_capabilities2's query).
    const auto query = reinterpret_cast<PFN_vkGetPhysicalDeviceSurfaceCapabilities2KHR>(
        vkGetInstanceProcAddr(gpu.instance(), "vkGetPhysicalDeviceSurfaceCapabilities2KHR"));
    VkSurfaceCapabilitiesPresentBarrierNV barrier{VK_STRUCTURE_TYPE_SURFACE_CAPABILITIES_PRESENT_BARRIER_NV};
    VkSurfaceCapabilities2KHR caps2{VK_STRUCTURE_TYPE_SURFACE_CAPABILITIES_2_KHR};
    caps2.pNext = &barrier;
    VkPhysicalDeviceSurfaceInfo2KHR surface{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SURFACE_INFO_2_KHR};
    surface.surface = surface_;
    if (!query || query(gpu.physical_device(), &surface, &caps2) != VK_SUCCESS) present_barrier_missing_ = "the surface capability query failed";
    else if (!barrier.presentBarrierSupported) present_barrier_missing_ = "this window's surface does not support the present barrier";
    else present_barrier_ = true;
}

bool Window::should_close() const { return glfwWindowShouldClose(window_) != 0; }
void Window::request_close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }
void Window::poll_events() { glfwPollEvents(); }

VkExtent2D Window::framebuffer_size() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return {static_cast<std::uint32_t>(std::max(w, 0)), static_cast<std::uint32_t>(std::max(h, 0))};
}

void Window::destroy_swapchain() {
    render_finished_.clear();
    views_.clear();
    depth_ = GpuImage{};
    depth_right_ = GpuImage{};
    drawn_ = GpuImage{};
    if (swapchain_) vkDestroySwapchainKHR(gpu_.device(), swapchain_, nullptr);
    swapchain_ = VK_NULL_HANDLE;
    images_.clear();
}

void Window::create_swapchain() {
    gpu_.wait_idle();
    destroy_swapchain();
    VkSurfaceCapabilitiesKHR caps;
    vk_check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(gpu_.physical_device(), surface_, &caps), "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    const VkExtent2D fb = framebuffer_size();
    extent_ = caps.currentExtent.width != 0xFFFFFFFFu ? caps.currentExtent : fb;
    extent_.width = std::clamp(extent_.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(extent_.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    if (extent_.width == 0 || extent_.height == 0) return;  // minimised: try again later

    std::uint32_t image_count = std::max(caps.minImageCount + 1, 2u);
    if (caps.maxImageCount > 0) image_count = std::min(image_count, caps.maxImageCount);
    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface_;
    info.minImageCount = image_count;
    info.imageFormat = format_.format;
    info.imageColorSpace = format_.colorSpace;
    info.imageExtent = extent_;
    info.imageArrayLayers = layers_;
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    info.presentMode = present_mode_;
    info.clipped = VK_TRUE;
    VkSwapchainPresentBarrierCreateInfoNV barrier{VK_STRUCTURE_TYPE_SWAPCHAIN_PRESENT_BARRIER_CREATE_INFO_NV};
    barrier.presentBarrierEnable = VK_TRUE;
    if (present_barrier_) info.pNext = &barrier;
    vk_check(vkCreateSwapchainKHR(gpu_.device(), &info, nullptr, &swapchain_), "vkCreateSwapchainKHR");
    vkGetSwapchainImagesKHR(gpu_.device(), swapchain_, &image_count, nullptr);
    images_.resize(image_count);
    vkGetSwapchainImagesKHR(gpu_.device(), swapchain_, &image_count, images_.data());
    for (VkImage image : images_) {
        for (std::uint32_t layer = 0; layer < layers_; ++layer) {
            VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
            view.image = image;
            view.viewType = VK_IMAGE_VIEW_TYPE_2D;
            view.format = format_.format;
            view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, layer, 1};
            VkImageView handle = VK_NULL_HANDLE;
            vk_check(vkCreateImageView(gpu_.device(), &view, nullptr, &handle), "vkCreateImageView");
            views_.emplace_back(gpu_.device(), handle);
        }
        render_finished_.push_back(make_semaphore(gpu_));
    }
    depth_ = GpuImage(gpu_, extent_.width, extent_.height, Renderer::depth_format,
                      VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
    drawn_ = GpuImage(gpu_, extent_.width, extent_.height, format_.format, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                      VK_IMAGE_ASPECT_COLOR_BIT);
    if (layers_ == 2)
        depth_right_ = GpuImage(gpu_, extent_.width, extent_.height, Renderer::depth_format,
                                VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, VK_IMAGE_ASPECT_DEPTH_BIT);
    resized_ = false;
    ++rebuilds_;
}

bool Window::draw(Renderer& renderer, const DrawList& draws, ViewsForSize views_for_size) {
    return draw_frame(renderer, draws, views_for_size, nullptr);
}

bool Window::draw(Renderer& renderer, const DrawList& draws, ViewsForSize views_for_size, FunctionRef<void()> before_present) {
    return draw_frame(renderer, draws, views_for_size, &before_present);
}

bool Window::draw_frame(Renderer& renderer, const DrawList& draws, ViewsForSize views_for_size, FunctionRef<void()>* before_present) {
    if (renderer.frame_slots() < frames_in_flight * layers_ || renderer.color_format() != format_.format) {
        throw RenderError("Window::draw: the renderer needs " + std::to_string(frames_in_flight * layers_) +
                          " frame slots and the window's colour format");
    }
    if (resized_ || !swapchain_) {
        const VkExtent2D fb = framebuffer_size();
        if (fb.width == 0 || fb.height == 0) return false;  // minimised
        create_swapchain();
        if (!swapchain_) return false;
    }
    Frame& frame = frames_[frame_index_];
    const VkFence fence = frame.in_flight.get();
    const VkResult waited = vkWaitForFences(gpu_.device(), 1, &fence, VK_TRUE, 60'000'000'000ull);
    if (waited == VK_ERROR_DEVICE_LOST) throw RenderError("the Vulkan device was lost (" + gpu_.device_name() + ")");
    if (waited == VK_TIMEOUT) throw RenderError("the GPU did not finish a frame within 60 s");
    for (std::uint32_t layer = 0; layer < layers_; ++layer) renderer.retire(frame_index_ * layers_ + layer);

    std::uint32_t image_index = 0;
    VkResult acquired = vkAcquireNextImageKHR(gpu_.device(), swapchain_, 1'000'000'000ull, frame.image_available.get(), VK_NULL_HANDLE, &image_index);
    if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
        resized_ = true;
        return false;
    }
    if (acquired == VK_TIMEOUT || acquired == VK_NOT_READY) return false;
    if (acquired != VK_SUBOPTIMAL_KHR) vk_check(acquired, "vkAcquireNextImageKHR");

    vk_check(vkResetFences(gpu_.device(), 1, &fence), "vkResetFences");
    vk_check(vkResetCommandBuffer(frame.cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(vkBeginCommandBuffer(frame.cmd, &begin), "vkBeginCommandBuffer");
    const VkImage image = images_[image_index];
    transition_image(frame.cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    transition_image(frame.cmd, depth_.get(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    views_scratch_.clear();
    views_for_size(extent_, views_scratch_);
    if (layers_ == 1 && warp_) {
        // The views into their own image, then through the correction into the swapchain's.
        transition_image(frame.cmd, drawn_.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        renderer.record(frame.cmd, frame_index_, draws, views_scratch_, drawn_.view(), depth_.view(), extent_, depth_.get());
        transition_image(frame.cmd, drawn_.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
        warp_->record(frame.cmd, drawn_.view(), views_[image_index].get(), extent_);
    } else if (layers_ == 1) {
        renderer.record(frame.cmd, frame_index_, draws, views_scratch_, views_[image_index].get(), depth_.view(), extent_, depth_.get());
    } else {
        // Quad-buffer stereo: the left eye's views (and mono ones) into layer 0, the right
        // eye's into layer 1, each with its own depth and frame slot.
        right_scratch_.clear();
        const auto right =
            std::stable_partition(views_scratch_.begin(), views_scratch_.end(), [](const RenderView& v) { return v.eye != Eye::right; });
        right_scratch_.assign(right, views_scratch_.end());
        views_scratch_.erase(right, views_scratch_.end());
        transition_image(frame.cmd, depth_right_.get(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                         VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                         VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                         VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                         VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
        renderer.record(frame.cmd, frame_index_ * 2, draws, views_scratch_, views_[image_index * 2].get(), depth_.view(), extent_, depth_.get());
        renderer.record(frame.cmd, frame_index_ * 2 + 1, draws, right_scratch_, views_[image_index * 2 + 1].get(), depth_right_.view(), extent_,
                        depth_right_.get());
    }
    transition_image(frame.cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_NONE, 0);
    vk_check(vkEndCommandBuffer(frame.cmd), "vkEndCommandBuffer");

    const VkSemaphore wait = frame.image_available.get();
    const VkSemaphore signal = render_finished_[image_index].get();
    const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.waitSemaphoreCount = 1;
    submit.pWaitSemaphores = &wait;
    submit.pWaitDstStageMask = &wait_stage;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &frame.cmd;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &signal;
    const VkResult submitted = vkQueueSubmit(gpu_.queue(), 1, &submit, fence);
    if (submitted == VK_ERROR_DEVICE_LOST) throw RenderError("the Vulkan device was lost (" + gpu_.device_name() + ")");
    vk_check(submitted, "vkQueueSubmit");
    if (before_present) {
        // The frame is done on the GPU before the hook runs: a swap lock costs the overlap
        // of this frame's GPU work with the next frame's CPU work.
        const VkResult done = vkWaitForFences(gpu_.device(), 1, &fence, VK_TRUE, 60'000'000'000ull);
        if (done == VK_ERROR_DEVICE_LOST) throw RenderError("the Vulkan device was lost (" + gpu_.device_name() + ")");
        if (done == VK_TIMEOUT) throw RenderError("the GPU did not finish a frame within 60 s");
        (*before_present)();
    }

    VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    present.waitSemaphoreCount = 1;
    present.pWaitSemaphores = &signal;
    present.swapchainCount = 1;
    present.pSwapchains = &swapchain_;
    present.pImageIndices = &image_index;
    const VkResult presented = vkQueuePresentKHR(gpu_.queue(), &present);
    if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) resized_ = true;
    else vk_check(presented, "vkQueuePresentKHR");
    frame_index_ = (frame_index_ + 1) % frames_in_flight;
    ++presented_;
    return true;
}

}  // namespace cave
