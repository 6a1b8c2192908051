# engine/physics: Position Based Dynamics -- particles, constraints, graph colouring, solvers.
cave_module(physics
  SOURCES
    src/colouring.cpp
    src/pbd.cpp
    src/cloth.cpp
  PUBLIC_DEPS cave::core)
