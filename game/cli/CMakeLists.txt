# game/cli: the `cave` program -- its command table (main.cpp) and the session commands
# (run, record, replay-info, mcap, export, render, views, scene-info, cluster, devices, display-check, records, debrief); the benchmark
# and tool commands come from game/bench and game/tools. Nothing depends on it.
add_executable(cave
  main.cpp
  cmd_cluster.cpp
  cmd_debrief.cpp
  cmd_devices.cpp
  cmd_display_check.cpp
  cmd_export.cpp
  cmd_mcap.cpp
  cmd_record.cpp
  cmd_records.cpp
  cmd_render.cpp
  cmd_replay_info.cpp
  cmd_run.cpp
  cmd_scene_info.cpp
  cmd_views.cpp
  recording_info.cpp)
target_link_libraries(cave PRIVATE cave::run cave::desktop cave::play cave::export cave::debrief cave::console cave::records cave::bench cave::tools cave::options cave::session cave::visuals cave::cluster
                                   cave::glfw_input cave::record cave::render cave::scene glfw TinyGLTF::TinyGLTF)
cave_target_settings(cave)
