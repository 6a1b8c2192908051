cave_module(scene
  SOURCES
    src/transform.cpp
    src/assets.cpp
    src/components.cpp
    src/behaviour.cpp
    src/animation.cpp
    src/skinning.cpp
    src/primitives.cpp
    src/gltf_import.cpp
    src/scene_loader.cpp
    src/scene_systems.cpp
  PUBLIC_DEPS cave::ecs
  PRIVATE_DEPS TinyGLTF::TinyGLTF)
