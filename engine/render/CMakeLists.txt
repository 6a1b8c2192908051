find_package(Vulkan REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

cave_module(render
  SOURCES
    src/context.cpp
    src/gpu_resources.cpp
    src/render_view.cpp
    src/draw_list.cpp
    src/image.cpp
    src/stereo_frames.cpp
    src/pipeline.cpp
    src/renderer.cpp
    src/view_culling.cpp
    src/baseline.cpp
    src/offscreen.cpp
    src/scene_camera.cpp
    src/window.cpp
    src/warp_pass.cpp
  PUBLIC_DEPS cave::scene cave::display cave::warp Vulkan::Vulkan
  PRIVATE_DEPS cave_shaders PkgConfig::STB glfw)
