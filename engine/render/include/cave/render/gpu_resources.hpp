#pragma once
// Buffers and images with their memory, as move-only owners.
//
// Memory is one allocation per resource: the engine holds hundreds of resources, not
// hundreds of thousands, so a sub-allocator would buy little yet. Buffers the CPU writes
// every frame are host-visible and stay mapped.
#include <cstddef>
#include <cstdint>
#include <span>

#include "cave/render/context.hpp"

namespace cave {

class GpuBuffer {
public:
    GpuBuffer() = default;
    // host_visible: mapped for the CPU (coherent); else device-local.
    GpuBuffer(const GpuContext& gpu, VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible);

    VkBuffer get() const { return buffer_.get(); }
    VkDeviceSize size() const { return size_; }
    void* mapped() const { return mapped_; }
    explicit operator bool() const { return static_cast<bool>(buffer_); }
    // Copies into the mapped memory at `offset` (host-visible buffers only).
    void write(const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);

private:
    UniqueBuffer buffer_;
    UniqueMemory memory_;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
};

class GpuImage {
public:
    GpuImage() = default;
    GpuImage(const GpuContext& gpu, std::uint32_t width, std::uint32_t height, VkFormat format, VkImageUsageFlags usage, VkImageAspectFlags aspect);

    VkImage get() const { return image_.get(); }
    VkImageView view() const { return view_.get(); }
    VkFormat format() const { return format_; }
    std::uint32_t width() const { return width_; }
    std::uint32_t height() const { return height_; }
    explicit operator bool() const { return static_cast<bool>(image_); }

private:
    UniqueImage image_;
    UniqueMemory memory_;
    UniqueImageView view_;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    std::uint32_t width_ = 0;
    std::uint32_t height_ = 0;
};

// Small synchronisation and command objects for frame slots.
UniqueCommandPool make_command_pool(const GpuContext& gpu, VkCommandPoolCreateFlags flags);
VkCommandBuffer allocate_command_buffer(const GpuContext& gpu, VkCommandPool pool);  // freed with the pool
UniqueFence make_fence(const GpuContext& gpu, bool signaled);
UniqueSemaphore make_semaphore(const GpuContext& gpu);

// Records a global memory barrier: writes of src_stage/src_access made visible to dst.
void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage,
                    VkAccessFlags2 dst_access);

// Records a layout transition with a full pipeline barrier on the given stages.
void transition_image(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                      VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

// Uploads RGBA8 pixels into a new sampled image (waits for the copy).
GpuImage upload_texture(GpuContext& gpu, std::uint32_t width, std::uint32_t height, std::span<const std::uint8_t> rgba, bool srgb);

}  // namespace cave
