#pragma once
// Graphics pipelines from a short description: the engine's one place that fills in
// Vulkan's pipeline state. Viewport, scissor, cull mode and front face are dynamic.
#include <cstdint>
#include <span>
#include <vector>

#include "cave/render/context.hpp"

namespace cave {

struct PipelineDesc {
    enum class Blend { none, alpha, additive };
    std::span<const std::uint32_t> vert;  // SPIR-V
    std::span<const std::uint32_t> frag;
    std::vector<VkVertexInputBindingDescription> bindings;
    std::vector<VkVertexInputAttributeDescription> attributes;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    bool depth_test = true;
    bool depth_write = true;
    Blend blend = Blend::none;
    // Specialisation constants of both stages: constant_id i takes specialization[i]
    // (32 bits: a bool is 0 or 1, an int its value). Empty: the shaders' defaults.
    std::vector<std::uint32_t> specialization;
};

UniqueShaderModule make_shader(VkDevice device, const std::uint32_t* code, std::size_t bytes);

// For dynamic rendering into one colour attachment of `color_format` and `depth_format`.
UniquePipeline build_graphics_pipeline(const GpuContext& gpu, const PipelineDesc& desc, VkPipelineLayout layout, VkFormat color_format,
                                       VkFormat depth_format);

// Begins dynamic rendering into `color` (cleared to black) and `depth` (cleared to far),
// both in their attachment layouts; end it with vkCmdEndRendering.
void begin_rendering(VkCommandBuffer cmd, VkImageView color, VkImageView depth, VkExtent2D extent);
// Rendering again into what begin_rendering cleared, keeping both attachments' contents;
// `depth_read_only`: the depth in DEPTH_READ_ONLY_OPTIMAL (tested, and sampled too).
void resume_rendering(VkCommandBuffer cmd, VkImageView color, VkImageView depth, VkExtent2D extent, bool depth_read_only);

}  // namespace cave
