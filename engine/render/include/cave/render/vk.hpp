#pragma once
// Vulkan through the loader, and the one way this engine reports Vulkan failures.
#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace cave {

class RenderError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

std::string vk_result_name(VkResult result);

// Throws RenderError("what: VK_ERROR_...") unless result is VK_SUCCESS.
inline void vk_check(VkResult result, const char* what) {
    if (result == VK_ERROR_DEVICE_LOST) throw RenderError(std::string(what) + ": the Vulkan device was lost (VK_ERROR_DEVICE_LOST)");
    if (result != VK_SUCCESS) throw RenderError(std::string(what) + ": " + vk_result_name(result));
}

}  // namespace cave
