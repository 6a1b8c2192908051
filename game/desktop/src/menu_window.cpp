#include "cave/desktop/menu_window.hpp"

#include <GLFW/glfw3.h>

#include "cave/render/renderer.hpp"
#include "cave/render/window.hpp"
#include "cave/session/window_ui_input.hpp"

namespace cave {

MenuWindow::MenuWindow(const MenuWindowOptions& options) : glfw_(std::make_unique<GlfwLibrary>()) {
    GpuOptions gpu = options.gpu;
    gpu.instance_extensions = GlfwLibrary::required_instance_extensions();
    gpu.want_swapchain = true;
    gpu_ = std::make_unique<GpuContext>(gpu);
    WindowOptions w;
    w.width = options.width;
    w.height = options.height;
    w.title = "cave";
    window_ = std::make_unique<Window>(*gpu_, w);
    ui_ = std::make_unique<UiContext>(assets_);
    renderer_ = std::make_unique<Renderer>(*gpu_, assets_, window_->color_format(), 2);
}

MenuWindow::~MenuWindow() {
    gpu_->wait_idle();
    renderer_.reset();
    window_.reset();
}

bool MenuWindow::frame(const std::function<void(const UiContext& ui, const UiInput& input)>& build) {
    window_->poll_events();
    if (window_->should_close()) return false;
    const double now = glfwGetTime();
    const float dt = last_ < 0 ? 1.0f / 60.0f : static_cast<float>(now - last_);
    last_ = now;
    const VkExtent2D size = window_->framebuffer_size();
    if (size.width == 0 || size.height == 0) return true;  // minimised
    const UiInput input = poll_ui_input(window_->handle());
    DrawList draws;
    ui_->begin_frame({size.width, size.height}, dt, &input);
    build(*ui_, input);
    ui_->end_frame(draws.screen);
    window_->draw(*renderer_, draws, [](VkExtent2D, std::vector<RenderView>&) {});
    return !window_->should_close();
}

void MenuWindow::close() { window_->request_close(); }

std::uint64_t MenuWindow::validation_errors() const { return gpu_->validation_errors(); }

}  // namespace cave
