#include "cave/render/baseline.hpp"

#include "cave/render/pipeline.hpp"
#include "cave/render/renderer.hpp"
#include "cave/shaders/baseline.frag.h"
#include "cave/shaders/baseline.vert.h"

namespace cave {

BaselineRenderer::BaselineRenderer(GpuContext& gpu, const AssetStore& assets, const DrawList& draws, VkFormat color_format) : gpu_(gpu) {
    std::vector<vec3> triangles;
    for (const DrawBatch& b : draws.batches) {
        if (b.external) continue;
        const MeshPrimitive& p = assets.get(b.mesh).primitives.at(b.primitive);
        const std::size_t count = p.indices.empty() ? p.positions.size() : p.indices.size();
        for (std::uint32_t i = 0; i < b.instance_count; ++i) {
            const mat4& model = draws.instances[b.first_instance + i].model;
            for (std::size_t k = 0; k < count; ++k) {
                const std::size_t v = p.indices.empty() ? k : p.indices[k];
                triangles.push_back(vec3(model * vec4(p.positions[v], 1.0f)));
            }
        }
    }
    vertex_count_ = static_cast<std::uint32_t>(triangles.size());
    vertices_ = GpuBuffer(gpu, std::max<std::size_t>(triangles.size(), 1) * sizeof(vec3), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
    if (!triangles.empty()) vertices_.write(triangles.data(), triangles.size() * sizeof(vec3));

    VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(mat4)};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    vk_check(vkCreatePipelineLayout(gpu.device(), &layout_info, nullptr, &layout), "vkCreatePipelineLayout");
    layout_ = UniquePipelineLayout(gpu.device(), layout);
    PipelineDesc d;
    d.vert = spirv_baseline_vert;
    d.frag = spirv_baseline_frag;
    d.bindings = {{0, sizeof(vec3), VK_VERTEX_INPUT_RATE_VERTEX}};
    d.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0}};
    pipeline_ = build_graphics_pipeline(gpu, d, layout, color_format, Renderer::depth_format);
}

BaselineRenderer::~BaselineRenderer() { gpu_.wait_idle(); }

std::uint64_t BaselineRenderer::record(VkCommandBuffer cmd, std::span<const RenderView> views, VkImageView color, VkImageView depth,
                                       VkExtent2D extent) {
    begin_rendering(cmd, color, depth, extent);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_.get());
    const VkDeviceSize zero = 0;
    const VkBuffer buffer = vertices_.get();
    vkCmdBindVertexBuffers(cmd, 0, 1, &buffer, &zero);
    vkCmdSetCullMode(cmd, VK_CULL_MODE_BACK_BIT);
    std::uint64_t drawn = 0;
    for (const RenderView& view : views) {
        const VkViewport vp{static_cast<float>(view.viewport.x),
                            static_cast<float>(view.viewport.y),
                            static_cast<float>(view.viewport.width),
                            static_cast<float>(view.viewport.height),
                            0.0f,
                            1.0f};
        const VkRect2D scissor{{std::max(view.viewport.x, 0), std::max(view.viewport.y, 0)}, {view.viewport.width, view.viewport.height}};
        vkCmdSetViewport(cmd, 0, 1, &vp);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        vkCmdSetFrontFace(cmd, view.flip_x ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
        const mat4 vp_matrix = vulkan_clip_from_view(view) * view.view;
        vkCmdPushConstants(cmd, layout_.get(), VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof vp_matrix, &vp_matrix);
        if (vertex_count_ > 0) vkCmdDraw(cmd, vertex_count_, 1, 0, 0);
        drawn += vertex_count_ / 3;
    }
    vkCmdEndRendering(cmd);
    return drawn;
}

}  // namespace cave
