#pragma once
// The CPU side of a frame: every visible mesh primitive as an instance, grouped into
// batches of identical (primitive, material) so each batch is one instanced draw.
// Pure data, no Vulkan: built and tested without a GPU. Storage is reused frame to frame.
#include <cstdint>
#include <span>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/assets.hpp"

namespace cave {

struct InstanceData {  // matches forward_interface.glsl's per-instance attributes
    mat4 model;
    vec4 color;
    glm::uvec4 extra{0u};  // x: first joint matrix of a skinned instance
};
static_assert(sizeof(InstanceData) == 96);

struct LineVertex {  // matches lines.vert
    vec3 position;
    vec4 color;
};
struct ParticleInstance {  // matches particles.vert
    vec4 position_size;  // xyz, w: size
    vec4 color;
    vec4 sprite{-1.0f, 1.0f, 1.0f, 0.0f};  // the flip-book's frame (< 0: none), columns, rows; the soft distance, m
};

struct DrawBatch {
    MeshHandle mesh;
    std::uint32_t primitive = 0;
    MaterialHandle material;  // resolved: override, else the primitive's, else invalid (default)
    std::uint32_t first_instance = 0;
    std::uint32_t instance_count = 0;
    bool blended = false;  // drawn after opaque batches, without depth writes
    bool skinned = false;  // vertices skinned with the joint palette
    bool external = false;  // mesh.index is an ExternalMeshRenderer id, not an asset
};

// Draws geometry registered with Renderer::add_external_mesh (GPU-written buffers).
struct ExternalMeshRenderer {
    std::uint32_t mesh_id = 0;
    MaterialHandle material;
    Aabb bounds;  // local bounds, for framing (the renderer does not read the buffers back)
};

struct LightData {
    std::vector<vec4> directional_direction;  // towards the light, xyz
    std::vector<vec3> directional_color;  // colour * intensity
    std::vector<vec4> point_position;  // xyz, w: range
    std::vector<vec3> point_color;
};

// A smoke box as the forward shader reads it (lighting.glsl): min and extinction, max and brightness.
struct SmokeBox {
    vec4 min_extinction;
    vec4 max_brightness;
};
inline constexpr std::size_t max_smoke_volumes = 8;

// The screen layer: 2D triangles in the output image's pixels (from its top-left corner),
// drawn over every view after the scene, without depth -- a HUD, a menu (engine/ui turns
// Dear ImGui's draw data into this). Colours are 8-bit sRGB, as ImGui writes them.
struct ScreenVertex {  // matches screen.vert
    vec2 position;
    vec2 uv;
    std::uint32_t color;  // RGBA, R in the low byte
};
static_assert(sizeof(ScreenVertex) == 20);
struct ScreenDraw {
    glm::ivec4 clip{0, 0, 0, 0};  // x0, y0, x1, y1 in pixels (clipped again to the image)
    TextureHandle texture;  // sampled, multiplied by the vertex colour; invalid: white
    std::uint32_t first_index = 0;
    std::uint32_t index_count = 0;
    std::int32_t vertex_offset = 0;
};
struct ScreenLayer {
    std::vector<ScreenVertex> vertices;
    std::vector<std::uint32_t> indices;
    std::vector<ScreenDraw> draws;  // in order, each over what came before

    bool empty() const { return draws.empty(); }
    void clear() {
        vertices.clear();
        indices.clear();
        draws.clear();
    }
};

struct DrawList {
    std::vector<InstanceData> instances;
    std::vector<DrawBatch> batches;
    std::vector<mat4> joint_matrices;  // palettes of all skinned instances, back to back
    std::vector<LineVertex> lines;  // pairs, depth tested
    std::vector<LineVertex> overlay_lines;  // pairs, drawn on top
    std::vector<ParticleInstance> particles[2];  // [ParticleBlend], in emission order (the renderer sorts alpha ones)
    TextureHandle particle_flipbook[2];  // [ParticleBlend]: the atlas those particles with a frame sample
    LightData lights;
    std::vector<SmokeBox> smoke;  // at most max_smoke_volumes, none empty or clear
    ScreenLayer screen;  // over all views; not part of a render cluster's frame packets
    std::uint64_t triangles = 0;  // per view, instances included
    Aabb bounds;  // world bounds of everything drawn

    void clear();
};

// Alpha-blended sprites must be drawn back to front: writes `particles` into `sorted`,
// farthest from `eye` first (ties keep emission order). Distance to the eye, not depth
// along one view's axis: the same order serves every view that shares the eye -- all the
// walls of a CAVE. Additive particles need no order (their blending commutes). `keys`
// is scratch (kept by the caller: no allocation once grown).
void sort_back_to_front(std::span<const ParticleInstance> particles, vec3 eye, std::vector<ParticleInstance>& sorted,
                        std::vector<std::uint64_t>& keys);

// Gathers MeshRenderer (skinned with SkinnedMesh), MeshInstances, DebugLines and
// ParticleSystem entities (with their world transforms: call
// update_world_transforms first) and Light entities.
void build_draw_list(World& world, const AssetStore& assets, DrawList& out);

}  // namespace cave
