# engine/ui: screen-space interface with Dear ImGui (Debian's libimgui-dev 1.86): a HUD, menus.
# ImGui builds the frame's triangles; they go into the draw list's screen layer, which the
# engine's renderer draws (1.86's Vulkan backend needs a VkRenderPass, and the renderer
# uses dynamic rendering). A window's cursor, buttons and keys come polled, as a UiInput.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
cave_module(ui
  SOURCES
    src/ui_context.cpp
  PUBLIC_DEPS cave::render PkgConfig::IMGUI)
