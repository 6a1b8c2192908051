#include "cave/render/offscreen.hpp"

#include <cstring>
#include <limits>

namespace cave {

OffscreenTarget::OffscreenTarget(GpuContext& gpu, Renderer& renderer, std::uint32_t width, std::uint32_t height)
    : gpu_(gpu), renderer_(renderer), width_(width), height_(height), slots_(renderer.frame_slots()) {
    if (width == 0 || height == 0 || width > gpu.limits().maxImageDimension2D || height > gpu.limits().maxImageDimension2D) {
        throw RenderError("image size " + std::to_string(width) + "x" + std::to_string(height) + " is not supported by " + gpu.device_name());
    }
    pool_ = make_command_pool(gpu, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT);
    for (auto& slot : slots_) {
        slot.color = GpuImage(gpu, width, height, renderer.color_format(), VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                              VK_IMAGE_ASPECT_COLOR_BIT);
        slot.depth = GpuImage(gpu, width, height, Renderer::depth_format,
                              VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                              VK_IMAGE_ASPECT_DEPTH_BIT);
        slot.readback = GpuBuffer(gpu, VkDeviceSize{width} * height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
        slot.cmd = allocate_command_buffer(gpu, pool_.get());
        slot.fence = make_fence(gpu, true);
    }
    scratch_.width = width;
    scratch_.height = height;
}

OffscreenTarget::~OffscreenTarget() {
    // Wait, but deliver nothing: the sink may refer to objects already gone.
    for (auto& slot : slots_) {
        const VkFence fence = slot.fence.get();
        if (fence) vkWaitForFences(gpu_.device(), 1, &fence, VK_TRUE, 60'000'000'000ull);
    }
}

void OffscreenTarget::set_depth_sink(DepthSink sink) {
    static_assert(Renderer::depth_format == VK_FORMAT_D32_SFLOAT, "depth readback copies 32-bit floats");
    finish();
    depth_sink_ = std::move(sink);
    if (!depth_sink_) return;
    for (auto& slot : slots_)
        if (!slot.depth_readback.get())
            slot.depth_readback = GpuBuffer(gpu_, VkDeviceSize{width_} * height_ * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
}

void OffscreenTarget::set_warp(std::shared_ptr<WarpPass> warp) {
    finish();
    warp_ = std::move(warp);
    for (auto& slot : slots_)
        if (warp_ && !slot.drawn)
            slot.drawn = GpuImage(gpu_, width_, height_, renderer_.color_format(), VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                                  VK_IMAGE_ASPECT_COLOR_BIT);
}

void OffscreenTarget::complete(std::uint32_t slot_index) {
    Slot& slot = slots_[slot_index];
    const VkFence fence = slot.fence.get();
    // A bounded wait: a lost or hung device is an error, not a hang.
    const VkResult waited = vkWaitForFences(gpu_.device(), 1, &fence, VK_TRUE, 60'000'000'000ull);
    if (waited == VK_TIMEOUT) throw RenderError("the GPU did not finish a frame within 60 s (" + gpu_.device_name() + ")");
    if (waited == VK_ERROR_DEVICE_LOST) throw RenderError("the Vulkan device was lost (" + gpu_.device_name() + ")");
    vk_check(waited, "vkWaitForFences");
    renderer_.retire(slot_index);
    if (!slot.pending) return;
    slot.pending = false;
    if (sink_) {
        scratch_.pixels.resize(std::size_t{width_} * height_ * 4);
        std::memcpy(scratch_.pixels.data(), slot.readback.mapped(), scratch_.pixels.size());
        sink_(slot.frame, scratch_);
    }
    if (depth_sink_ && slot.depth_readback.get()) {
        depth_scratch_.resize(std::size_t{width_} * height_);
        std::memcpy(depth_scratch_.data(), slot.depth_readback.mapped(), depth_scratch_.size() * sizeof(float));
        depth_sink_(slot.frame, depth_scratch_);
    }
}

std::uint64_t OffscreenTarget::submit(const DrawList& draws, std::span<const RenderView> views) {
    return submit_recorded([&](VkCommandBuffer cmd, std::uint32_t slot, VkImageView color, VkImageView depth, VkExtent2D extent) {
        return renderer_.record(cmd, slot, draws, views, color, depth, extent, slots_[slot].depth.get());
    });
}

std::uint64_t OffscreenTarget::submit_recorded(RecordFn record) {
    const std::uint64_t frame = next_frame_++;
    const auto slot_index = static_cast<std::uint32_t>(frame % slots_.size());
    complete(slot_index);
    Slot& slot = slots_[slot_index];

    vk_check(vkResetCommandBuffer(slot.cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(vkBeginCommandBuffer(slot.cmd, &begin), "vkBeginCommandBuffer");
    transition_image(slot.cmd, slot.color.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_COPY_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    transition_image(slot.cmd, slot.depth.get(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                     VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, 0,
                     VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                     VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    if (warp_) {
        // The views into their own image, then through the correction into the frame.
        transition_image(slot.cmd, slot.drawn.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        last_stats_ = record(slot.cmd, slot_index, slot.drawn.view(), slot.depth.view(), {width_, height_});
        transition_image(slot.cmd, slot.drawn.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                         VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
        warp_->record(slot.cmd, slot.drawn.view(), slot.color.view(), {width_, height_});
    } else {
        last_stats_ = record(slot.cmd, slot_index, slot.color.view(), slot.depth.view(), {width_, height_});
    }
    transition_image(slot.cmd, slot.color.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {width_, height_, 1};
    vkCmdCopyImageToBuffer(slot.cmd, slot.color.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, slot.readback.get(), 1, &copy);
    if (depth_sink_) {
        transition_image(slot.cmd, slot.depth.get(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                         VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy depth_copy{};
        depth_copy.imageSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
        depth_copy.imageExtent = {width_, height_, 1};
        vkCmdCopyImageToBuffer(slot.cmd, slot.depth.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, slot.depth_readback.get(), 1, &depth_copy);
    }
    memory_barrier(slot.cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    vk_check(vkEndCommandBuffer(slot.cmd), "vkEndCommandBuffer");

    const VkFence fence = slot.fence.get();
    vk_check(vkResetFences(gpu_.device(), 1, &fence), "vkResetFences");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &slot.cmd;
    const VkResult submitted = vkQueueSubmit(gpu_.queue(), 1, &submit, fence);
    if (submitted == VK_ERROR_DEVICE_LOST) throw RenderError("the Vulkan device was lost (" + gpu_.device_name() + ")");
    vk_check(submitted, "vkQueueSubmit");
    slot.pending = true;
    slot.frame = frame;
    return frame;
}

void OffscreenTarget::finish() {
    // Oldest first, so the sink sees frames in order.
    const auto n = static_cast<std::uint32_t>(slots_.size());
    for (std::uint32_t k = 0; k < n; ++k) complete(static_cast<std::uint32_t>((next_frame_ + k) % n));
}

ImageRgba8 OffscreenTarget::render(const DrawList& draws, std::span<const RenderView> views) {
    finish();
    ImageRgba8 result;
    ImageSink previous = std::move(sink_);
    sink_ = [&](std::uint64_t, const ImageRgba8& image) { result = image; };
    submit(draws, views);
    finish();
    sink_ = std::move(previous);
    return result;
}

}  // namespace cave
