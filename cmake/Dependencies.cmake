# Every third-party dependency comes from a Debian package (tools/packages.txt).
find_package(nlohmann_json 3.11 REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
if(CAVE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()
find_package(Threads REQUIRED)
