// The Vulkan compute PBD solver on lavapipe: against the CPU reference after 100 frames,
// drawn straight from its state buffer, and its errors.
#include <gtest/gtest.h>

#include <filesystem>

#include "cave/physics/cloth.hpp"
#include "cave/physics/voxel_body.hpp"
#include "cave/physics_gpu/vulkan_pbd.hpp"
#include "cave/render/image.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

constexpr std::uint32_t cloth_columns = 24, cloth_rows = 16;

// A flag in the wind with stretch and bending, pinned at its top row, over a sphere; a
// tetrahedral block dropped onto the floor beside a capsule, a box and a cylinder the flag
// drapes over: every constraint type, every collider, wind, compliance.
void test_scene(PbdSystem& s) {
    ClothSpec flag;
    flag.columns = cloth_columns;
    flag.rows = cloth_rows;
    flag.origin = vec3(-1.0f, 2.0f, 0.0f);
    flag.u = vec3(2.0f, 0, 0);
    flag.v = vec3(0, 0, 1.2f);
    flag.pin_first_row = true;
    add_cloth(s, flag);
    add_voxel_body(
        s, vec3(1.5f, 0.4f, -0.3f), 0.1f, glm::ivec3(4), [](vec3) { return true; }, 20.0f);
    s.colliders.push_back({Collider::Kind::plane, vec3(0, 0, 0), vec3(0, 1, 0)});
    s.colliders.push_back({Collider::Kind::sphere, vec3(0, 1.6f, 0.7f), vec3(0.0f), 0.3f});
    s.colliders.push_back({Collider::Kind::capsule, vec3(1.4f, 0.1f, -0.5f), vec3(2.2f, 0.1f, 0.3f), 0.08f});
    s.colliders.push_back({Collider::Kind::box, vec3(-0.9f, 0.0f, 0.2f), vec3(-0.3f, 1.3f, 0.8f)});
    s.colliders.push_back({Collider::Kind::cylinder, vec3(0.5f, 0.0f, 0.4f), vec3(0.5f, 1.4f, 0.4f), 0.2f});
    s.settings.wind = vec3(0.5f, 0, 3.0f);
    s.settings.wind_drag = 0.8f;
    s.settings.damping = 0.5f;
    s.stretch.compliance = 1e-6f;
    s.bending.compliance = 1e-3f;
    s.finalize();
}

std::vector<std::uint32_t> cloth_triangles() {
    std::vector<std::uint32_t> t;
    for (std::uint32_t j = 0; j + 1 < cloth_rows; ++j)
        for (std::uint32_t i = 0; i + 1 < cloth_columns; ++i) {
            const std::uint32_t a = j * cloth_columns + i, b = a + 1, c = a + cloth_columns + 1, d = a + cloth_columns;
            for (std::uint32_t v : {a, c, b, a, d, c}) t.push_back(v);  // counter-clockwise seen from +y: the front faces the sky at rest
        }
    return t;
}

class VulkanPbd : public ::testing::Test {
protected:
    GpuContext gpu_{GpuOptions{"", true, {}, false}};
    void TearDown() override { EXPECT_EQ(gpu_.validation_errors(), 0u) << gpu_.last_validation_error(); }
};

}  // namespace

TEST_F(VulkanPbd, MatchesTheCpuSolverWithin1e4OfTheObjectsSizeAfter100Frames) {
    PbdSystem cpu, gpu_system;
    test_scene(cpu);
    test_scene(gpu_system);
    VulkanPbdSolver solver(gpu_, gpu_system);
    for (int frame = 0; frame < 100; ++frame) {
        cpu.step(PbdSolver::serial);
        solver.step();
    }
    solver.download();
    const std::uint32_t cloth = cloth_columns * cloth_rows;
    const float sizes[2] = {glm::length(vec3(2.0f, 0, 1.2f)), glm::length(vec3(0.4f))};  // the flag's and the block's diagonals
    float worst[2] = {0, 0};
    for (std::size_t i = 0; i < cpu.particles.size(); ++i) {
        const int body = i < cloth ? 0 : 1;
        worst[body] = std::max(worst[body], glm::length(cpu.particles.position[i] - gpu_system.particles.position[i]) / sizes[body]);
    }
    EXPECT_LT(worst[0], 1e-4f) << "flag";
    EXPECT_LT(worst[1], 1e-4f) << "block";
    // It did move: the flag blew out, the block fell onto the floor.
    EXPECT_GT(gpu_system.particles.position[cloth - 1].z - 1.2f, -0.9f);
    float lowest = 10;
    for (std::size_t i = cloth; i < gpu_system.particles.size(); ++i) lowest = std::min(lowest, gpu_system.particles.position[i].y);
    EXPECT_LT(lowest, 0.05f);
    EXPECT_GT(lowest, -0.01f);
    EXPECT_GT(solver.dispatches_per_step(), 16u * 3u);
}

TEST_F(VulkanPbd, TheRendererDrawsTheClothStraightFromTheSolversBuffer) {
    PbdSystem s;
    test_scene(s);
    VulkanPbdSolver solver(gpu_, s);
    AssetStore assets;
    World world;
    Renderer renderer(gpu_, assets, VK_FORMAT_R8G8B8A8_SRGB, 2);
    const ExternalMeshDesc desc = solver.attach_mesh(cloth_triangles());
    EXPECT_EQ(desc.positions, solver.state_buffer());
    const std::uint32_t id = renderer.add_external_mesh(desc);
    const Entity flag = world.create();
    world.add<Transform>(flag);
    Material red;
    red.base_color_factor = vec4(0.9f, 0.15f, 0.1f, 1.0f);
    world.add<ExternalMeshRenderer>(flag, ExternalMeshRenderer{id, assets.add(red), desc.bounds});
    update_world_transforms(world);
    DrawList draws;
    build_draw_list(world, assets, draws);
    OffscreenTarget target(gpu_, renderer, 256, 192);
    RenderView view;
    view.eye_position = vec3(0, 3.6f, 4.0f);
    view.view = glm::lookAtRH(view.eye_position, vec3(0, 1.5f, 0.5f), vec3(0, 1, 0));
    view.projection = glm::perspectiveRH_ZO(glm::radians(50.0f), 256.0f / 192.0f, 0.1f, 20.0f);
    view.viewport = {0, 0, 256, 192};
    const auto red_pixels = [](const ImageRgba8& image) {  // the flag is the only thing drawn: lit pixels, reddish
        std::size_t n = 0;
        for (std::size_t i = 0; i < image.pixels.size(); i += 4)
            if (image.pixels[i] > 16 && image.pixels[i] > image.pixels[i + 1] + image.pixels[i + 2]) ++n;
        return n;
    };
    solver.step();
    const ImageRgba8 first = target.render(draws, std::span<const RenderView>(&view, 1));
    for (int frame = 0; frame < 60; ++frame) solver.step(false);  // queued behind each other, no waits
    const ImageRgba8 later = target.render(draws, std::span<const RenderView>(&view, 1));
    const auto dir = test::output_dir("vulkan_pbd");
    write_png(dir / "flag_frame1.png", first);
    write_png(dir / "flag_frame61.png", later);
    EXPECT_GT(red_pixels(first), 2000u);
    EXPECT_GT(red_pixels(later), 2000u);
    EXPECT_LT(compare_images(first, later, 2).fraction_within, 0.95);  // the flag moved on screen
    renderer.remove_external_mesh(id);
}

TEST_F(VulkanPbd, RefusesAnUnfinalisedSystemAndABadMesh) {
    PbdSystem raw;
    ClothSpec spec;
    add_cloth(raw, spec);
    EXPECT_THROW(VulkanPbdSolver(gpu_, raw), std::invalid_argument);
    raw.finalize();
    VulkanPbdSolver solver(gpu_, raw);
    EXPECT_THROW(solver.attach_mesh(std::vector<std::uint32_t>{0, 1}), std::invalid_argument);
    EXPECT_THROW(solver.attach_mesh(std::vector<std::uint32_t>{0, 1, 100}), std::invalid_argument);
    raw.particles.add(vec3(0.0f), 1.0f);
    EXPECT_THROW(solver.step(), std::invalid_argument);
}

}  // namespace cave
