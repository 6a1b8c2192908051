#pragma once
// The Vulkan instance, device and queue the renderer draws with.
//
// Device choice: a discrete GPU, else an integrated one, else a CPU implementation (Mesa
// lavapipe), unless a name is asked for (--gpu NAME or CAVE_GPU: a case-insensitive
// substring of the device name). Validation layers are enabled when asked for and
// installed; every validation error is logged and counted, and tests fail on a count
// above zero.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "cave/render/unique_handle.hpp"
#include "cave/render/vk.hpp"

namespace cave {

struct GpuOptions {
    std::string gpu_name;  // empty: CAVE_GPU, else automatic
    bool validation = false;  // also on when CAVE_VALIDATION=1
    std::vector<std::string> instance_extensions;  // e.g. what GLFW needs for a surface
    bool want_swapchain = false;
    // With want_swapchain: the hardware swap barrier (VK_NV_present_barrier) where the
    // driver offers it, for a render cluster's wall windows; present_barrier() says.
    bool want_present_barrier = false;
};

class GpuContext {
public:
    explicit GpuContext(const GpuOptions& options = {});
    ~GpuContext();
    GpuContext(const GpuContext&) = delete;
    GpuContext& operator=(const GpuContext&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical_device() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    std::uint32_t queue_family() const { return queue_family_; }
    const std::string& device_name() const { return device_name_; }
    VkPhysicalDeviceType device_type() const { return device_type_; }
    bool validation_enabled() const { return validation_; }
    const VkPhysicalDeviceLimits& limits() const { return limits_; }
    // VK_NV_present_barrier enabled (asked for and offered); else why not.
    bool present_barrier() const { return present_barrier_; }
    const std::string& present_barrier_missing() const { return present_barrier_missing_; }
    // VK_KHR_get_surface_capabilities2 enabled (it asks a surface about the barrier).
    bool surface_capabilities2() const { return surface_capabilities2_; }

    // Validation messages of error severity since creation (or the last reset).
    std::uint32_t validation_errors() const { return validation_errors_.load(); }
    const std::string& last_validation_error() const { return last_validation_error_; }
    void reset_validation_errors() { validation_errors_ = 0; }

    // A memory type with all of `required` among those allowed by `type_bits`.
    std::uint32_t find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required) const;

    // Records and submits a one-off command buffer and waits for it (uploads, readbacks).
    template <class Record>
    void submit_and_wait(Record&& record);

    void wait_idle() const;

    // Every physical device the loader sees, "name (type)" (for --help and errors).
    static std::vector<std::string> list_devices();

private:
    void release();  // destroys what was created so far (also for a failed constructor)
    VkCommandBuffer begin_one_time();
    void end_one_time(VkCommandBuffer cmd);
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT type,
                                                           const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    std::uint32_t queue_family_ = 0;
    std::string device_name_;
    VkPhysicalDeviceType device_type_ = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    VkPhysicalDeviceLimits limits_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    bool validation_ = false;
    bool present_barrier_ = false, surface_capabilities2_ = false;
    std::string present_barrier_missing_;
    std::atomic<std::uint32_t> validation_errors_{0};
    std::string last_validation_error_;
    UniqueCommandPool upload_pool_;
};

template <class Record>
void GpuContext::submit_and_wait(Record&& record) {
    VkCommandBuffer cmd = begin_one_time();
    record(cmd);
    end_one_time(cmd);
}

}  // namespace cave
