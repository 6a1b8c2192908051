cave_module(core
  SOURCES
    src/clock.cpp
    src/rng.cpp
    src/job_system.cpp
    src/log.cpp
    src/config.cpp
    src/view.cpp
    src/one_euro.cpp
    src/sha256.cpp
    src/utf8.cpp
    src/base64.cpp
  PUBLIC_DEPS glm::glm nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(cave_core PUBLIC
  GLM_FORCE_RADIANS GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_ENABLE_EXPERIMENTAL)
