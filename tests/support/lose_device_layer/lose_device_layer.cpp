// A Vulkan layer for tests: the device "is lost" at the Nth queue submission of the process
// (CAVE_LOSE_DEVICE_AT_SUBMIT=N, default 1), as a GPU reset or a driver crash would lose it.
// It sits between the program and the real driver (lavapipe in tests), so the renderer's
// own code meets VK_ERROR_DEVICE_LOST where a real loss would return it: that submission
// and every later one, fence waits and status, queue and device waits, acquire and present.
// At the loss it first lets the driver finish what it was already given, so the program
// can then destroy its objects safely -- which Vulkan allows on a lost device.
//
// Enabled through the loader's environment: VK_LAYER_PATH=<the manifest's folder>
// VK_INSTANCE_LAYERS=VK_LAYER_CAVE_lose_device. Test support only; never installed.
#include <vulkan/vk_layer.h>
#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <unordered_map>

namespace {

struct Instance {
    PFN_vkGetInstanceProcAddr next_gipa = nullptr;
    PFN_vkDestroyInstance destroy = nullptr;
};

struct Device {
    PFN_vkGetDeviceProcAddr next_gdpa = nullptr;
    PFN_vkDestroyDevice destroy = nullptr;
    PFN_vkQueueSubmit submit = nullptr;
    PFN_vkQueueSubmit2 submit2 = nullptr;
    PFN_vkQueueWaitIdle queue_wait_idle = nullptr;
    PFN_vkDeviceWaitIdle device_wait_idle = nullptr;
    PFN_vkWaitForFences wait_for_fences = nullptr;
    PFN_vkGetFenceStatus get_fence_status = nullptr;
    PFN_vkAcquireNextImageKHR acquire = nullptr;
    PFN_vkQueuePresentKHR present = nullptr;
    std::atomic<bool> lost{false};
};

// Dispatchable handles start with the loader's dispatch table pointer; a device's queues
// share the device's, a physical device its instance's.
void* key(const void* handle) { return *static_cast<void* const*>(handle); }

std::mutex registry_mutex;
std::unordered_map<void*, Instance> instances;
std::unordered_map<void*, Device*> devices;
std::atomic<long> submissions{0};

long lose_at() {
    const char* v = std::getenv("CAVE_LOSE_DEVICE_AT_SUBMIT");
    const long n = v ? std::atol(v) : 1;
    return n > 0 ? n : 1;
}

Device& device_of(const void* handle) {
    std::lock_guard lock(registry_mutex);
    return *devices.at(key(handle));
}

// Whether this submission finds the device lost (or loses it); at the loss the queue is
// drained first.
bool lost_at_submit(Device& d, VkQueue queue) {
    if (d.lost.load()) return true;
    if (submissions.fetch_add(1) + 1 < lose_at()) return false;
    if (!d.lost.exchange(true)) d.queue_wait_idle(queue);
    return true;
}

VKAPI_ATTR VkResult VKAPI_CALL QueueSubmit(VkQueue queue, uint32_t count, const VkSubmitInfo* submits, VkFence fence) {
    Device& d = device_of(queue);
    return lost_at_submit(d, queue) ? VK_ERROR_DEVICE_LOST : d.submit(queue, count, submits, fence);
}

VKAPI_ATTR VkResult VKAPI_CALL QueueSubmit2(VkQueue queue, uint32_t count, const VkSubmitInfo2* submits, VkFence fence) {
    Device& d = device_of(queue);
    return lost_at_submit(d, queue) ? VK_ERROR_DEVICE_LOST : d.submit2(queue, count, submits, fence);
}

// Once lost, waits return at once: a fence of a refused submission would never signal.
VKAPI_ATTR VkResult VKAPI_CALL WaitForFences(VkDevice device, uint32_t count, const VkFence* fences, VkBool32 all, uint64_t timeout) {
    Device& d = device_of(device);
    return d.lost.load() ? VK_ERROR_DEVICE_LOST : d.wait_for_fences(device, count, fences, all, timeout);
}

VKAPI_ATTR VkResult VKAPI_CALL GetFenceStatus(VkDevice device, VkFence fence) {
    Device& d = device_of(device);
    return d.lost.load() ? VK_ERROR_DEVICE_LOST : d.get_fence_status(device, fence);
}

VKAPI_ATTR VkResult VKAPI_CALL QueueWaitIdle(VkQueue queue) {
    Device& d = device_of(queue);
    const VkResult r = d.queue_wait_idle(queue);  // nothing new reaches the driver once lost
    return d.lost.load() ? VK_ERROR_DEVICE_LOST : r;
}

VKAPI_ATTR VkResult VKAPI_CALL DeviceWaitIdle(VkDevice device) {
    Device& d = device_of(device);
    const VkResult r = d.device_wait_idle(device);
    return d.lost.load() ? VK_ERROR_DEVICE_LOST : r;
}

VKAPI_ATTR VkResult VKAPI_CALL AcquireNextImageKHR(VkDevice device, VkSwapchainKHR swapchain, uint64_t timeout, VkSemaphore semaphore, VkFence fence,
                                                   uint32_t* index) {
    Device& d = device_of(device);
    return d.lost.load() ? VK_ERROR_DEVICE_LOST : d.acquire(device, swapchain, timeout, semaphore, fence, index);
}

VKAPI_ATTR VkResult VKAPI_CALL QueuePresentKHR(VkQueue queue, const VkPresentInfoKHR* info) {
    Device& d = device_of(queue);
    return d.lost.load() ? VK_ERROR_DEVICE_LOST : d.present(queue, info);
}

VKAPI_ATTR void VKAPI_CALL DestroyDevice(VkDevice device, const VkAllocationCallbacks* allocator) {
    Device* d = nullptr;
    {
        std::lock_guard lock(registry_mutex);
        const auto it = devices.find(key(device));
        if (it == devices.end()) return;
        d = it->second;
        devices.erase(it);
    }
    d->destroy(device, allocator);
    delete d;
}

VKAPI_ATTR VkResult VKAPI_CALL CreateDevice(VkPhysicalDevice physical, const VkDeviceCreateInfo* info, const VkAllocationCallbacks* allocator,
                                            VkDevice* device) {
    auto* link = static_cast<VkLayerDeviceCreateInfo*>(const_cast<void*>(info->pNext));
    while (link && !(link->sType == VK_STRUCTURE_TYPE_LOADER_DEVICE_CREATE_INFO && link->function == VK_LAYER_LINK_INFO))
        link = static_cast<VkLayerDeviceCreateInfo*>(const_cast<void*>(link->pNext));
    if (!link) return VK_ERROR_INITIALIZATION_FAILED;
    const PFN_vkGetInstanceProcAddr gipa = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
    const PFN_vkGetDeviceProcAddr gdpa = link->u.pLayerInfo->pfnNextGetDeviceProcAddr;
    link->u.pLayerInfo = link->u.pLayerInfo->pNext;  // the next layer's turn
    const auto create = reinterpret_cast<PFN_vkCreateDevice>(gipa(VK_NULL_HANDLE, "vkCreateDevice"));
    if (!create) return VK_ERROR_INITIALIZATION_FAILED;
    const VkResult r = create(physical, info, allocator, device);
    if (r != VK_SUCCESS) return r;
    auto* d = new Device;
    d->next_gdpa = gdpa;
    const auto get = [&](const char* name) { return gdpa(*device, name); };
    d->destroy = reinterpret_cast<PFN_vkDestroyDevice>(get("vkDestroyDevice"));
    d->submit = reinterpret_cast<PFN_vkQueueSubmit>(get("vkQueueSubmit"));
    d->submit2 = reinterpret_cast<PFN_vkQueueSubmit2>(get("vkQueueSubmit2"));
    if (!d->submit2) d->submit2 = reinterpret_cast<PFN_vkQueueSubmit2>(get("vkQueueSubmit2KHR"));
    d->queue_wait_idle = reinterpret_cast<PFN_vkQueueWaitIdle>(get("vkQueueWaitIdle"));
    d->device_wait_idle = reinterpret_cast<PFN_vkDeviceWaitIdle>(get("vkDeviceWaitIdle"));
    d->wait_for_fences = reinterpret_cast<PFN_vkWaitForFences>(get("vkWaitForFences"));
    d->get_fence_status = reinterpret_cast<PFN_vkGetFenceStatus>(get("vkGetFenceStatus"));
    d->acquire = reinterpret_cast<PFN_vkAcquireNextImageKHR>(get("vkAcquireNextImageKHR"));
    d->present = reinterpret_cast<PFN_vkQueuePresentKHR>(get("vkQueuePresentKHR"));
    std::lock_guard lock(registry_mutex);
    devices[key(*device)] = d;
    return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL CreateInstance(const VkInstanceCreateInfo* info, const VkAllocationCallbacks* allocator, VkInstance* instance) {
    auto* link = static_cast<VkLayerInstanceCreateInfo*>(const_cast<void*>(info->pNext));
    while (link && !(link->sType == VK_STRUCTURE_TYPE_LOADER_INSTANCE_CREATE_INFO && link->function == VK_LAYER_LINK_INFO))
        link = static_cast<VkLayerInstanceCreateInfo*>(const_cast<void*>(link->pNext));
    if (!link) return VK_ERROR_INITIALIZATION_FAILED;
    const PFN_vkGetInstanceProcAddr gipa = link->u.pLayerInfo->pfnNextGetInstanceProcAddr;
    link->u.pLayerInfo = link->u.pLayerInfo->pNext;
    const auto create = reinterpret_cast<PFN_vkCreateInstance>(gipa(VK_NULL_HANDLE, "vkCreateInstance"));
    if (!create) return VK_ERROR_INITIALIZATION_FAILED;
    const VkResult r = create(info, allocator, instance);
    if (r != VK_SUCCESS) return r;
    Instance i;
    i.next_gipa = gipa;
    i.destroy = reinterpret_cast<PFN_vkDestroyInstance>(gipa(*instance, "vkDestroyInstance"));
    std::lock_guard lock(registry_mutex);
    instances[key(*instance)] = i;
    return VK_SUCCESS;
}

VKAPI_ATTR void VKAPI_CALL DestroyInstance(VkInstance instance, const VkAllocationCallbacks* allocator) {
    Instance i;
    {
        std::lock_guard lock(registry_mutex);
        const auto it = instances.find(key(instance));
        if (it == instances.end()) return;
        i = it->second;
        instances.erase(it);
    }
    i.destroy(instance, allocator);
}

PFN_vkVoidFunction device_function(const char* name) {
    struct Entry {
        const char* name;
        PFN_vkVoidFunction fn;
    };
    static const Entry entries[] = {
        {"vkDestroyDevice", reinterpret_cast<PFN_vkVoidFunction>(&DestroyDevice)},
        {"vkQueueSubmit", reinterpret_cast<PFN_vkVoidFunction>(&QueueSubmit)},
        {"vkQueueSubmit2", reinterpret_cast<PFN_vkVoidFunction>(&QueueSubmit2)},
        {"vkQueueSubmit2KHR", reinterpret_cast<PFN_vkVoidFunction>(&QueueSubmit2)},
        {"vkWaitForFences", reinterpret_cast<PFN_vkVoidFunction>(&WaitForFences)},
        {"vkGetFenceStatus", reinterpret_cast<PFN_vkVoidFunction>(&GetFenceStatus)},
        {"vkQueueWaitIdle", reinterpret_cast<PFN_vkVoidFunction>(&QueueWaitIdle)},
        {"vkDeviceWaitIdle", reinterpret_cast<PFN_vkVoidFunction>(&DeviceWaitIdle)},
        {"vkAcquireNextImageKHR", reinterpret_cast<PFN_vkVoidFunction>(&AcquireNextImageKHR)},
        {"vkQueuePresentKHR", reinterpret_cast<PFN_vkVoidFunction>(&QueuePresentKHR)},
    };
    for (const Entry& e : entries)
        if (std::strcmp(e.name, name) == 0) return e.fn;
    return nullptr;
}

}  // namespace

extern "C" {

VK_LAYER_EXPORT VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL cave_lose_device_GetDeviceProcAddr(VkDevice device, const char* name) {
    if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&cave_lose_device_GetDeviceProcAddr);
    if (const PFN_vkVoidFunction fn = device_function(name)) return fn;
    return device_of(device).next_gdpa(device, name);
}

VK_LAYER_EXPORT VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL cave_lose_device_GetInstanceProcAddr(VkInstance instance, const char* name) {
    if (std::strcmp(name, "vkGetInstanceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&cave_lose_device_GetInstanceProcAddr);
    if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&cave_lose_device_GetDeviceProcAddr);
    if (std::strcmp(name, "vkCreateInstance") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&CreateInstance);
    if (std::strcmp(name, "vkDestroyInstance") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&DestroyInstance);
    if (std::strcmp(name, "vkCreateDevice") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&CreateDevice);
    if (const PFN_vkVoidFunction fn = device_function(name)) return fn;
    if (!instance) return nullptr;
    PFN_vkGetInstanceProcAddr next = nullptr;
    {
        std::lock_guard lock(registry_mutex);
        const auto it = instances.find(key(instance));
        if (it != instances.end()) next = it->second.next_gipa;
    }
    return next ? next(instance, name) : nullptr;
}

}  // extern "C"
