cave_module(display
  SOURCES
    src/display_config.cpp
    src/off_axis.cpp
    src/rig.cpp
    src/mirror.cpp
    src/monitor_outputs.cpp
  PUBLIC_DEPS cave::core)
