# game/session: the session runtime -- Session (scene, game, input, presentation, sound,
# render cluster), its configuration, the input sources (replay, simulated, live, resume)
# and the device catalog every live and simulated device comes from; the cluster launcher.
# Knows no command line and no particular game (SessionGame is the interface).
cave_module(session
  SOURCES
    src/cluster_launcher.cpp
    src/device_catalog.cpp
    src/session.cpp
    src/window_ui_input.cpp
    src/session_attachments.cpp
    src/session_audio.cpp
    src/session_cluster.cpp
    src/session_input.cpp
    src/session_third_person.cpp
    src/session_windows.cpp
  PUBLIC_DEPS cave::scene cave::render cave::display cave::physics cave::hal cave::input cave::record cave::audio cave::depth cave::wiimote cave::gpio cave::ui
  PRIVATE_DEPS cave::cluster cave::glfw_input cave::tracker cave::sim_devices cave::visuals glfw
)
