# game/desktop: desktop play as a newcomer meets it -- the start menu (a scenario, the input,
# the settings), the end screen (the outcome, score and PASS from report.json), and the
# loop between them and the sessions `cave run` plays (docs/training.md, "Desktop play").
cave_module(desktop
  SOURCES
    src/desktop_loop.cpp
    src/end_screen.cpp
    src/menu_window.cpp
    src/start_menu.cpp
  PUBLIC_DEPS cave::play cave::ui cave::render
  PRIVATE_DEPS cave::session cave::training cave::glfw_input glfw)
