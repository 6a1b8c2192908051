#pragma once
// The benchmark's raw baseline: the same triangles as a draw list, pre-transformed into
// one world-space vertex buffer and drawn with one draw per view, a transform-only vertex
// shader and a constant-colour fragment shader: no materials, lights, instancing or
// per-draw state. `cave bench render` reports the renderer's frame time against it.
#include <vector>

#include "cave/render/draw_list.hpp"
#include "cave/render/gpu_resources.hpp"
#include "cave/render/render_view.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

class BaselineRenderer {
public:
    // Bakes every instance of `draws` (meshes from `assets`) into world-space triangles.
    BaselineRenderer(GpuContext& gpu, const AssetStore& assets, const DrawList& draws, VkFormat color_format);
    ~BaselineRenderer();
    BaselineRenderer(const BaselineRenderer&) = delete;
    BaselineRenderer& operator=(const BaselineRenderer&) = delete;

    // Same contract as Renderer::record.
    std::uint64_t record(VkCommandBuffer cmd, std::span<const RenderView> views, VkImageView color, VkImageView depth, VkExtent2D extent);
    std::uint64_t triangles() const { return vertex_count_ / 3; }

private:
    GpuContext& gpu_;
    GpuBuffer vertices_;
    std::uint32_t vertex_count_ = 0;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
};

}  // namespace cave
