cave_module(display
  SOURCES
    src/display_config.cpp
    src/off_axis.cpp
    src/rig.cpp
    src/mirror.cpp
  PUBLIC_DEPS cave::core)
