#pragma once
// A window that shows only an ImGui interface (the start menu, the end screen): GLFW, a
// Vulkan device, the swapchain and the renderer drawing the screen layer over black.
#include <functional>
#include <memory>

#include "cave/render/context.hpp"
#include "cave/ui/ui_context.hpp"

namespace cave {

class GlfwLibrary;
class Window;
class Renderer;

struct MenuWindowOptions {
    std::uint32_t width = 1280, height = 720;
    GpuOptions gpu;  // validation etc., as the session's
};

class MenuWindow {
public:
    explicit MenuWindow(const MenuWindowOptions& options);
    ~MenuWindow();
    MenuWindow(const MenuWindow&) = delete;
    MenuWindow& operator=(const MenuWindow&) = delete;

    // One frame: events polled, `build` makes the interface (ImGui calls; the context gives
    // the fonts and the scale), drawn and presented. False once the window is being closed.
    bool frame(const std::function<void(const UiContext& ui, const UiInput& input)>& build);
    void close();
    std::uint64_t validation_errors() const;

private:
    std::unique_ptr<GlfwLibrary> glfw_;
    std::unique_ptr<GpuContext> gpu_;
    std::unique_ptr<Window> window_;
    AssetStore assets_;
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<UiContext> ui_;
    double last_ = -1;
};

}  // namespace cave
