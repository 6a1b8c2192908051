// Geometry that changes every frame: CPU-edited dynamic meshes (one GPU copy per frame in
// flight) and buffers written by a compute shader and drawn with no CPU copy.
#include <gtest/gtest.h>

#include <array>

#include "cave/render/context.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/primitives.hpp"
#include "cave/scene/transform.hpp"
#include "cave/shaders/wave_grid.comp.h"
#include "test_paths.hpp"

namespace cave {

namespace {

RenderView front_view(std::uint32_t w, std::uint32_t h, vec3 eye = vec3(0, 2.0f, 3.5f)) {
    RenderView v;
    v.eye_position = eye;
    v.view = glm::lookAtRH(eye, vec3(0), vec3(0, 1, 0));
    v.projection = glm::perspectiveRH_ZO(glm::radians(50.0f), static_cast<float>(w) / static_cast<float>(h), 0.1f, 20.0f);
    v.viewport = {0, 0, w, h};
    return v;
}

class GpuGeometry : public ::testing::Test {
protected:
    GpuContext gpu_{GpuOptions{"", true, {}, false}};
    World world_;
    AssetStore assets_;
    void TearDown() override { EXPECT_EQ(gpu_.validation_errors(), 0u) << gpu_.last_validation_error(); }
};

}  // namespace

// Frame k moves the dynamic quad to x = k * 0.3 while earlier frames are still in flight:
// every image must show its own frame's geometry, identical to rendering it alone.
TEST_F(GpuGeometry, DynamicMeshEditsReachOnlyTheirOwnFrame) {
    Mesh quad;
    quad.dynamic = true;
    quad.primitives.push_back(make_plane(0.8f, 0.8f));
    compute_bounds(quad);
    const std::vector<vec3> rest = quad.primitives[0].positions;
    const MeshHandle handle = assets_.add(std::move(quad));
    const Entity e = world_.create();
    world_.add<Transform>(e);
    world_.add<MeshRenderer>(e, MeshRenderer{handle, {}, true});
    update_world_transforms(world_);
    auto move_to = [&](float x) {
        Mesh& m = assets_.edit(handle);
        for (std::size_t i = 0; i < rest.size(); ++i) m.primitives[0].positions[i] = rest[i] + vec3(x, 0, 0);
    };

    Renderer renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 2);
    OffscreenTarget target(gpu_, renderer, 96, 64);
    const RenderView view = front_view(96, 64);
    std::vector<ImageRgba8> pipelined;
    target.set_sink([&](std::uint64_t, const ImageRgba8& image) { pipelined.push_back(image); });
    DrawList draws;
    for (int k = 0; k < 4; ++k) {
        move_to(static_cast<float>(k) * 0.3f - 0.45f);
        build_draw_list(world_, assets_, draws);
        target.submit(draws, std::span<const RenderView>(&view, 1));
    }
    target.finish();
    ASSERT_EQ(pipelined.size(), 4u);

    Renderer fresh_renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 1);
    OffscreenTarget single(gpu_, fresh_renderer, 96, 64);
    for (int k = 0; k < 4; ++k) {
        move_to(static_cast<float>(k) * 0.3f - 0.45f);
        build_draw_list(world_, assets_, draws);
        const ImageRgba8 alone = single.render(draws, std::span<const RenderView>(&view, 1));
        EXPECT_EQ(compare_images(pipelined[static_cast<std::size_t>(k)], alone, 0).fraction_within, 1.0) << "frame " << k;
    }
    EXPECT_LT(compare_images(pipelined[0], pipelined[3], 0).fraction_within, 0.99);  // the quad moved
    EXPECT_THROW(assets_.edit(assets_.add(Mesh{})), std::logic_error);  // static meshes are not editable
}

// A compute shader writes a waving grid into buffers the renderer draws directly.
TEST_F(GpuGeometry, DrawsStraightFromComputeWrittenBuffers) {
    const std::uint32_t n = 48;
    const std::uint32_t vertices = n * n;
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT;
    GpuBuffer positions(gpu_, vertices * sizeof(vec4), usage, false);
    GpuBuffer normals(gpu_, vertices * sizeof(vec4), usage, false);
    std::vector<std::uint32_t> indices;
    for (std::uint32_t z = 0; z + 1 < n; ++z)
        for (std::uint32_t x = 0; x + 1 < n; ++x) {
            const std::uint32_t a = z * n + x, b = a + 1, c = a + n, d = c + 1;
            for (std::uint32_t i : {a, c, b, b, c, d}) indices.push_back(i);  // counter-clockwise seen from +y
        }
    GpuBuffer index_buffer(gpu_, indices.size() * sizeof(std::uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT, true);
    index_buffer.write(indices.data(), indices.size() * sizeof(std::uint32_t));

    // The compute pipeline: two storage buffers and a 16-byte push constant.
    const VkDevice device = gpu_.device();
    std::array<VkDescriptorSetLayoutBinding, 2> bindings{{{0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr},
                                                          {1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr}}};
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = 2;
    set_info.pBindings = bindings.data();
    VkDescriptorSetLayout set_layout_handle = VK_NULL_HANDLE;
    vk_check(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout_handle), "set layout");
    const UniqueDescriptorSetLayout set_layout(device, set_layout_handle);
    struct Push {
        std::uint32_t n;
        float size, time, amplitude;
    };
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Push)};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout_handle;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &range;
    VkPipelineLayout layout_handle = VK_NULL_HANDLE;
    vk_check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout_handle), "pipeline layout");
    const UniquePipelineLayout layout(device, layout_handle);
    VkShaderModuleCreateInfo module_info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    module_info.codeSize = sizeof(spirv_wave_grid_comp);
    module_info.pCode = spirv_wave_grid_comp;
    VkShaderModule module_handle = VK_NULL_HANDLE;
    vk_check(vkCreateShaderModule(device, &module_info, nullptr, &module_handle), "shader");
    const UniqueShaderModule module(device, module_handle);
    VkComputePipelineCreateInfo pipeline_info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    pipeline_info.stage = {
        VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module_handle, "main", nullptr};
    pipeline_info.layout = layout_handle;
    VkPipeline pipeline_handle = VK_NULL_HANDLE;
    vk_check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &pipeline_info, nullptr, &pipeline_handle), "compute pipeline");
    const UniquePipeline pipeline(device, pipeline_handle);
    VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = 1;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &pool_size;
    VkDescriptorPool pool_handle = VK_NULL_HANDLE;
    vk_check(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool_handle), "descriptor pool");
    const UniqueDescriptorPool pool(device, pool_handle);
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool_handle;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &set_layout_handle;
    VkDescriptorSet set = VK_NULL_HANDLE;
    vk_check(vkAllocateDescriptorSets(device, &alloc, &set), "descriptor set");
    const VkDescriptorBufferInfo infos[2] = {{positions.get(), 0, VK_WHOLE_SIZE}, {normals.get(), 0, VK_WHOLE_SIZE}};
    VkWriteDescriptorSet writes[2]{};
    for (std::uint32_t i = 0; i < 2; ++i) {
        writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[i].dstSet = set;
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(device, 2, writes, 0, nullptr);
    auto simulate = [&](float time) {
        gpu_.submit_and_wait([&](VkCommandBuffer cmd) {
            vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_handle);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_handle, 0, 1, &set, 0, nullptr);
            const Push push{n, 2.0f, time, 0.15f};
            vkCmdPushConstants(cmd, layout_handle, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
            vkCmdDispatch(cmd, (vertices + 63) / 64, 1, 1);
        });
    };

    Renderer renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 2);
    ExternalMeshDesc desc;
    desc.positions = positions.get();
    desc.normals = normals.get();
    desc.indices = index_buffer.get();
    desc.vertex_count = vertices;
    desc.index_count = static_cast<std::uint32_t>(indices.size());
    desc.bounds.add(vec3(-1, -0.2f, -1));
    desc.bounds.add(vec3(1, 0.2f, 1));
    const std::uint32_t id = renderer.add_external_mesh(desc);
    const Entity cloth = world_.create();
    world_.add<Transform>(cloth);
    Material blue;
    blue.base_color_factor = vec4(0.2f, 0.5f, 0.9f, 1.0f);
    blue.metallic = 0.0f;
    blue.roughness = 0.4f;
    world_.add<ExternalMeshRenderer>(cloth, ExternalMeshRenderer{id, assets_.add(blue), desc.bounds});
    update_world_transforms(world_);
    DrawList draws;
    build_draw_list(world_, assets_, draws);
    ASSERT_EQ(draws.batches.size(), 1u);
    EXPECT_TRUE(draws.batches[0].external);

    OffscreenTarget target(gpu_, renderer, 256, 192);
    const RenderView view = front_view(256, 192, vec3(0, 1.6f, 2.4f));
    simulate(0.0f);
    const ImageRgba8 at0 = target.render(draws, std::span<const RenderView>(&view, 1));
    simulate(0.5f);
    const ImageRgba8 later = target.render(draws, std::span<const RenderView>(&view, 1));
    EXPECT_EQ(target.last_stats().triangles, indices.size() / 3);
    EXPECT_LT(compare_images(at0, later, 2).fraction_within, 0.97);  // the wave moved
    // Like the goldens: reviewed reference under tests/ (tools/update-goldens).
    const auto golden = std::filesystem::path(CAVE_SOURCE_DIR) / "tests/engine/render/golden/compute_wave_grid.png";
    if (const char* u = std::getenv("CAVE_UPDATE_GOLDENS"); u && std::string(u) == "1") {
        write_png(golden, at0);
    } else {
        const ImageDifference d = compare_images(at0, read_png(golden), 2);
        if (d.fraction_within < 0.995) write_png(std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "golden/compute_wave_grid.actual.png", at0);
        EXPECT_GE(d.fraction_within, 0.995) << "max difference " << d.max_channel_difference;
    }
    renderer.remove_external_mesh(id);
    build_draw_list(world_, assets_, draws);
    target.render(draws, std::span<const RenderView>(&view, 1));  // a removed mesh draws nothing, no error
    EXPECT_EQ(target.last_stats().draw_calls, 0u);
}

}  // namespace cave
