#pragma once
// The forward renderer: uploads assets on first use, and records one frame's draws for a
// list of views into colour + depth attachments (dynamic rendering). Targets (offscreen
// images, a window's swapchain) own the attachments and the frame pacing; the renderer
// owns what is per frame slot (instance and light buffers) and retires it when a target
// says the slot's frame has finished on the GPU.
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <span>
#include <unordered_map>
#include <vector>

#include "cave/render/context.hpp"
#include "cave/render/draw_list.hpp"
#include "cave/render/gpu_resources.hpp"
#include "cave/render/pipeline.hpp"
#include "cave/render/render_view.hpp"
#include "cave/render/view_culling.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

// Geometry that lives in GPU buffers someone else writes (the PBD solver's compute
// shaders): drawn straight from those buffers, no CPU copy. Positions and normals are
// vec4 per vertex (std430-friendly; w is ignored); indices are uint32 triangles.
// The buffers need VK_BUFFER_USAGE_VERTEX_BUFFER_BIT (indices: INDEX_BUFFER_BIT). Writes
// made by compute work submitted earlier on the renderer's queue are visible to the frame
// (the renderer puts a compute-to-vertex-input barrier at the start of every frame).
struct ExternalMeshDesc {
    VkBuffer positions = VK_NULL_HANDLE;
    VkBuffer normals = VK_NULL_HANDLE;
    VkBuffer indices = VK_NULL_HANDLE;
    std::uint32_t vertex_count = 0;
    std::uint32_t index_count = 0;
    Aabb bounds;  // for automatic framing; keep it conservative
};

struct RendererOptions {
    // Per-pixel lighting is the reference and the default. Per-vertex lighting is the
    // cheap tier for CPU rasterisers (on lavapipe 15-20 % off the frame time) at a
    // visible cost: point lights on large polygons (a fire's glow on a floor) vanish.
    enum class Lighting { per_pixel, per_vertex };
    Lighting lighting = Lighting::per_pixel;
};

// "per_pixel" / "per_vertex"; nullopt otherwise.
std::optional<RendererOptions::Lighting> parse_lighting(std::string_view name);

struct FrameStats {
    std::uint64_t draw_calls = 0;
    std::uint64_t triangles = 0;  // all views
    std::uint32_t views = 0;
};

class Renderer {
public:
    static constexpr VkFormat depth_format = VK_FORMAT_D32_SFLOAT;

    Renderer(GpuContext& gpu, const AssetStore& assets, VkFormat color_format, std::uint32_t frame_slots, RendererOptions options = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Records the frame into `cmd`. The attachments must be in COLOR_ATTACHMENT_OPTIMAL /
    // DEPTH_ATTACHMENT_OPTIMAL; both are cleared (black, far) first, so pixels outside
    // every viewport stay black. `depth_image` (made with VK_IMAGE_USAGE_SAMPLED_BIT) lets soft
    // particles read the scene's depth; without it they are drawn hard. The depth ends in
    // DEPTH_ATTACHMENT_OPTIMAL either way.
    FrameStats record(VkCommandBuffer cmd, std::uint32_t slot, const DrawList& draws, std::span<const RenderView> views, VkImageView color,
                      VkImageView depth, VkExtent2D extent, VkImage depth_image = VK_NULL_HANDLE);

    // The GPU has finished the frame last recorded in `slot`: free what it used.
    void retire(std::uint32_t slot);

    // Registers external geometry for ExternalMeshRenderer components; returns its id.
    std::uint32_t add_external_mesh(const ExternalMeshDesc& desc);
    // Forgets it; what the renderer made for it is freed once no frame in flight uses it.
    void remove_external_mesh(std::uint32_t id);
    const ExternalMeshDesc* find_external_mesh(std::uint32_t id) const;

    std::uint32_t frame_slots() const { return static_cast<std::uint32_t>(slots_.size()); }
    VkFormat color_format() const { return color_format_; }
    bool per_vertex_lighting() const { return per_vertex_lighting_; }

private:
    struct Vertex {
        vec3 position;
        vec3 normal;
        vec2 uv;
        vec4 color;
    };
    struct SkinVertex {
        glm::u16vec4 joints;
        vec4 weights;
    };
    struct GpuPrimitive {
        GpuBuffer vertices;
        GpuBuffer skin;  // joints + weights, for skinned primitives
        GpuBuffer indices;
        std::uint32_t count = 0;  // indices, or vertices when not indexed
        bool indexed = false;
        BoundingSphere bounds;  // of the vertices uploaded, for per-view culling
    };
    struct External {
        ExternalMeshDesc desc;
        GpuBuffer constants;  // uv + colour per vertex (zeros and white)
    };
    struct Slot {
        GpuBuffer instances;
        GpuBuffer lights;
        VkDescriptorSet lights_set = VK_NULL_HANDLE;
        GpuBuffer joints;  // storage buffer: the frame's joint palettes
        GpuBuffer lines;
        GpuBuffer particles;
        GpuBuffer screen_vertices;
        GpuBuffer screen_indices;
        VkDescriptorSet joints_set = VK_NULL_HANDLE;
        std::vector<std::function<void()>> deletions;  // run at retire()
    };

    // The GPU copy of a mesh for drawing in `slot` (dynamic meshes have one per slot).
    const std::vector<GpuPrimitive>& gpu_mesh(MeshHandle mesh, std::uint32_t slot);
    std::vector<GpuPrimitive> upload_mesh(const Mesh& mesh);
    static void build_vertices(const MeshPrimitive& primitive, std::vector<Vertex>& vertices);
    void refresh_vertices(std::vector<GpuPrimitive>& gpu, const Mesh& mesh);
    VkDescriptorSet texture_set(TextureHandle texture);
    VkDescriptorSet depth_set(VkImageView depth);  // the scene's depth for soft particles, one per depth image
    VkDescriptorSet image_set(VkDescriptorSetLayout layout, VkSampler sampler, VkImageView view, VkImageLayout image_layout);
    VkDescriptorSet allocate_set(VkDescriptorSetLayout layout);
    const Material& material_or_default(MaterialHandle handle) const;
    void create_pipelines();
    UniquePipeline build_pipeline(const PipelineDesc& desc);
    // Makes `buffer` hold at least `bytes` (this slot's last frame has retired) and fills it.
    void upload_per_frame(GpuBuffer& buffer, const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage);
    void write_joints(Slot& slot, const DrawList& draws);

    GpuContext& gpu_;
    const AssetStore& assets_;
    VkFormat color_format_;
    bool per_vertex_lighting_ = false;
    std::vector<Slot> slots_;
    std::unordered_map<std::uint32_t, std::vector<GpuPrimitive>> meshes_;
    struct DynamicCopy {
        std::vector<GpuPrimitive> primitives;
        std::uint64_t version = ~0ull;
    };
    std::unordered_map<std::uint32_t, std::vector<DynamicCopy>> dynamic_meshes_;  // per slot
    std::vector<Vertex> vertex_scratch_;
    // This frame's instance list: the draw list's, then each view's visible instances of
    // the batches culling thinned out; and per (view, batch) the range a draw uses.
    struct InstanceRange {
        std::uint32_t first = 0;
        std::uint32_t count = 0;
    };
    void cull_instances(const DrawList& draws, std::span<const RenderView> views, std::uint32_t slot_index);
    std::vector<InstanceData> frame_instances_;
    std::vector<InstanceRange> view_ranges_;  // [view * batches + batch]
    std::vector<ParticleInstance> sorted_particles_;  // this frame's alpha sprites, back to front
    std::vector<std::uint64_t> particle_keys_;
    std::unordered_map<std::uint32_t, GpuImage> textures_;
    std::unordered_map<std::uint32_t, VkDescriptorSet> texture_sets_;
    GpuImage white_texture_;
    UniqueSampler sampler_, depth_sampler_;
    std::unordered_map<VkImageView, VkDescriptorSet> depth_sets_;
    VkDescriptorSet no_depth_set_ = VK_NULL_HANDLE;  // bound when no depth is read (a white texel)
    UniqueDescriptorSetLayout depth_layout_;
    UniqueDescriptorSetLayout lights_layout_;
    UniqueDescriptorSetLayout texture_layout_;
    UniqueDescriptorSetLayout joints_layout_;
    std::vector<UniqueDescriptorPool> pools_;
    UniquePipelineLayout pipeline_layout_;
    // The forward shaders' permutations, one pipeline per combination in use, built on
    // first use (specialisation constants: a CPU rasteriser runs every branch it cannot
    // rule out at compile time, so what a material or the light setup does not need must
    // not be in its shader).
    enum class VertexKind : std::uint8_t { mesh, skinned, external };
    struct ForwardVariant {
        VertexKind kind = VertexKind::mesh;
        bool blended = false;
        bool textured = false;
        bool alpha_mask = false;
        bool double_sided = false;
        bool emissive = false;  // emission not black
        bool metallic = false;  // metallic > 0
        std::uint8_t directional_lights = 0;
        std::uint8_t point_lights = 0;
        std::uint8_t smoke_volumes = 0;  // boxes of smoke the view rays pass through (lighting.glsl)
        bool on_top = false;  // no depth test (Material::on_top)
        std::uint64_t key() const;
    };
    struct VertexInput {
        std::vector<VkVertexInputBindingDescription> bindings;
        std::vector<VkVertexInputAttributeDescription> attributes;
    };
    VkPipeline forward_pipeline(const ForwardVariant& variant);
    ForwardVariant forward_variant(VertexKind kind, bool blended, const Material& material, bool alpha_mask) const;
    std::uint8_t frame_directional_lights_ = 0, frame_point_lights_ = 0, frame_smoke_volumes_ = 0;  // this frame's light setup
    // record()'s parts, in order.
    void upload_frame(std::uint32_t slot, const DrawList& draws, std::span<const RenderView> views);
    static bool begin_view(VkCommandBuffer cmd, const RenderView& view, VkExtent2D extent);
    void draw_batch(VkCommandBuffer cmd, std::uint32_t slot, const DrawBatch& batch, InstanceRange range, const mat4& view_projection, vec3 eye,
                    VkPipeline& bound, FrameStats& stats);
    void draw_lines(VkCommandBuffer cmd, const Slot& slot, const DrawList& draws, const mat4& view_projection, FrameStats& stats);
    void draw_particles(VkCommandBuffer cmd, const Slot& slot, const DrawList& draws, const RenderView& view, const mat4& view_projection,
                        vec4 depth_terms, FrameStats& stats);
    void draw_screen(VkCommandBuffer cmd, const Slot& slot, const ScreenLayer& screen, VkExtent2D extent, FrameStats& stats);
    VertexInput forward_inputs_[3];  // [VertexKind]
    std::unordered_map<std::uint64_t, UniquePipeline> forward_pipelines_;  // by ForwardVariant::key
    std::unordered_map<std::uint32_t, std::unique_ptr<External>> externals_;
    std::uint32_t next_external_ = 0;
    UniquePipeline lines_pipeline_;
    UniquePipeline overlay_lines_pipeline_;
    UniquePipeline particle_pipelines_[2];  // [ParticleBlend]
    UniquePipeline screen_pipeline_;
};

}  // namespace cave
