cave_module(ecs
  SOURCES
    src/entity.cpp
    src/world.cpp
    src/schedule.cpp
  PUBLIC_DEPS cave::core)
