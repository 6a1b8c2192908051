# game/options: what the commands' options share -- the argument parser, where the
# content folder is, the rendering and display options, benchmark statistics.
cave_module(options
  SOURCES
    src/args.cpp
    src/content_paths.cpp
    src/render_options.cpp
  PUBLIC_DEPS cave::render cave::display
)
target_compile_definitions(cave_options PRIVATE CAVE_SOURCE_CONTENT_DIR="${CMAKE_SOURCE_DIR}/content")
