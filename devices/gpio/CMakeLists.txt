# devices/gpio: the extinguisher's sensors on GPIO lines through libgpiod 1.6, with
# software debounce, and a simulator of bouncing contacts that feeds the same code.
cave_module(gpio
  SOURCES
    src/debounce.cpp
    src/gpio_config.cpp
    src/extinguisher_lines.cpp
    src/edge_timeline.cpp
    src/simulated_extinguisher.cpp
    src/libgpiod_extinguisher.cpp
  PUBLIC_DEPS cave::hal
  PRIVATE_DEPS PkgConfig::gpiod)
