#include "cave/render/renderer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

#include "cave/core/log.hpp"
#include "cave/render/pipeline.hpp"
#include "cave/shaders/forward.frag.h"
#include "cave/shaders/forward.vert.h"
#include "cave/shaders/forward_skinned.vert.h"
#include "cave/shaders/lines.frag.h"
#include "cave/shaders/lines.vert.h"
#include "cave/shaders/particles.frag.h"
#include "cave/shaders/particles.vert.h"
#include "cave/shaders/screen.frag.h"
#include "cave/shaders/screen.vert.h"

namespace cave {

namespace {

constexpr int max_directional = 4;
constexpr int max_point = 8;

struct LightsBlock {  // std140, matches lighting.glsl
    vec4 directional_direction[max_directional];
    vec4 directional_color[max_directional];
    vec4 point_position[max_point];
    vec4 point_color[max_point];
    SmokeBox smoke[max_smoke_volumes];
};

struct PushConstants {  // 128 bytes, matches forward_push.glsl
    mat4 view_projection;
    vec4 camera_position;
    vec4 base_color;
    vec4 emissive;
    vec4 material;  // 1 - metallic, roughness, (unused), alpha cutoff
};
static_assert(sizeof(PushConstants) == 128);

// A material's part of the push constants, clamped here once per draw, not per pixel.
void set_material(PushConstants& push, const Material& m, float alpha_cutoff) {
    push.base_color = m.base_color_factor;
    push.emissive = vec4(m.emissive, 0.0f);
    push.material = vec4(1.0f - std::clamp(m.metallic, 0.0f, 1.0f), std::clamp(m.roughness, 0.0f, 1.0f), 0.0f, alpha_cutoff);
}

// The hemisphere ambient: sky from above, ground from below (lighting.glsl reads its mean
// and slope as specialisation constants).
constexpr vec3 sky_ambient(0.22f, 0.24f, 0.28f);
constexpr vec3 ground_ambient(0.10f, 0.09f, 0.08f);

// The lights a frame's shaders loop over (their counts are specialisation constants).
// A scene without lights (most glTF samples) gets one directional key light.
struct LightCounts {
    int directional = 0;
    int point = 0;
    bool default_key_light = false;
};
LightCounts light_counts(const LightData& l) {
    LightCounts c;
    c.directional = std::min(static_cast<int>(l.directional_direction.size()), max_directional);
    c.point = std::min(static_cast<int>(l.point_position.size()), max_point);
    if (c.directional == 0 && c.point == 0) c = {1, 0, true};
    return c;
}

// The frame's lights as the shaders read them (the first `counts` of each kind).
LightsBlock lights_block(const LightData& l, const LightCounts& counts, std::span<const SmokeBox> smoke) {
    LightsBlock block{};
    for (std::size_t i = 0; i < smoke.size() && i < max_smoke_volumes; ++i) block.smoke[i] = smoke[i];
    if (counts.default_key_light) {  // from the upper left front
        block.directional_direction[0] = vec4(glm::normalize(vec3(-0.4f, 0.8f, 0.6f)), 0.0f);
        block.directional_color[0] = vec4(1.0f, 0.97f, 0.92f, 0.0f);
        return block;
    }
    for (int i = 0; i < counts.directional; ++i) {
        block.directional_direction[i] = l.directional_direction[static_cast<std::size_t>(i)];
        block.directional_color[i] = vec4(l.directional_color[static_cast<std::size_t>(i)], 0.0f);
    }
    for (int i = 0; i < counts.point; ++i) {
        block.point_position[i] = l.point_position[static_cast<std::size_t>(i)];
        block.point_color[i] = vec4(l.point_color[static_cast<std::size_t>(i)], 0.0f);
    }
    return block;
}

struct ParticlePush {  // matches particles.vert and particles.frag
    mat4 view_projection;
    vec4 right;
    vec4 up;
    vec4 depth;  // the projection's [2][2], [3][2]; 1 when the scene's depth is bound for soft particles
};
static_assert(sizeof(ParticlePush) <= sizeof(PushConstants));

// Normals for meshes that come without: area-weighted face normals summed per vertex.
std::vector<vec3> generate_normals(const MeshPrimitive& p) {
    std::vector<vec3> normals(p.positions.size(), vec3(0.0f));
    const std::size_t count = p.indices.empty() ? p.positions.size() : p.indices.size();
    auto index = [&](std::size_t i) { return p.indices.empty() ? i : std::size_t{p.indices[i]}; };
    for (std::size_t t = 0; t + 2 < count; t += 3) {
        const std::size_t a = index(t), b = index(t + 1), c = index(t + 2);
        const vec3 n = glm::cross(p.positions[b] - p.positions[a], p.positions[c] - p.positions[a]);
        normals[a] += n;
        normals[b] += n;
        normals[c] += n;
    }
    for (vec3& n : normals) n = glm::length(n) > 0.0f ? glm::normalize(n) : vec3(0, 0, 1);
    return normals;
}

}  // namespace

std::optional<RendererOptions::Lighting> parse_lighting(std::string_view name) {
    if (name == "per_pixel") return RendererOptions::Lighting::per_pixel;
    if (name == "per_vertex") return RendererOptions::Lighting::per_vertex;
    return std::nullopt;
}

Renderer::Renderer(GpuContext& gpu, const AssetStore& assets, VkFormat color_format, std::uint32_t frame_slots, RendererOptions options)
    : gpu_(gpu), assets_(assets), color_format_(color_format), slots_(std::max(frame_slots, 1u)) {
    per_vertex_lighting_ = options.lighting == RendererOptions::Lighting::per_vertex;
    const VkDevice device = gpu_.device();

    VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sampler.magFilter = VK_FILTER_LINEAR;
    sampler.minFilter = VK_FILTER_LINEAR;
    sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    sampler.maxLod = 0.0f;
    VkSampler s = VK_NULL_HANDLE;
    vk_check(vkCreateSampler(device, &sampler, nullptr, &s), "vkCreateSampler");
    sampler_ = UniqueSampler(device, s);
    // The scene's depth is read texel by texel (soft particles): no filtering.
    sampler.magFilter = sampler.minFilter = VK_FILTER_NEAREST;
    sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    vk_check(vkCreateSampler(device, &sampler, nullptr, &s), "vkCreateSampler");
    depth_sampler_ = UniqueSampler(device, s);

    auto make_layout = [&](VkDescriptorType type, VkShaderStageFlags stages) {
        VkDescriptorSetLayoutBinding binding{0, type, 1, stages, nullptr};
        VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
        info.bindingCount = 1;
        info.pBindings = &binding;
        VkDescriptorSetLayout layout = VK_NULL_HANDLE;
        vk_check(vkCreateDescriptorSetLayout(device, &info, nullptr, &layout), "vkCreateDescriptorSetLayout");
        return UniqueDescriptorSetLayout(device, layout);
    };
    lights_layout_ = make_layout(VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT);
    texture_layout_ = make_layout(VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT);
    joints_layout_ = make_layout(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT);
    depth_layout_ = make_layout(VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT);

    const std::uint8_t white[4] = {255, 255, 255, 255};
    white_texture_ = upload_texture(gpu_, 1, 1, white, true);
    no_depth_set_ = image_set(depth_layout_.get(), depth_sampler_.get(), white_texture_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);

    for (auto& slot : slots_) {
        slot.lights = GpuBuffer(gpu_, sizeof(LightsBlock), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, true);
        slot.instances = GpuBuffer(gpu_, sizeof(InstanceData) * 256, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
        slot.lights_set = allocate_set(lights_layout_.get());
        VkDescriptorBufferInfo buffer{slot.lights.get(), 0, sizeof(LightsBlock)};
        VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        write.dstSet = slot.lights_set;
        write.descriptorCount = 1;
        write.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
        write.pBufferInfo = &buffer;
        vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
        slot.joints_set = allocate_set(joints_layout_.get());
        const mat4 identity(1.0f);
        slot.joints = GpuBuffer(gpu_, sizeof(mat4) * 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
        slot.joints.write(&identity, sizeof identity);
        VkDescriptorBufferInfo joints{slot.joints.get(), 0, VK_WHOLE_SIZE};
        write.dstSet = slot.joints_set;
        write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        write.pBufferInfo = &joints;
        vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
    }
    create_pipelines();
}

Renderer::~Renderer() {
    gpu_.wait_idle();
    for (std::uint32_t i = 0; i < slots_.size(); ++i) retire(i);
}

VkDescriptorSet Renderer::allocate_set(VkDescriptorSetLayout layout) {
    for (int attempt = 0; attempt < 2; ++attempt) {
        if (!pools_.empty()) {
            VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
            alloc.descriptorPool = pools_.back().get();
            alloc.descriptorSetCount = 1;
            alloc.pSetLayouts = &layout;
            VkDescriptorSet set = VK_NULL_HANDLE;
            const VkResult r = vkAllocateDescriptorSets(gpu_.device(), &alloc, &set);
            if (r == VK_SUCCESS) return set;
            if (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL) vk_check(r, "vkAllocateDescriptorSets");
        }
        // A new pool when the last one is full.
        const std::array<VkDescriptorPoolSize, 3> sizes{
            {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 64}, {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 64}, {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 256}}};
        VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
        info.maxSets = 320;
        info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
        info.pPoolSizes = sizes.data();
        VkDescriptorPool pool = VK_NULL_HANDLE;
        vk_check(vkCreateDescriptorPool(gpu_.device(), &info, nullptr, &pool), "vkCreateDescriptorPool");
        pools_.emplace_back(gpu_.device(), pool);
    }
    throw RenderError("cannot allocate a descriptor set");
}

void Renderer::create_pipelines() {
    const VkDevice device = gpu_.device();
    const std::array<VkDescriptorSetLayout, 4> set_layouts{lights_layout_.get(), texture_layout_.get(), joints_layout_.get(), depth_layout_.get()};
    VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(PushConstants)};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = static_cast<std::uint32_t>(set_layouts.size());
    layout_info.pSetLayouts = set_layouts.data();
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    vk_check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout), "vkCreatePipelineLayout");
    pipeline_layout_ = UniquePipelineLayout(device, layout);

    // Forward: mesh vertices (binding 0), instances (1), and for skinned meshes joints and
    // weights (2, locations 10 and 11).
    const std::vector<VkVertexInputBindingDescription> bindings{
        {0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX},
        {1, sizeof(InstanceData), VK_VERTEX_INPUT_RATE_INSTANCE},
        {2, sizeof(SkinVertex), VK_VERTEX_INPUT_RATE_VERTEX},
    };
    const std::vector<VkVertexInputAttributeDescription> attributes{
        {0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
        {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
        {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)},
        {3, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(Vertex, color)},
        {4, 1, VK_FORMAT_R32G32B32A32_SFLOAT, 0},
        {5, 1, VK_FORMAT_R32G32B32A32_SFLOAT, 16},
        {6, 1, VK_FORMAT_R32G32B32A32_SFLOAT, 32},
        {7, 1, VK_FORMAT_R32G32B32A32_SFLOAT, 48},
        {8, 1, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(InstanceData, color)},
        {9, 1, VK_FORMAT_R32G32B32A32_UINT, offsetof(InstanceData, extra)},
        {10, 2, VK_FORMAT_R16G16B16A16_UINT, offsetof(SkinVertex, joints)},
        {11, 2, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(SkinVertex, weights)},
    };
    // Only skinned instances read location 9 (their first joint matrix).
    forward_inputs_[static_cast<int>(VertexKind::mesh)] = {{bindings.begin(), bindings.begin() + 2}, {attributes.begin(), attributes.begin() + 9}};
    forward_inputs_[static_cast<int>(VertexKind::skinned)] = {bindings, attributes};
    // External meshes: positions and normals as vec4 streams from someone else's buffers
    // (bindings 0 and 3), uv + colour constants (binding 4), instances as usual.
    VertexInput& external = forward_inputs_[static_cast<int>(VertexKind::external)];
    external.bindings = {{0, sizeof(vec4), VK_VERTEX_INPUT_RATE_VERTEX},
                         {1, sizeof(InstanceData), VK_VERTEX_INPUT_RATE_INSTANCE},
                         {3, sizeof(vec4), VK_VERTEX_INPUT_RATE_VERTEX},
                         {4, sizeof(vec2) + sizeof(vec4), VK_VERTEX_INPUT_RATE_VERTEX}};
    external.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                           {1, 3, VK_FORMAT_R32G32B32_SFLOAT, 0},
                           {2, 4, VK_FORMAT_R32G32_SFLOAT, 0},
                           {3, 4, VK_FORMAT_R32G32B32A32_SFLOAT, sizeof(vec2)}};
    external.attributes.insert(external.attributes.end(), attributes.begin() + 4, attributes.begin() + 9);

    PipelineDesc lines;
    lines.vert = spirv_lines_vert;
    lines.frag = spirv_lines_frag;
    lines.bindings = {{0, sizeof(LineVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    lines.attributes = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(LineVertex, position)},
                        {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(LineVertex, color)}};
    lines.topology = VK_PRIMITIVE_TOPOLOGY_LINE_LIST;
    lines.blend = PipelineDesc::Blend::alpha;
    lines_pipeline_ = build_pipeline(lines);
    lines.depth_test = false;
    lines.depth_write = false;
    overlay_lines_pipeline_ = build_pipeline(lines);

    PipelineDesc particles;
    particles.vert = spirv_particles_vert;
    particles.frag = spirv_particles_frag;
    particles.bindings = {{0, sizeof(ParticleInstance), VK_VERTEX_INPUT_RATE_INSTANCE}};
    particles.attributes = {{0, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(ParticleInstance, position_size)},
                            {1, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(ParticleInstance, color)},
                            {2, 0, VK_FORMAT_R32G32B32A32_SFLOAT, offsetof(ParticleInstance, sprite)}};
    particles.depth_write = false;
    particles.blend = PipelineDesc::Blend::alpha;
    particle_pipelines_[0] = build_pipeline(particles);
    particles.blend = PipelineDesc::Blend::additive;
    particle_pipelines_[1] = build_pipeline(particles);

    PipelineDesc screen;
    screen.vert = spirv_screen_vert;
    screen.frag = spirv_screen_frag;
    screen.bindings = {{0, sizeof(ScreenVertex), VK_VERTEX_INPUT_RATE_VERTEX}};
    screen.attributes = {{0, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(ScreenVertex, position)},
                         {1, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(ScreenVertex, uv)},
                         {2, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(ScreenVertex, color)}};
    screen.depth_test = false;
    screen.depth_write = false;
    screen.blend = PipelineDesc::Blend::alpha;
    screen_pipeline_ = build_pipeline(screen);
}

std::uint64_t Renderer::ForwardVariant::key() const {
    return (on_top ? std::uint64_t{1} << 32 : 0u) | static_cast<std::uint32_t>(kind) | (blended ? 1u << 2 : 0u) | (textured ? 1u << 3 : 0u) |
           (alpha_mask ? 1u << 4 : 0u) | (double_sided ? 1u << 5 : 0u) | (emissive ? 1u << 6 : 0u) | (metallic ? 1u << 7 : 0u) |
           (std::uint32_t{directional_lights} << 8) | (std::uint32_t{point_lights} << 16) | (std::uint32_t{smoke_volumes} << 24);
}

VkPipeline Renderer::forward_pipeline(const ForwardVariant& v) {
    const std::uint64_t key = v.key();
    auto it = forward_pipelines_.find(key);
    if (it != forward_pipelines_.end()) return it->second.get();
    PipelineDesc d;
    d.vert = v.kind == VertexKind::skinned ? std::span<const std::uint32_t>(spirv_forward_skinned_vert)
                                           : std::span<const std::uint32_t>(spirv_forward_vert);
    d.frag = spirv_forward_frag;
    const VertexInput& input = forward_inputs_[static_cast<int>(v.kind)];
    d.bindings = input.bindings;
    d.attributes = input.attributes;
    d.depth_write = !v.blended && !v.on_top;
    d.depth_test = !v.on_top;
    d.blend = v.blended ? PipelineDesc::Blend::alpha : PipelineDesc::Blend::none;
    // forward_push.glsl / lighting.glsl constant_ids 0-14.
    const vec3 ambient_mean = 0.5f * (sky_ambient + ground_ambient), ambient_slope = 0.5f * (sky_ambient - ground_ambient);
    auto bits = [](float f) { return std::bit_cast<std::uint32_t>(f); };
    d.specialization = {per_vertex_lighting_ ? 1u : 0u, v.textured ? 1u : 0u,  v.alpha_mask ? 1u : 0u, v.directional_lights,  v.point_lights,
                        v.double_sided ? 1u : 0u,       v.emissive ? 1u : 0u,  v.metallic ? 1u : 0u,   bits(ambient_mean.r),  bits(ambient_mean.g),
                        bits(ambient_mean.b),           bits(ambient_slope.r), bits(ambient_slope.g),  bits(ambient_slope.b), v.smoke_volumes};
    return forward_pipelines_.emplace(key, build_pipeline(d)).first->second.get();
}

UniquePipeline Renderer::build_pipeline(const PipelineDesc& d) {
    return build_graphics_pipeline(gpu_, d, pipeline_layout_.get(), color_format_, depth_format);
}

const std::vector<Renderer::GpuPrimitive>& Renderer::gpu_mesh(MeshHandle handle, std::uint32_t slot) {
    const Mesh& mesh = assets_.get(handle);
    if (mesh.dynamic) {
        auto& copies = dynamic_meshes_[handle.index];
        if (copies.empty()) copies.resize(slots_.size());
        DynamicCopy& copy = copies.at(slot);
        if (copy.primitives.empty()) {
            copy.primitives = upload_mesh(mesh);
            copy.version = mesh.version;
        } else if (copy.version != mesh.version) {
            // This slot's last frame has retired: its copy may be rewritten in place.
            refresh_vertices(copy.primitives, mesh);
            copy.version = mesh.version;
        }
        return copy.primitives;
    }
    auto it = meshes_.find(handle.index);
    if (it != meshes_.end()) return it->second;
    return meshes_.emplace(handle.index, upload_mesh(mesh)).first->second;
}

void Renderer::build_vertices(const MeshPrimitive& p, std::vector<Vertex>& vertices) {
    const std::vector<vec3> generated = p.normals.empty() ? generate_normals(p) : std::vector<vec3>{};
    const std::vector<vec3>& normals = p.normals.empty() ? generated : p.normals;
    vertices.resize(p.positions.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        vertices[i] = {p.positions[i], normals[i], p.uvs.empty() ? vec2(0.0f) : p.uvs[i], p.colors.empty() ? vec4(1.0f) : p.colors[i]};
    }
}

void Renderer::refresh_vertices(std::vector<GpuPrimitive>& gpu, const Mesh& mesh) {
    std::vector<Vertex>& vertices = vertex_scratch_;  // reused: no allocation per frame
    for (std::size_t i = 0; i < gpu.size() && i < mesh.primitives.size(); ++i) {
        if (!gpu[i].vertices) continue;
        build_vertices(mesh.primitives[i], vertices);
        const VkDeviceSize bytes = vertices.size() * sizeof(Vertex);
        if (bytes != gpu[i].vertices.size()) throw RenderError("dynamic mesh \"" + mesh.name + "\" changed its vertex count");
        gpu[i].vertices.write(vertices.data(), bytes);
        gpu[i].bounds = bounding_sphere(mesh.primitives[i].positions);
    }
}

std::vector<Renderer::GpuPrimitive> Renderer::upload_mesh(const Mesh& mesh) {
    std::vector<GpuPrimitive> out;
    for (const MeshPrimitive& p : mesh.primitives) {
        GpuPrimitive g;
        if (p.topology != Topology::triangles || p.positions.empty()) {
            out.push_back(std::move(g));
            continue;
        }
        std::vector<Vertex> vertices;
        build_vertices(p, vertices);
        g.vertices = GpuBuffer(gpu_, vertices.size() * sizeof(Vertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
        g.vertices.write(vertices.data(), vertices.size() * sizeof(Vertex));
        g.bounds = bounding_sphere(p.positions);
        if (p.joints.size() == p.positions.size() && p.weights.size() == p.positions.size()) {
            std::vector<SkinVertex> skin(p.positions.size());
            for (std::size_t i = 0; i < skin.size(); ++i) skin[i] = {p.joints[i], p.weights[i]};
            g.skin = GpuBuffer(gpu_, skin.size() * sizeof(SkinVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
            g.skin.write(skin.data(), skin.size() * sizeof(SkinVertex));
        }
        if (!p.indices.empty()) {
            g.indices = GpuBuffer(gpu_, p.indices.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true);
            g.indices.write(p.indices.data(), p.indices.size() * sizeof(std::uint32_t));
            g.indexed = true;
            g.count = static_cast<std::uint32_t>(p.indices.size());
        } else {
            g.count = static_cast<std::uint32_t>(p.positions.size());
        }
        out.push_back(std::move(g));
    }
    return out;
}

VkDescriptorSet Renderer::image_set(VkDescriptorSetLayout layout, VkSampler sampler, VkImageView view, VkImageLayout image_layout) {
    const VkDescriptorSet set = allocate_set(layout);
    VkDescriptorImageInfo image_info{sampler, view, image_layout};
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    write.pImageInfo = &image_info;
    vkUpdateDescriptorSets(gpu_.device(), 1, &write, 0, nullptr);
    return set;
}

VkDescriptorSet Renderer::texture_set(TextureHandle texture) {
    auto it = texture_sets_.find(texture.index);
    if (it != texture_sets_.end()) return it->second;
    VkImageView view = white_texture_.view();
    if (texture.valid()) {
        const Texture& t = assets_.get(texture);
        auto [image, inserted] = textures_.emplace(
            texture.index, upload_texture(gpu_, static_cast<std::uint32_t>(t.width), static_cast<std::uint32_t>(t.height), t.rgba, true));
        view = image->second.view();
    }
    const VkDescriptorSet set = image_set(texture_layout_.get(), sampler_.get(), view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    texture_sets_.emplace(texture.index, set);
    return set;
}

VkDescriptorSet Renderer::depth_set(VkImageView depth) {
    auto it = depth_sets_.find(depth);
    if (it != depth_sets_.end()) return it->second;
    const VkDescriptorSet set = image_set(depth_layout_.get(), depth_sampler_.get(), depth, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL);
    depth_sets_.emplace(depth, set);
    return set;
}

const Material& Renderer::material_or_default(MaterialHandle handle) const {
    static const Material plain = [] {
        Material m;  // what a primitive without a material looks like: matte white
        m.metallic = 0.0f;
        m.roughness = 0.6f;
        return m;
    }();
    return handle.valid() ? assets_.get(handle) : plain;
}

void Renderer::upload_per_frame(GpuBuffer& buffer, const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage) {
    if (bytes > buffer.size() || !buffer) {
        buffer = GpuBuffer(gpu_, std::max<VkDeviceSize>({bytes, buffer.size() * 2, 256}), usage, true);
    }
    if (data && bytes > 0) buffer.write(data, bytes);
}

void Renderer::write_joints(Slot& slot, const DrawList& draws) {
    if (draws.joint_matrices.empty()) return;
    const VkDeviceSize bytes = draws.joint_matrices.size() * sizeof(mat4);
    if (bytes > slot.joints.size()) {
        // This slot's previous frame has retired, so its buffer and set are free to change.
        slot.joints = GpuBuffer(gpu_, std::max(bytes, slot.joints.size() * 2), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
        VkDescriptorBufferInfo info{slot.joints.get(), 0, VK_WHOLE_SIZE};
        VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        write.dstSet = slot.joints_set;
        write.descriptorCount = 1;
        write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        write.pBufferInfo = &info;
        vkUpdateDescriptorSets(gpu_.device(), 1, &write, 0, nullptr);
    }
    slot.joints.write(draws.joint_matrices.data(), bytes);
}

void Renderer::cull_instances(const DrawList& draws, std::span<const RenderView> views, std::uint32_t slot_index) {
    frame_instances_.assign(draws.instances.begin(), draws.instances.end());
    view_ranges_.assign(views.size() * draws.batches.size(), {});
    for (std::size_t v = 0; v < views.size(); ++v) {
        const Frustum frustum = frustum_from_clip(vulkan_clip_from_view(views[v]) * views[v].view);
        for (std::size_t b = 0; b < draws.batches.size(); ++b) {
            const DrawBatch& batch = draws.batches[b];
            InstanceRange& range = view_ranges_[v * draws.batches.size() + b];
            range = {batch.first_instance, batch.instance_count};
            // Skinned vertices move with their joints and external ones are written on the
            // GPU: neither has bounds to trust here.
            if (batch.external || batch.skinned) continue;
            const std::vector<GpuPrimitive>& primitives = gpu_mesh(batch.mesh, slot_index);
            if (batch.primitive >= primitives.size() || !primitives[batch.primitive].bounds.valid()) continue;
            const BoundingSphere& local = primitives[batch.primitive].bounds;
            const auto first = static_cast<std::uint32_t>(frame_instances_.size());
            for (std::uint32_t i = 0; i < batch.instance_count; ++i) {
                const InstanceData& instance = draws.instances[batch.first_instance + i];
                if (!outside(frustum, transformed(local, instance.model))) frame_instances_.push_back(instance);
            }
            const auto visible = static_cast<std::uint32_t>(frame_instances_.size()) - first;
            if (visible == batch.instance_count) {
                frame_instances_.resize(first);  // all in view: draw the list's own copy
            } else {
                range = {first, visible};
            }
        }
    }
}

// This frame's per-frame buffers: the instances (culled per view), the lines, the
// particles (alpha ones back to front), the lights and the joints; and the GPU meshes and
// textures the batches use (uploads wait on the queue, so before recording).
void Renderer::upload_frame(std::uint32_t slot_index, const DrawList& draws, std::span<const RenderView> views) {
    Slot& slot = slots_.at(slot_index);
    cull_instances(draws, views, slot_index);
    upload_per_frame(slot.instances, frame_instances_.data(), frame_instances_.size() * sizeof(InstanceData), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    upload_per_frame(slot.lines, nullptr, (draws.lines.size() + draws.overlay_lines.size()) * sizeof(LineVertex), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (!draws.lines.empty()) slot.lines.write(draws.lines.data(), draws.lines.size() * sizeof(LineVertex));
    if (!draws.overlay_lines.empty()) {
        slot.lines.write(draws.overlay_lines.data(), draws.overlay_lines.size() * sizeof(LineVertex), draws.lines.size() * sizeof(LineVertex));
    }
    const std::size_t alpha_particles = draws.particles[0].size(), additive_particles = draws.particles[1].size();
    upload_per_frame(slot.particles, nullptr, (alpha_particles + additive_particles) * sizeof(ParticleInstance), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    if (alpha_particles) {
        // Back to front from the views' eye (their mean: a stereo pair's middle; the CAVE's
        // walls share one), so overlapping smoke and spray blend in the right order.
        vec3 eye(0.0f);
        for (const RenderView& v : views) eye += v.eye_position;  // what the lighting uses as the camera
        if (!views.empty()) eye /= static_cast<float>(views.size());
        sort_back_to_front(draws.particles[0], eye, sorted_particles_, particle_keys_);
        slot.particles.write(sorted_particles_.data(), alpha_particles * sizeof(ParticleInstance));
    }
    if (additive_particles) {
        slot.particles.write(draws.particles[1].data(), additive_particles * sizeof(ParticleInstance), alpha_particles * sizeof(ParticleInstance));
    }
    upload_per_frame(slot.screen_vertices, draws.screen.vertices.data(), draws.screen.vertices.size() * sizeof(ScreenVertex),
                     VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    upload_per_frame(slot.screen_indices, draws.screen.indices.data(), draws.screen.indices.size() * sizeof(std::uint32_t),
                     VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    for (const ScreenDraw& d : draws.screen.draws) texture_set(d.texture);  // uploaded before recording
    const LightCounts lights = light_counts(draws.lights);
    frame_directional_lights_ = static_cast<std::uint8_t>(lights.directional);
    frame_point_lights_ = static_cast<std::uint8_t>(lights.point);
    frame_smoke_volumes_ = static_cast<std::uint8_t>(std::min(draws.smoke.size(), max_smoke_volumes));
    const LightsBlock block = lights_block(draws.lights, lights, draws.smoke);
    slot.lights.write(&block, sizeof block);
    write_joints(slot, draws);
    for (const DrawBatch& b : draws.batches) {
        if (!b.external) gpu_mesh(b.mesh, slot_index);
        texture_set(b.material.valid() ? assets_.get(b.material).base_color_texture : TextureHandle{});
    }
}

// What a batch's forward pipeline needs to know.
Renderer::ForwardVariant Renderer::forward_variant(VertexKind kind, bool blended, const Material& m, bool alpha_mask) const {
    ForwardVariant v;
    v.kind = kind;
    v.blended = blended;
    v.textured = m.base_color_texture.valid();
    v.alpha_mask = alpha_mask;
    v.double_sided = m.double_sided;
    v.on_top = m.on_top;
    v.emissive = m.emissive != vec3(0.0f);
    v.metallic = m.metallic > 0.0f;
    v.directional_lights = frame_directional_lights_;
    v.point_lights = frame_point_lights_;
    v.smoke_volumes = m.on_top ? 0 : frame_smoke_volumes_;  // a label on top is read through the smoke
    return v;
}

FrameStats Renderer::record(VkCommandBuffer cmd, std::uint32_t slot_index, const DrawList& draws, std::span<const RenderView> views,
                            VkImageView color, VkImageView depth, VkExtent2D extent, VkImage depth_image) {
    Slot& slot = slots_.at(slot_index);
    FrameStats stats;
    stats.views = static_cast<std::uint32_t>(views.size());
    upload_frame(slot_index, draws, views);
    if (!externals_.empty()) {
        // Compute work submitted before this frame wrote vertex data we read directly.
        memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT | VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT,
                       VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_2_INDEX_READ_BIT);
    }

    // Soft particles read the scene's depth: after a view's meshes, its rendering pauses, the
    // depth turns read-only (still tested against, now also sampled), the particles are
    // drawn, and the depth is writable again for the next view.
    const auto soft = [](const std::vector<ParticleInstance>& ps) {
        return std::any_of(ps.begin(), ps.end(), [](const ParticleInstance& p) { return p.sprite.w > 0.0f; });
    };
    const bool read_depth = depth_image != VK_NULL_HANDLE && (soft(draws.particles[0]) || soft(draws.particles[1]));
    begin_rendering(cmd, color, depth, extent);
    const VkDeviceSize zero = 0;
    const VkBuffer instance_buffer = slot.instances.get();
    const auto bind_frame_state = [&] {
        vkCmdBindVertexBuffers(cmd, 1, 1, &instance_buffer, &zero);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_.get(), 0, 1, &slot.lights_set, 0, nullptr);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_.get(), 2, 1, &slot.joints_set, 0, nullptr);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_.get(), 3, 1, &no_depth_set_, 0, nullptr);
    };
    bind_frame_state();
    for (std::size_t view_index = 0; view_index < views.size(); ++view_index) {
        const RenderView& view = views[view_index];
        if (!begin_view(cmd, view, extent)) continue;
        const mat4 clip_from_view = vulkan_clip_from_view(view);
        const mat4 view_projection = clip_from_view * view.view;
        const InstanceRange* ranges = view_ranges_.data() + view_index * draws.batches.size();
        VkPipeline bound = VK_NULL_HANDLE;
        for (std::size_t b = 0; b < draws.batches.size(); ++b)
            if (ranges[b].count > 0) draw_batch(cmd, slot_index, draws.batches[b], ranges[b], view_projection, view.eye_position, bound, stats);
        draw_lines(cmd, slot, draws, view_projection, stats);
        const vec4 depth_terms(clip_from_view[2][2], clip_from_view[3][2], read_depth ? 1.0f : 0.0f, 0.0f);
        if (!read_depth) {
            draw_particles(cmd, slot, draws, view, view_projection, depth_terms, stats);
            continue;
        }
        vkCmdEndRendering(cmd);
        transition_image(cmd, depth_image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                         VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                         VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                         VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
        resume_rendering(cmd, color, depth, extent, true);
        const VkDescriptorSet scene_depth = depth_set(depth);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_.get(), 3, 1, &scene_depth, 0, nullptr);
        draw_particles(cmd, slot, draws, view, view_projection, depth_terms, stats);
        vkCmdEndRendering(cmd);
        transition_image(cmd, depth_image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_DEPTH_READ_ONLY_OPTIMAL,
                         VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                         VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
                         VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                         VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
        resume_rendering(cmd, color, depth, extent, false);
        bind_frame_state();
    }
    draw_screen(cmd, slot, draws.screen, extent, stats);
    vkCmdEndRendering(cmd);
    return stats;
}

// The screen layer over the whole image, after every view: each draw clipped to its
// rectangle, with its texture.
void Renderer::draw_screen(VkCommandBuffer cmd, const Slot& slot, const ScreenLayer& screen, VkExtent2D extent, FrameStats& stats) {
    if (screen.empty() || screen.indices.empty() || extent.width == 0 || extent.height == 0) return;
    const VkViewport viewport{0.0f, 0.0f, static_cast<float>(extent.width), static_cast<float>(extent.height), 0.0f, 1.0f};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, screen_pipeline_.get());
    const VkDeviceSize zero = 0;
    const VkBuffer vertices = slot.screen_vertices.get();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vertices, &zero);
    vkCmdBindIndexBuffer(cmd, slot.screen_indices.get(), 0, VK_INDEX_TYPE_UINT32);
    const vec4 scale_translate(2.0f / static_cast<float>(extent.width), 2.0f / static_cast<float>(extent.height), -1.0f, -1.0f);
    vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof scale_translate,
                       &scale_translate);
    const auto width = static_cast<std::int32_t>(extent.width), height = static_cast<std::int32_t>(extent.height);
    const auto index_total = static_cast<std::uint32_t>(screen.indices.size());
    for (const ScreenDraw& d : screen.draws) {
        const std::int32_t x0 = std::clamp(d.clip.x, 0, width), y0 = std::clamp(d.clip.y, 0, height);
        const std::int32_t x1 = std::clamp(d.clip.z, 0, width), y1 = std::clamp(d.clip.w, 0, height);
        if (x1 <= x0 || y1 <= y0 || d.index_count == 0 || d.first_index >= index_total) continue;
        const VkRect2D scissor{{x0, y0}, {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        const VkDescriptorSet texture = texture_set(d.texture);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_.get(), 1, 1, &texture, 0, nullptr);
        vkCmdDrawIndexed(cmd, std::min(d.index_count, index_total - d.first_index), 1, d.first_index, d.vertex_offset, 0);
        ++stats.draw_calls;
        stats.triangles += d.index_count / 3;
    }
}

// The view's viewport and scissor (clipped to the image: a rig may describe rectangles
// partly outside), a clear depth and the winding; false when it shows nothing.
bool Renderer::begin_view(VkCommandBuffer cmd, const RenderView& view, VkExtent2D extent) {
    const std::int32_t x0 = std::max(view.viewport.x, 0), y0 = std::max(view.viewport.y, 0);
    const std::int32_t x1 = std::min(view.viewport.x + static_cast<std::int32_t>(view.viewport.width), static_cast<std::int32_t>(extent.width));
    const std::int32_t y1 = std::min(view.viewport.y + static_cast<std::int32_t>(view.viewport.height), static_cast<std::int32_t>(extent.height));
    if (x1 <= x0 || y1 <= y0) return false;
    const VkViewport vp{static_cast<float>(view.viewport.x),
                        static_cast<float>(view.viewport.y),
                        static_cast<float>(view.viewport.width),
                        static_cast<float>(view.viewport.height),
                        0.0f,
                        1.0f};
    const VkRect2D scissor{{x0, y0}, {static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    // Views may overlap (packed stereo, insets): each starts from a clear depth.
    VkClearAttachment clear_depth{VK_IMAGE_ASPECT_DEPTH_BIT, 0, {}};
    clear_depth.clearValue.depthStencil = {1.0f, 0};
    const VkClearRect rect{scissor, 0, 1};
    vkCmdClearAttachments(cmd, 1, &clear_depth, 1, &rect);
    // Mirrored views reverse winding, so what faces the viewer is clockwise there.
    vkCmdSetFrontFace(cmd, view.flip_x ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
    return true;
}

// One batch's instances in `range` through its forward pipeline (bound only when it changes).
void Renderer::draw_batch(VkCommandBuffer cmd, std::uint32_t slot_index, const DrawBatch& b, InstanceRange range, const mat4& view_projection,
                          vec3 eye, VkPipeline& bound, FrameStats& stats) {
    const VkDeviceSize zero = 0;
    PushConstants push{};
    push.view_projection = view_projection;
    push.camera_position = vec4(eye, 1.0f);
    const Material& m = material_or_default(b.material);
    const auto use = [&](VkPipeline pipeline, float alpha_cutoff) {
        if (pipeline != bound) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
            bound = pipeline;
        }
        set_material(push, m, alpha_cutoff);
        vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof push, &push);
        vkCmdSetCullMode(cmd, m.double_sided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
        const VkDescriptorSet texture = texture_set(m.base_color_texture);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_.get(), 1, 1, &texture, 0, nullptr);
    };
    if (b.external) {
        auto it = externals_.find(b.mesh.index);
        if (it == externals_.end()) return;  // removed: nothing to draw
        const External& ext = *it->second;
        use(forward_pipeline(forward_variant(VertexKind::external, b.blended, m, false)), 0.0f);
        const VkBuffer streams[3] = {ext.desc.positions, ext.desc.normals, ext.constants.get()};
        vkCmdBindVertexBuffers(cmd, 0, 1, &streams[0], &zero);
        vkCmdBindVertexBuffers(cmd, 3, 1, &streams[1], &zero);
        vkCmdBindVertexBuffers(cmd, 4, 1, &streams[2], &zero);
        vkCmdBindIndexBuffer(cmd, ext.desc.indices, 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, ext.desc.index_count, range.count, 0, 0, range.first);
        ++stats.draw_calls;
        stats.triangles += std::uint64_t{ext.desc.index_count / 3} * range.count;
        return;
    }
    const GpuPrimitive& prim = gpu_mesh(b.mesh, slot_index)[b.primitive];
    if (prim.count == 0) return;
    const bool skinned = b.skinned && static_cast<bool>(prim.skin);
    const bool alpha_mask = m.alpha_mode == AlphaMode::mask && m.alpha_cutoff > 0.0f;
    use(forward_pipeline(forward_variant(skinned ? VertexKind::skinned : VertexKind::mesh, b.blended, m, alpha_mask)),
        alpha_mask ? m.alpha_cutoff : 0.0f);
    const VkBuffer vertex_buffer = prim.vertices.get();
    vkCmdBindVertexBuffers(cmd, 0, 1, &vertex_buffer, &zero);
    if (skinned) {
        const VkBuffer skin_buffer = prim.skin.get();
        vkCmdBindVertexBuffers(cmd, 2, 1, &skin_buffer, &zero);
    }
    if (prim.indexed) {
        vkCmdBindIndexBuffer(cmd, prim.indices.get(), 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, prim.count, range.count, 0, 0, range.first);
    } else {
        vkCmdDraw(cmd, prim.count, range.count, 0, range.first);
    }
    ++stats.draw_calls;
    stats.triangles += std::uint64_t{prim.count / 3} * range.count;
}

// A view's debug lines: depth tested, then on top.
void Renderer::draw_lines(VkCommandBuffer cmd, const Slot& slot, const DrawList& draws, const mat4& view_projection, FrameStats& stats) {
    const VkDeviceSize zero = 0;
    const auto line_count = static_cast<std::uint32_t>(draws.lines.size());
    const auto overlay_count = static_cast<std::uint32_t>(draws.overlay_lines.size());
    if (line_count + overlay_count > 0) {
        const VkBuffer lines = slot.lines.get();
        vkCmdBindVertexBuffers(cmd, 0, 1, &lines, &zero);
        vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
        vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(mat4), &view_projection);
        if (line_count) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, lines_pipeline_.get());
            vkCmdDraw(cmd, line_count, 1, 0, 0);
        }
        if (overlay_count) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, overlay_lines_pipeline_.get());
            vkCmdDraw(cmd, overlay_count, 1, line_count, 0);
        }
        stats.draw_calls += (line_count ? 1u : 0u) + (overlay_count ? 1u : 0u);
    }
}

// A view's particles: alpha ones (back to front), then additive ones, each with its blend's flip-book.
void Renderer::draw_particles(VkCommandBuffer cmd, const Slot& slot, const DrawList& draws, const RenderView& view, const mat4& view_projection,
                              vec4 depth_terms, FrameStats& stats) {
    const VkDeviceSize zero = 0;
    const auto alpha_count = static_cast<std::uint32_t>(draws.particles[0].size());
    const auto additive_count = static_cast<std::uint32_t>(draws.particles[1].size());
    if (alpha_count + additive_count == 0) return;
    // The view's right and up axes in world space: rows of the view rotation.
    ParticlePush p{};
    p.view_projection = view_projection;
    p.right = vec4(view.view[0][0], view.view[1][0], view.view[2][0], 0.0f);
    p.up = vec4(view.view[0][1], view.view[1][1], view.view[2][1], 0.0f);
    p.depth = depth_terms;
    const VkBuffer particles = slot.particles.get();
    vkCmdBindVertexBuffers(cmd, 0, 1, &particles, &zero);
    vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
    vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof p, &p);
    const auto draw = [&](std::size_t blend, std::uint32_t count, std::uint32_t first) {
        if (!count) return;
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, particle_pipelines_[blend].get());
        const VkDescriptorSet flipbook = texture_set(draws.particle_flipbook[blend]);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_.get(), 1, 1, &flipbook, 0, nullptr);
        vkCmdDraw(cmd, 6, count, 0, first);
    };
    draw(0, alpha_count, 0);
    draw(1, additive_count, alpha_count);
    stats.draw_calls += (alpha_count ? 1u : 0u) + (additive_count ? 1u : 0u);
    stats.triangles += 2ull * (alpha_count + additive_count);
}

std::uint32_t Renderer::add_external_mesh(const ExternalMeshDesc& desc) {
    if (!desc.positions || !desc.normals || !desc.indices || desc.vertex_count == 0 || desc.index_count % 3 != 0) {
        throw RenderError("add_external_mesh: needs position, normal and index buffers, vertices, and whole triangles");
    }
    auto external = std::make_unique<External>();
    external->desc = desc;
    struct Constant {
        vec2 uv;
        vec4 color;
    };
    const std::vector<Constant> constants(desc.vertex_count, Constant{vec2(0.0f), vec4(1.0f)});
    external->constants = GpuBuffer(gpu_, constants.size() * sizeof(Constant), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, true);
    external->constants.write(constants.data(), constants.size() * sizeof(Constant));
    const std::uint32_t id = next_external_++;
    externals_.emplace(id, std::move(external));
    return id;
}

void Renderer::remove_external_mesh(std::uint32_t id) {
    auto it = externals_.find(id);
    if (it == externals_.end()) return;
    // Frames in flight may still read its constants: free them when every slot retires.
    auto shared = std::shared_ptr<External>(std::move(it->second));
    externals_.erase(it);
    for (auto& slot : slots_) slot.deletions.push_back([shared] {});
}

const ExternalMeshDesc* Renderer::find_external_mesh(std::uint32_t id) const {
    auto it = externals_.find(id);
    return it == externals_.end() ? nullptr : &it->second->desc;
}

void Renderer::retire(std::uint32_t slot_index) {
    Slot& slot = slots_.at(slot_index);
    for (auto& deletion : slot.deletions) deletion();
    slot.deletions.clear();
}

}  // namespace cave
