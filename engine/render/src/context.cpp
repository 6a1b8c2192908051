#include "cave/render/context.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>

#include "cave/core/log.hpp"

namespace cave {

std::string vk_result_name(VkResult r) {
    // A table of cases the formatter cannot lay out stably:
    // clang-format off
    switch (r) {
#define CAVE_VK_CASE(x) case x: return #x;
        CAVE_VK_CASE(VK_SUCCESS)
        CAVE_VK_CASE(VK_NOT_READY)
        CAVE_VK_CASE(VK_TIMEOUT)
        CAVE_VK_CASE(VK_INCOMPLETE)
        CAVE_VK_CASE(VK_SUBOPTIMAL_KHR)
        CAVE_VK_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        CAVE_VK_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        CAVE_VK_CASE(VK_ERROR_INITIALIZATION_FAILED)
        CAVE_VK_CASE(VK_ERROR_DEVICE_LOST)
        CAVE_VK_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        CAVE_VK_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        CAVE_VK_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        CAVE_VK_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        CAVE_VK_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        CAVE_VK_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        CAVE_VK_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        CAVE_VK_CASE(VK_ERROR_SURFACE_LOST_KHR)
        CAVE_VK_CASE(VK_ERROR_OUT_OF_DATE_KHR)
        CAVE_VK_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
#undef CAVE_VK_CASE
        default: return "VkResult " + std::to_string(static_cast<int>(r));
    }
    // clang-format on
}

namespace {

constexpr const char* validation_layer = "VK_LAYER_KHRONOS_validation";
constexpr const char* no_driver_help =
    "no Vulkan device found. For headless rendering on the CPU install Mesa's lavapipe "
    "(Debian package mesa-vulkan-drivers; tools/setup does this), or a GPU driver";

bool env_flag(const char* name) {
    const char* v = std::getenv(name);
    return v && *v && std::strcmp(v, "0") != 0;
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

const char* type_name(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
        default: return "other";
    }
}

int type_rank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

bool instance_extension_available(const char* name) {
    std::uint32_t count = 0;
    vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> all(count);
    vkEnumerateInstanceExtensionProperties(nullptr, &count, all.data());
    return std::any_of(all.begin(), all.end(), [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

bool device_extension_available(VkPhysicalDevice device, const char* name) {
    std::uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> all(count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, all.data());
    return std::any_of(all.begin(), all.end(), [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

// The hardware swap barrier: the extension and its feature, both offered, and the surface
// query it needs. Empty when all are there (`feature` then ready to chain), else why not --
// said once by whoever wanted it.
std::string present_barrier_offered(VkPhysicalDevice device, const std::string& name, bool surface_capabilities2,
                                    VkPhysicalDevicePresentBarrierFeaturesNV& feature) {
    if (!device_extension_available(device, VK_NV_PRESENT_BARRIER_EXTENSION_NAME))
        return name + " does not offer " VK_NV_PRESENT_BARRIER_EXTENSION_NAME;
    if (!surface_capabilities2)
        return "the Vulkan loader does not offer " VK_KHR_GET_SURFACE_CAPABILITIES_2_EXTENSION_NAME " (to ask a surface for it)";
    VkPhysicalDeviceFeatures2 query{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    query.pNext = &feature;
    vkGetPhysicalDeviceFeatures2(device, &query);
    feature.pNext = nullptr;
    if (!feature.presentBarrier) return name + " offers " VK_NV_PRESENT_BARRIER_EXTENSION_NAME " without its presentBarrier feature";
    return {};
}

// The Vulkan 1.3 device to use: the one whose name contains `wanted` (else CAVE_GPU's),
// of the best type; null with `why` when there is none.
VkPhysicalDevice choose_device(const std::vector<VkPhysicalDevice>& devices, std::string wanted, std::string& why) {
    if (wanted.empty()) {
        if (const char* env = std::getenv("CAVE_GPU")) wanted = env;
    }
    VkPhysicalDevice best = VK_NULL_HANDLE;
    int best_rank = 1000;
    std::string names;
    for (auto d : devices) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(d, &p);
        names += std::string(names.empty() ? "" : ", ") + p.deviceName;
        if (VK_API_VERSION_MINOR(p.apiVersion) < 3 && VK_API_VERSION_MAJOR(p.apiVersion) == 1) continue;
        if (!wanted.empty() && lower(p.deviceName).find(lower(wanted)) == std::string::npos) continue;
        const int rank = type_rank(p.deviceType);
        if (rank < best_rank) {
            best = d;
            best_rank = rank;
        }
    }
    if (!best)
        why = wanted.empty() ? "no Vulkan 1.3 device among: " + names : "no Vulkan 1.3 device matches '" + wanted + "' (devices: " + names + ")";
    return best;
}

bool layer_available(const char* name) {
    std::uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

VkInstance create_bare_instance() {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    VkInstance instance = VK_NULL_HANDLE;
    if (vkCreateInstance(&info, nullptr, &instance) != VK_SUCCESS) return VK_NULL_HANDLE;
    return instance;
}

}  // namespace

VKAPI_ATTR VkBool32 VKAPI_CALL GpuContext::on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                                            const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<GpuContext*>(user);
    const char* message = data && data->pMessage ? data->pMessage : "(no message)";
    if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
        self->validation_errors_.fetch_add(1);
        self->last_validation_error_ = message;
        log_error("vulkan", "validation: {}", message);
    } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
        log_warn("vulkan", "validation: {}", message);
    }
    return VK_FALSE;
}

std::vector<std::string> GpuContext::list_devices() {
    std::vector<std::string> out;
    VkInstance instance = create_bare_instance();
    if (!instance) return out;
    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    for (auto d : devices) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(d, &p);
        out.push_back(std::string(p.deviceName) + " (" + type_name(p.deviceType) + ")");
    }
    vkDestroyInstance(instance, nullptr);
    return out;
}

GpuContext::GpuContext(const GpuOptions& options) {
    validation_ = options.validation || env_flag("CAVE_VALIDATION");
    if (validation_ && !layer_available(validation_layer)) {
        log_warn("vulkan", "validation requested but {} is not installed (Debian package vulkan-validationlayers)", validation_layer);
        validation_ = false;
    }

    std::vector<const char*> extensions;
    for (const auto& e : options.instance_extensions) extensions.push_back(e.c_str());
    if (options.want_present_barrier && instance_extension_available(VK_KHR_GET_SURFACE_CAPABILITIES_2_EXTENSION_NAME)) {
        extensions.push_back(VK_KHR_GET_SURFACE_CAPABILITIES_2_EXTENSION_NAME);
        surface_capabilities2_ = true;
    }
    if (validation_) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    std::vector<const char*> layers;
    if (validation_) layers.push_back(validation_layer);

    VkDebugUtilsMessengerCreateInfoEXT debug{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    debug.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    debug.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                        VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    debug.pfnUserCallback = &GpuContext::on_debug_message;
    debug.pUserData = this;

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "cave";
    app.pEngineName = "cave";
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = validation_ ? &debug : nullptr;
    info.pApplicationInfo = &app;
    info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    const VkResult created = vkCreateInstance(&info, nullptr, &instance_);
    if (created == VK_ERROR_INCOMPATIBLE_DRIVER) throw RenderError(no_driver_help);
    vk_check(created, "vkCreateInstance");

    if (validation_) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        if (create) vk_check(create(instance_, &debug, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
    }

    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance_, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance_, &count, devices.data());
    if (devices.empty()) {
        release();
        throw RenderError(no_driver_help);
    }

    std::string why;
    const VkPhysicalDevice best = choose_device(devices, options.gpu_name, why);
    if (!best) {
        release();
        throw RenderError(why);
    }
    physical_ = best;
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(physical_, &props);
    device_name_ = props.deviceName;
    device_type_ = props.deviceType;
    limits_ = props.limits;
    vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);

    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(physical_, &count, families.data());
    bool found = false;
    for (std::uint32_t i = 0; i < count && !found; ++i) {
        const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[i].queueFlags & need) == need) {
            queue_family_ = i;
            found = true;
        }
    }
    if (!found) {
        release();
        throw RenderError(device_name_ + " has no graphics+compute queue");
    }

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    // Vulkan 1.3 features the renderer relies on: dynamic rendering and synchronization2
    // (required), maintenance4 (glslang's vulkan1.3 compute shaders use LocalSizeId).
    VkPhysicalDeviceVulkan13Features supported13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 supported{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    supported.pNext = &supported13;
    vkGetPhysicalDeviceFeatures2(physical_, &supported);
    if (!supported13.dynamicRendering || !supported13.synchronization2) {
        release();
        throw RenderError(device_name_ + " lacks Vulkan 1.3 dynamic rendering or synchronization2");
    }
    VkPhysicalDeviceVulkan13Features v13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    v13.dynamicRendering = VK_TRUE;
    v13.synchronization2 = VK_TRUE;
    v13.maintenance4 = supported13.maintenance4;
    std::vector<const char*> device_extensions;
    if (options.want_swapchain) device_extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    VkPhysicalDevicePresentBarrierFeaturesNV barrier{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PRESENT_BARRIER_FEATURES_NV};
    if (options.want_swapchain && options.want_present_barrier) {
        present_barrier_missing_ = present_barrier_offered(physical_, device_name_, surface_capabilities2_, barrier);
        if (present_barrier_missing_.empty()) {
            device_extensions.push_back(VK_NV_PRESENT_BARRIER_EXTENSION_NAME);
            v13.pNext = &barrier;
            present_barrier_ = true;
        }
    }
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.pNext = &v13;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = static_cast<std::uint32_t>(device_extensions.size());
    device_info.ppEnabledExtensionNames = device_extensions.data();
    const VkResult device_result = vkCreateDevice(physical_, &device_info, nullptr, &device_);
    if (device_result != VK_SUCCESS) {
        release();
        throw RenderError("vkCreateDevice on " + device_name_ + ": " + vk_result_name(device_result));
    }
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool_info.queueFamilyIndex = queue_family_;
    VkCommandPool pool = VK_NULL_HANDLE;
    vk_check(vkCreateCommandPool(device_, &pool_info, nullptr, &pool), "vkCreateCommandPool");
    upload_pool_ = UniqueCommandPool(device_, pool);
    log_info("render", "Vulkan device: {} ({}){}", device_name_, type_name(device_type_), validation_ ? ", validation on" : "");
}

GpuContext::~GpuContext() { release(); }

void GpuContext::release() {
    if (device_) vkDeviceWaitIdle(device_);
    upload_pool_.reset();
    if (device_) vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
        messenger_ = VK_NULL_HANDLE;
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
}

std::uint32_t GpuContext::find_memory_type(std::uint32_t type_bits, VkMemoryPropertyFlags required) const {
    for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
        if ((type_bits & (1u << i)) && (memory_.memoryTypes[i].propertyFlags & required) == required) return i;
    }
    throw RenderError("no Vulkan memory type with the required properties on " + device_name_);
}

VkCommandBuffer GpuContext::begin_one_time() {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = upload_pool_.get();
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    vk_check(vkAllocateCommandBuffers(device_, &alloc, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    return cmd;
}

void GpuContext::end_one_time(VkCommandBuffer cmd) {
    vk_check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    vk_check(vkQueueSubmit(queue_, 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit");
    const VkResult waited = vkQueueWaitIdle(queue_);
    vkFreeCommandBuffers(device_, upload_pool_.get(), 1, &cmd);
    if (waited == VK_ERROR_DEVICE_LOST) throw RenderError("the Vulkan device was lost (" + device_name_ + ")");
    vk_check(waited, "vkQueueWaitIdle");
}

void GpuContext::wait_idle() const {
    if (device_) vkDeviceWaitIdle(device_);
}

}  // namespace cave
