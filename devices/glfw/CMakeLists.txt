# devices/glfw: keyboard, mouse and gamepads through GLFW as HAL devices.
find_package(glfw3 3.3 REQUIRED)
cave_module(glfw_input
  SOURCES src/glfw_devices.cpp
  PUBLIC_DEPS cave::hal
  PRIVATE_DEPS glfw)
