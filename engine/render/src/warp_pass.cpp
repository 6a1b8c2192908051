#include "cave/render/warp_pass.hpp"

#include <array>
#include <cmath>

#include "cave/render/pipeline.hpp"
#include "cave/shaders/warp.frag.h"
#include "cave/shaders/warp.vert.h"

namespace cave {

namespace {

constexpr std::int32_t present = 1, texel_centres = 2;

}  // namespace

WarpPass::WarpPass(GpuContext& gpu, VkFormat color_format, std::vector<Screen> screens) : gpu_(gpu), screens_(std::move(screens)) {
    // Every screen's grids in one buffer of floats; each screen's place in it in its push constants.
    std::vector<float> values{0.0f};  // never empty
    for (const Screen& s : screens_) {
        Push p{};
        p.target[0] = p.source[0] = s.viewport.x;
        p.target[1] = p.source[1] = s.viewport.y;
        p.target[2] = p.source[2] = static_cast<std::int32_t>(s.viewport.width);
        p.target[3] = p.source[3] = static_cast<std::int32_t>(s.viewport.height);
        const auto place = [&](std::int32_t(&out)[4], std::uint32_t columns, std::uint32_t rows, bool centres) {
            out[0] = static_cast<std::int32_t>(values.size());
            out[1] = static_cast<std::int32_t>(columns);
            out[2] = static_cast<std::int32_t>(rows);
            out[3] = present | (centres ? texel_centres : 0);
        };
        if (const auto& w = s.correction.warp) {
            place(p.warp, w->columns, w->rows, w->texel_centres);
            for (const vec2& v : w->points) values.insert(values.end(), {v.x, v.y});
        }
        if (const auto& b = s.correction.blend) {
            place(p.blend, b->columns, b->rows, b->texel_centres);
            values.insert(values.end(), b->weights.begin(), b->weights.end());
        }
        if (const auto& b = s.correction.black_level) {
            place(p.black, b->columns, b->rows, b->texel_centres);
            values.insert(values.end(), b->weights.begin(), b->weights.end());
        }
        pushes_.push_back(p);
    }
    maps_ = GpuBuffer(gpu, values.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    maps_.write(values.data(), values.size() * sizeof(float));

    const VkDevice device = gpu.device();
    VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};  // texelFetch: no filtering
    sampler.magFilter = sampler.minFilter = VK_FILTER_NEAREST;
    sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    VkSampler s = VK_NULL_HANDLE;
    vk_check(vkCreateSampler(device, &sampler, nullptr, &s), "vkCreateSampler");
    sampler_ = UniqueSampler(device, s);

    const std::array<VkDescriptorSetLayoutBinding, 2> bindings{{
        {0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
        {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
    }};
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = static_cast<std::uint32_t>(bindings.size());
    set_info.pBindings = bindings.data();
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    vk_check(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout), "vkCreateDescriptorSetLayout");
    set_layout_ = UniqueDescriptorSetLayout(device, set_layout);

    const std::array<VkDescriptorPoolSize, 2> sizes{{{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 16}}};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = 16;  // a drawn image per frame slot
    pool_info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
    pool_info.pPoolSizes = sizes.data();
    VkDescriptorPool pool = VK_NULL_HANDLE;
    vk_check(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
    pool_ = UniqueDescriptorPool(device, pool);

    VkPushConstantRange push{VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(Push)};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    vk_check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout), "vkCreatePipelineLayout");
    layout_ = UniquePipelineLayout(device, layout);

    PipelineDesc desc;
    desc.vert = spirv_warp_vert;
    desc.frag = spirv_warp_frag;
    desc.depth_test = false;
    desc.depth_write = false;
    pipeline_ = build_graphics_pipeline(gpu, desc, layout, color_format, VK_FORMAT_UNDEFINED);
}

VkDescriptorSet WarpPass::set_for(VkImageView drawn) {
    if (const auto it = sets_.find(drawn); it != sets_.end()) return it->second;
    if (sets_.size() >= 16) {
        // A window's drawn image is made again with its swapchain (after the device went idle):
        // the sets of the images before are no longer used; start the pool afresh.
        vk_check(vkResetDescriptorPool(gpu_.device(), pool_.get(), 0), "vkResetDescriptorPool");
        sets_.clear();
    }
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool_.get();
    alloc.descriptorSetCount = 1;
    const VkDescriptorSetLayout layout = set_layout_.get();
    alloc.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    vk_check(vkAllocateDescriptorSets(gpu_.device(), &alloc, &set), "vkAllocateDescriptorSets");
    const VkDescriptorImageInfo image{sampler_.get(), drawn, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    const VkDescriptorBufferInfo buffer{maps_.get(), 0, VK_WHOLE_SIZE};
    std::array<VkWriteDescriptorSet, 2> writes{};
    writes[0] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &image, nullptr, nullptr};
    writes[1] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 1, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &buffer, nullptr};
    vkUpdateDescriptorSets(gpu_.device(), static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
    sets_[drawn] = set;
    return set;
}

void WarpPass::record(VkCommandBuffer cmd, VkImageView drawn, VkImageView target, VkExtent2D extent) {
    const VkDescriptorSet set = set_for(drawn);
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = target;
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.clearValue.color = {{0.0f, 0.0f, 0.0f, 1.0f}};
    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, extent};
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachments = &color;
    vkCmdBeginRendering(cmd, &rendering);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_.get(), 0, 1, &set, 0, nullptr);
    vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
    vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
    for (std::size_t i = 0; i < screens_.size(); ++i) {
        const PixelRect& v = screens_[i].viewport;
        // Clipped to the target (a viewport may reach past a smaller window).
        const std::int32_t x0 = std::max(v.x, 0), y0 = std::max(v.y, 0);
        const std::int32_t x1 = std::min(v.x + static_cast<std::int32_t>(v.width), static_cast<std::int32_t>(extent.width));
        const std::int32_t y1 = std::min(v.y + static_cast<std::int32_t>(v.height), static_cast<std::int32_t>(extent.height));
        if (x1 <= x0 || y1 <= y0) continue;
        const VkViewport viewport{
            static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1 - x0), static_cast<float>(y1 - y0), 0.0f, 1.0f};
        const VkRect2D scissor{{x0, y0}, {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(Push), &pushes_[i]);
        vkCmdDraw(cmd, 3, 1, 0, 0);
    }
    vkCmdEndRendering(cmd);
}

}  // namespace cave
