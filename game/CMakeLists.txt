# The `cave` program: one executable with git-style subcommands.
add_library(cave_game STATIC
  src/cli.cpp
  src/content_paths.cpp
  src/demo_session.cpp
  src/cmd_run.cpp
  src/cmd_scene_info.cpp
  src/cmd_render.cpp
  src/cmd_bench.cpp
  src/cmd_views.cpp
  src/cmd_mirror_plan.cpp
  src/cmd_record.cpp
  src/cmd_replay_info.cpp
  src/recording_info.cpp
  src/session_input.cpp
  src/mirror_plan.cpp
  src/svg_chart.cpp
  src/display_views.cpp
  src/render_options.cpp)
target_include_directories(cave_game PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cave_game PUBLIC cave::scene cave::render cave::display cave::hal cave::record)
target_compile_definitions(cave_game PRIVATE CAVE_SOURCE_CONTENT_DIR="${CMAKE_SOURCE_DIR}/content"
                                             CAVE_VERSION="${PROJECT_VERSION}")
cave_target_settings(cave_game)

add_executable(cave src/main.cpp)
target_link_libraries(cave PRIVATE cave_game)
target_compile_definitions(cave PRIVATE CAVE_VERSION="${PROJECT_VERSION}")
cave_target_settings(cave)
