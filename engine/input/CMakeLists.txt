# engine/input: the action map (Unity Input Manager style) between the device HAL and the game.
cave_module(input
  SOURCES
    src/action_map.cpp
    src/action_map_config.cpp
    src/binding_names.cpp
  PUBLIC_DEPS cave::core cave::hal)
