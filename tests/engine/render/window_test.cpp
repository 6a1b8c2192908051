// The window target under a private Xvfb: the same frame code presents through a
// swapchain, survives resizes and closes cleanly. Validation layers on.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "cave/render/window.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/primitives.hpp"
#include "cave/scene/transform.hpp"
#include "xvfb.hpp"

namespace cave {

namespace {
GpuOptions window_gpu() {
    GpuOptions o;
    o.validation = true;
    o.instance_extensions = GlfwLibrary::required_instance_extensions();
    o.want_swapchain = true;
    return o;
}
const auto one_view = [](VkExtent2D size, std::vector<RenderView>& out) {
    RenderView v;
    v.eye_position = vec3(0, 1, 3);
    v.view = glm::lookAtRH(v.eye_position, vec3(0), vec3(0, 1, 0));
    v.projection = glm::perspectiveRH_ZO(glm::radians(60.0f), static_cast<float>(size.width) / static_cast<float>(size.height), 0.1f, 20.0f);
    v.viewport = {0, 0, size.width, size.height};
    out.push_back(v);
};
}  // namespace

TEST(Window, PresentsResizesAndCloses) {
    test::Xvfb display;
    GlfwLibrary glfw;
    GpuContext gpu(window_gpu());
    WindowOptions options;
    options.width = 320;
    options.height = 240;
    Window window(gpu, options);
    World world;
    AssetStore assets;
    Mesh cube;
    cube.primitives.push_back(make_cube());
    compute_bounds(cube);
    const MeshHandle mesh = assets.add(std::move(cube));
    const Entity e = world.create();
    world.add<Transform>(e);
    world.add<MeshRenderer>(e, MeshRenderer{mesh, {}, true});
    update_world_transforms(world);
    DrawList draws;
    build_draw_list(world, assets, draws);
    Renderer renderer(gpu, assets, window.color_format(), 2);

    for (int i = 0; i < 5; ++i) {
        window.poll_events();
        EXPECT_TRUE(window.draw(renderer, draws, one_view));
    }
    EXPECT_EQ(window.frames_presented(), 5u);
    // The hook a render cluster's swap barrier uses: once per presented frame, after the GPU
    // finished it and before it is shown.
    int hooked = 0;
    for (int i = 0; i < 3; ++i) {
        window.poll_events();
        EXPECT_TRUE(window.draw(renderer, draws, one_view, [&] { ++hooked; }));
        EXPECT_EQ(hooked, i + 1);
    }
    EXPECT_EQ(window.frames_presented(), 8u);
    EXPECT_EQ(window.swapchain_extent().width, 320u);
    EXPECT_EQ(window.present_mode(), VK_PRESENT_MODE_FIFO_KHR);

    // Resize: the swapchain follows the framebuffer.
    glfwSetWindowSize(window.handle(), 400, 300);
    for (int i = 0; i < 50 && window.swapchain_extent().width != 400u; ++i) {
        window.poll_events();
        window.draw(renderer, draws, one_view);
    }
    EXPECT_EQ(window.swapchain_extent().width, 400u);
    EXPECT_EQ(window.swapchain_extent().height, 300u);
    EXPECT_GE(window.swapchain_rebuilds(), 2u);

    window.request_close();
    EXPECT_TRUE(window.should_close());
    EXPECT_EQ(gpu.validation_errors(), 0u) << gpu.last_validation_error();
}

TEST(Window, WithoutADisplayTheErrorSaysWhy) {
    const char* saved = std::getenv("DISPLAY");
    const std::string previous = saved ? saved : "";
    unsetenv("DISPLAY");
    try {
        GlfwLibrary glfw;
        FAIL() << "GLFW initialised without a display";
    } catch (const RenderError& e) {
        EXPECT_NE(std::string(e.what()).find("DISPLAY is not set"), std::string::npos) << e.what();
    }
    if (!previous.empty()) setenv("DISPLAY", previous.c_str(), 1);
}

}  // namespace cave
