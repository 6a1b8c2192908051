# engine/physics_gpu: the PBD solver in Vulkan compute shaders. Its own module so that
# engine/physics stays free of Vulkan (the CPU solvers run everywhere); it builds on the
# renderer's device and drawing-from-GPU-buffers path.
cave_module(physics_gpu
  SOURCES
    src/vulkan_pbd.cpp
  PUBLIC_DEPS cave::physics cave::render
  PRIVATE_DEPS cave_shaders)
