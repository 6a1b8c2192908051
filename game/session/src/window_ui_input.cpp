#include "cave/session/window_ui_input.hpp"

#include <GLFW/glfw3.h>

#include "cave/glfw_input/glfw_devices.hpp"

namespace cave {

UiInput poll_ui_input(GLFWwindow* window) {
    UiInput in;
    double x = 0, y = 0;
    glfwGetCursorPos(window, &x, &y);
    int w = 0, h = 0, fw = 0, fh = 0;
    glfwGetWindowSize(window, &w, &h);
    glfwGetFramebufferSize(window, &fw, &fh);
    const double sx = w > 0 ? double(fw) / w : 1.0, sy = h > 0 ? double(fh) / h : 1.0;  // screen to framebuffer pixels
    if (x >= 0 && y >= 0 && x < w && y < h) in.mouse = vec2(float(x * sx), float(y * sy));
    in.mouse_down[0] = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    in.mouse_down[1] = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    in.mouse_down[2] = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    in.keys_down = held_keys(window);
    return in;
}

}  // namespace cave
