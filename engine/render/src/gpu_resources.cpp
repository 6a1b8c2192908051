#include "cave/render/gpu_resources.hpp"

#include <cstring>

namespace cave {

GpuBuffer::GpuBuffer(const GpuContext& gpu, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible) : size_(size) {
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size > 0 ? size : 4;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkBuffer buffer = VK_NULL_HANDLE;
    vk_check(vkCreateBuffer(gpu.device(), &info, nullptr, &buffer), "vkCreateBuffer");
    buffer_ = UniqueBuffer(gpu.device(), buffer);

    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(gpu.device(), buffer, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex =
        gpu.find_memory_type(req.memoryTypeBits, host_visible ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                                              : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VkDeviceMemory memory = VK_NULL_HANDLE;
    vk_check(vkAllocateMemory(gpu.device(), &alloc, nullptr, &memory), "vkAllocateMemory (buffer)");
    memory_ = UniqueMemory(gpu.device(), memory);
    vk_check(vkBindBufferMemory(gpu.device(), buffer, memory, 0), "vkBindBufferMemory");
    if (host_visible) vk_check(vkMapMemory(gpu.device(), memory, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
}

void GpuBuffer::write(const void* data, VkDeviceSize bytes, VkDeviceSize offset) {
    if (!mapped_) throw RenderError("GpuBuffer::write on a buffer that is not host-visible");
    if (offset + bytes > size_) throw RenderError("GpuBuffer::write past the end of the buffer");
    std::memcpy(static_cast<char*>(mapped_) + offset, data, static_cast<std::size_t>(bytes));
}

GpuImage::GpuImage(const GpuContext& gpu, std::uint32_t width, std::uint32_t height, VkFormat format, VkImageUsageFlags usage,
                   VkImageAspectFlags aspect)
    : format_(format), width_(width), height_(height) {
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {width, height, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = usage;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage image = VK_NULL_HANDLE;
    vk_check(vkCreateImage(gpu.device(), &info, nullptr, &image), "vkCreateImage");
    image_ = UniqueImage(gpu.device(), image);

    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(gpu.device(), image, &req);
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = gpu.find_memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VkDeviceMemory memory = VK_NULL_HANDLE;
    vk_check(vkAllocateMemory(gpu.device(), &alloc, nullptr, &memory), "vkAllocateMemory (image)");
    memory_ = UniqueMemory(gpu.device(), memory);
    vk_check(vkBindImageMemory(gpu.device(), image, memory, 0), "vkBindImageMemory");

    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {aspect, 0, 1, 0, 1};
    VkImageView image_view = VK_NULL_HANDLE;
    vk_check(vkCreateImageView(gpu.device(), &view, nullptr, &image_view), "vkCreateImageView");
    view_ = UniqueImageView(gpu.device(), image_view);
}

UniqueCommandPool make_command_pool(const GpuContext& gpu, VkCommandPoolCreateFlags flags) {
    VkCommandPoolCreateInfo info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    info.flags = flags;
    info.queueFamilyIndex = gpu.queue_family();
    VkCommandPool pool = VK_NULL_HANDLE;
    vk_check(vkCreateCommandPool(gpu.device(), &info, nullptr, &pool), "vkCreateCommandPool");
    return UniqueCommandPool(gpu.device(), pool);
}

VkCommandBuffer allocate_command_buffer(const GpuContext& gpu, VkCommandPool pool) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    vk_check(vkAllocateCommandBuffers(gpu.device(), &alloc, &cmd), "vkAllocateCommandBuffers");
    return cmd;
}

UniqueFence make_fence(const GpuContext& gpu, bool signaled) {
    VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    info.flags = signaled ? VkFenceCreateFlags{VK_FENCE_CREATE_SIGNALED_BIT} : VkFenceCreateFlags{0};
    VkFence fence = VK_NULL_HANDLE;
    vk_check(vkCreateFence(gpu.device(), &info, nullptr, &fence), "vkCreateFence");
    return UniqueFence(gpu.device(), fence);
}

UniqueSemaphore make_semaphore(const GpuContext& gpu) {
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    VkSemaphore semaphore = VK_NULL_HANDLE;
    vk_check(vkCreateSemaphore(gpu.device(), &info, nullptr, &semaphore), "vkCreateSemaphore");
    return UniqueSemaphore(gpu.device(), semaphore);
}

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                    VkAccessFlags2 dst_access) {
    VkMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    barrier.srcStageMask = src_stage;
    barrier.srcAccessMask = src_access;
    barrier.dstStageMask = dst_stage;
    barrier.dstAccessMask = dst_access;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.memoryBarrierCount = 1;
    dep.pMemoryBarriers = &barrier;
    vkCmdPipelineBarrier2(cmd, &dep);
}

void transition_image(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                      VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
    VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    barrier.srcStageMask = src_stage;
    barrier.srcAccessMask = src_access;
    barrier.dstStageMask = dst_stage;
    barrier.dstAccessMask = dst_access;
    barrier.oldLayout = from;
    barrier.newLayout = to;
    barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.image = image;
    barrier.subresourceRange = {aspect, 0, 1, 0, VK_REMAINING_ARRAY_LAYERS};  // every layer (a quad-buffer swapchain has two)
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &barrier;
    vkCmdPipelineBarrier2(cmd, &dep);
}

GpuImage upload_texture(GpuContext& gpu, std::uint32_t width, std::uint32_t height, std::span<const std::uint8_t> rgba, bool srgb) {
    if (rgba.size() < std::size_t{width} * height * 4) throw RenderError("upload_texture: pixel data shorter than the image");
    GpuImage image(gpu, width, height, srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM,
                   VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
    GpuBuffer staging(gpu, rgba.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
    staging.write(rgba.data(), rgba.size());
    gpu.submit_and_wait([&](VkCommandBuffer cmd) {
        transition_image(cmd, image.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                         VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {width, height, 1};
        vkCmdCopyBufferToImage(cmd, staging.get(), image.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
        transition_image(cmd, image.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                         VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    });
    return image;
}

}  // namespace cave
