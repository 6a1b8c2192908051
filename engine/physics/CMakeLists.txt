# engine/physics: Position Based Dynamics -- particles, constraints, graph colouring, solvers.
cave_module(physics
  SOURCES
    src/colouring.cpp
    src/pbd.cpp
    src/pbd_parallel.cpp
    src/pbd_kernels_scalar.cpp
    src/pbd_kernels_avx2.cpp
    src/cloth.cpp
    src/voxel_body.cpp
    src/paper_scenes.cpp
    src/soft_body.cpp
    src/grab.cpp
  PUBLIC_DEPS cave::core cave::ecs)
