cmake_minimum_required(VERSION 3.25)
project(cave VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CAVE_WERROR "Treat warnings as errors" OFF)
option(CAVE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CAVE_BUILD_TESTS "Build the tests and benchmarks" ON)
option(CAVE_FUZZ "Build the libFuzzer targets (clang; see tools/fuzz)" OFF)

include(cmake/CaveTarget.cmake)
include(cmake/Dependencies.cmake)

# Where the engine finds the repository's content/ and the shared test data by default.
set(CAVE_SOURCE_DIR ${CMAKE_SOURCE_DIR})

add_subdirectory(engine/core)
add_subdirectory(engine/ecs)
add_subdirectory(engine/scene)
add_subdirectory(engine/display)
add_subdirectory(engine/physics)
add_subdirectory(shaders)
add_subdirectory(engine/render)
add_subdirectory(devices/hal)
add_subdirectory(devices/record)
add_subdirectory(devices/glfw)
add_subdirectory(engine/input)
add_subdirectory(game)

if(CAVE_FUZZ)
  add_executable(fuzz_mcap_reader tests/fuzz/mcap_reader_fuzz.cpp)
  target_link_libraries(fuzz_mcap_reader PRIVATE cave::record)
  target_link_options(fuzz_mcap_reader PRIVATE -fsanitize=fuzzer)
endif()

if(CAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
