// Golden images: fixed scenes rendered small on the Vulkan device (Mesa lavapipe in CI),
// with validation layers on, compared with PNGs reviewed into tests/engine/render/golden/
// (tolerance and updating: golden.hpp). Regenerate after looking: tools/update-goldens.
#include <gtest/gtest.h>

#include <cmath>

#include <cstdlib>

#include "cave/display/rig.hpp"
#include "cave/render/context.hpp"
#include "cave/render/offscreen.hpp"
#include "cave/render/scene_camera.hpp"
#include "cave/scene/animation.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/gltf_import.hpp"
#include "cave/scene/primitives.hpp"
#include "cave/scene/transform.hpp"
#include "golden.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

constexpr std::uint32_t width = 256, height = 192;

std::filesystem::path golden_path(const std::string& name) {
    return std::filesystem::path(CAVE_SOURCE_DIR) / "tests/engine/render/golden" / (name + ".png");
}

void expect_golden(const ImageRgba8& image, const std::string& name) { test::expect_golden(image, golden_path(name)); }

class Golden : public ::testing::Test {
protected:
    GpuContext gpu_{GpuOptions{"", true, {}, false}};
    World world_;
    AssetStore assets_;
    DrawList draws_;

    void TearDown() override { EXPECT_EQ(gpu_.validation_errors(), 0u) << "Vulkan validation: " << gpu_.last_validation_error(); }

    // Goldens use the reference lighting (per pixel) unless a test says otherwise.
    RendererOptions options_{RendererOptions::Lighting::per_pixel};

    ImageRgba8 render(std::span<const RenderView> views, std::uint32_t w = width, std::uint32_t h = height) {
        update_world_transforms(world_);
        build_draw_list(world_, assets_, draws_);
        Renderer renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 2, options_);
        OffscreenTarget target(gpu_, renderer, w, h);
        ImageRgba8 image = target.render(draws_, views);
        last_stats_ = target.last_stats();
        return image;
    }
    FrameStats last_stats_;  // of the last render()
    ImageRgba8 render_through_camera(const std::string& camera = "") {
        update_world_transforms(world_);
        build_draw_list(world_, assets_, draws_);
        const RenderView view = choose_view(world_, draws_, {0, 0, width, height}, camera);
        return render(std::span<const RenderView>(&view, 1));
    }
    Entity load_model(const std::string& name) {
        const auto model = load_gltf_cached(test::shared_data("gltf/" + name), assets_);
        const GltfInstance inst = instantiate_gltf(world_, *model);
        if (!model->animations.empty()) add_animator(world_, inst.roots[0], *model, inst, 0);
        return inst.roots.empty() ? null_entity : inst.roots[0];
    }
    MeshHandle mesh(MeshPrimitive primitive) {
        Mesh m;
        m.primitives.push_back(std::move(primitive));
        compute_bounds(m);
        return assets_.add(std::move(m));
    }
    MaterialHandle material(vec4 color, float roughness = 0.5f, AlphaMode alpha = AlphaMode::opaque, TextureHandle texture = {}) {
        Material m;
        m.base_color_factor = color;
        m.metallic = 0.0f;
        m.roughness = roughness;
        m.alpha_mode = alpha;
        m.base_color_texture = texture;
        return assets_.add(m);
    }
    Entity object(MeshHandle mesh, MaterialHandle material, vec3 position, quat rotation = quat(1, 0, 0, 0), vec3 scale = vec3(1)) {
        const Entity e = world_.create();
        world_.add<Transform>(e, position, rotation, scale);
        world_.add<MeshRenderer>(e, MeshRenderer{mesh, material, true});
        return e;
    }
    void sun(vec3 euler_deg, float intensity = 1.0f) {
        const Entity e = world_.create();
        world_.add<Transform>(e, vec3(0), quat(glm::radians(euler_deg)));
        world_.add<Light>(e, Light{Light::Type::directional, vec3(1.0f), intensity});
    }
    // A test room with a grid texture on floor and walls, so seams and perspective show.
    void grid_room() {
        Texture grid;
        grid.width = grid.height = 64;
        grid.rgba.resize(64 * 64 * 4);
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const bool line = x % 16 == 0 || y % 16 == 0;
                const auto v = static_cast<std::uint8_t>(line ? 40 : 220);
                std::uint8_t* p = &grid.rgba[static_cast<std::size_t>(y * 64 + x) * 4];
                p[0] = v;
                p[1] = v;
                p[2] = static_cast<std::uint8_t>(line ? 40 : 235);
                p[3] = 255;
            }
        const TextureHandle tex = assets_.add(std::move(grid));
        const MeshHandle floor = mesh(make_plane(5, 5));
        const MaterialHandle mat = material(vec4(1), 0.9f, AlphaMode::opaque, tex);
        object(floor, mat, {0, 0, 0});
        object(floor, mat, {0, 2.5f, -2.5f}, glm::angleAxis(glm::radians(90.0f), vec3(1, 0, 0)));  // front wall
        object(floor, mat, {-2.5f, 2.5f, 0}, glm::angleAxis(glm::radians(-90.0f), vec3(0, 0, 1)));  // left wall
        object(floor, mat, {2.5f, 2.5f, 0}, glm::angleAxis(glm::radians(90.0f), vec3(0, 0, 1)));  // right wall
        object(mesh(make_cube(0.6f)), material(vec4(0.9f, 0.2f, 0.1f, 1)), {0.5f, 0.3f, -1.0f}, glm::angleAxis(0.5f, vec3(0, 1, 0)));
        object(mesh(make_sphere(0.4f)), material(vec4(0.2f, 0.5f, 0.9f, 1), 0.2f), {-0.8f, 0.4f, -0.5f});
        sun({-50, 30, 0});
    }
    RenderView eye_view(vec3 eye, float yaw_deg, PixelRect viewport, float fov_deg = 90.0f) {
        RenderView v;
        v.eye_position = eye;
        const mat4 camera = glm::translate(mat4(1.0f), eye) * glm::mat4_cast(glm::angleAxis(glm::radians(yaw_deg), vec3(0, 1, 0)));
        v.view = glm::inverse(camera);
        v.projection =
            glm::perspectiveRH_ZO(glm::radians(fov_deg), static_cast<float>(viewport.width) / static_cast<float>(viewport.height), 0.05f, 50.0f);
        v.viewport = viewport;
        return v;
    }
};

}  // namespace

TEST_F(Golden, LitGltfBox) {
    load_model("Box.gltf");
    expect_golden(render_through_camera(), "gltf_box");
}

TEST_F(Golden, VertexColouredGltf) {
    load_model("BoxVertexColors.gltf");
    expect_golden(render_through_camera(), "gltf_box_vertex_colors");
}

TEST_F(Golden, GltfThroughItsOwnPerspectiveCamera) {
    load_model("Cameras.gltf");
    expect_golden(render_through_camera("node 1"), "gltf_cameras_perspective");
}

// Skinned on the GPU with the joint palette: at t = 1 s the upper half is turned 90 degrees.
TEST_F(Golden, SimpleSkinPosedAtOneSecond) {
    const Entity root = load_model("SimpleSkin.gltf");
    (void)root;
    RenderView v;
    v.eye_position = vec3(-0.25f, 1.0f, 4.0f);
    v.view = glm::lookAtRH(v.eye_position, vec3(-0.25f, 1.0f, 0.0f), vec3(0, 1, 0));
    v.projection = glm::perspectiveRH_ZO(glm::radians(45.0f), 4.0f / 3.0f, 0.1f, 10.0f);
    v.viewport = {0, 0, width, height};
    const ImageRgba8 bind_pose = render(std::span<const RenderView>(&v, 1));
    update_animators(world_, assets_, 1.0f);
    const ImageRgba8 posed = render(std::span<const RenderView>(&v, 1));
    EXPECT_TRUE(draws_.batches.at(0).skinned);
    EXPECT_EQ(draws_.joint_matrices.size(), 2u);
    EXPECT_LT(compare_images(bind_pose, posed, 2).fraction_within, 0.95);  // the pose changed the picture
    // The tip moved from straight up to the left: x = -1, y = 1.5 is now covered.
    const vec4 clip = vulkan_clip_from_view(v) * v.view * vec4(-0.9f, 1.5f, 0.0f, 1.0f);
    const auto px = static_cast<std::uint32_t>((clip.x / clip.w * 0.5f + 0.5f) * width);
    const auto py = static_cast<std::uint32_t>((clip.y / clip.w * 0.5f + 0.5f) * height);
    EXPECT_GT(posed.at(px, py)[0], 100);
    EXPECT_EQ(bind_pose.at(px, py)[0], 0);
    expect_golden(posed, "gltf_simple_skin_t1");
}

TEST_F(Golden, TexturedGridRoom) {
    grid_room();
    const RenderView v = eye_view({0, 1.2f, 1.8f}, 0.0f, {0, 0, width, height}, 70.0f);
    expect_golden(render(std::span<const RenderView>(&v, 1)), "grid_room");
}

// The cheap tier for CPU rasterisers: lighting per vertex. Close to the reference on
// the room's flat, directionally lit walls; its own golden keeps it from drifting.
TEST_F(Golden, PerVertexLightingTier) {
    grid_room();
    const RenderView v = eye_view({0, 1.2f, 1.8f}, 0.0f, {0, 0, width, height}, 70.0f);
    const ImageRgba8 reference = render(std::span<const RenderView>(&v, 1));
    options_.lighting = RendererOptions::Lighting::per_vertex;
    const ImageRgba8 cheap = render(std::span<const RenderView>(&v, 1));
    EXPECT_GE(compare_images(reference, cheap, 8).fraction_within, 0.9);
    expect_golden(cheap, "grid_room_per_vertex_lighting");
}

// Every material and light permutation the forward shaders are specialised for, in one
// frame: textured and plain, alpha-masked (a fence with square holes), double-sided (a
// leaf seen from below, lit on that side), two suns and two point lights (one with a
// range, one without). The renderer builds one pipeline per combination.
TEST_F(Golden, MaterialAndLightPermutations) {
    grid_room();
    Texture fence;
    fence.width = fence.height = 32;
    fence.rgba.resize(32 * 32 * 4);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const bool hole = x % 8 >= 3 && y % 8 >= 3;
            std::uint8_t* p = &fence.rgba[static_cast<std::size_t>(y * 32 + x) * 4];
            p[0] = 200, p[1] = 170, p[2] = 90, p[3] = hole ? 0 : 255;
        }
    const MaterialHandle fence_material = material(vec4(1), 0.7f, AlphaMode::mask, assets_.add(std::move(fence)));
    object(mesh(make_plane(1.4f, 0.9f)), fence_material, {0.9f, 0.7f, -0.2f}, glm::angleAxis(glm::radians(90.0f), vec3(1, 0, 0)));
    Material leaf;
    leaf.base_color_factor = vec4(0.3f, 0.8f, 0.3f, 1);
    leaf.roughness = 0.6f;
    leaf.double_sided = true;
    // Faces +y; tilted so the camera sees its underside, which the suns do not light.
    object(mesh(make_plane(0.8f, 0.8f)), assets_.add(leaf), {-0.6f, 1.6f, -0.6f}, glm::angleAxis(glm::radians(-30.0f), vec3(1, 0, 0)));
    sun({-20, -60, 0}, 0.4f);
    const Entity warm = world_.create();
    world_.add<Transform>(warm, vec3(-1.6f, 0.4f, -1.6f));
    world_.add<Light>(warm, Light{Light::Type::point, vec3(1.0f, 0.5f, 0.1f), 3.0f, 2.5f});
    const Entity cold = world_.create();
    world_.add<Transform>(cold, vec3(1.8f, 2.0f, -1.8f));
    world_.add<Light>(cold, Light{Light::Type::point, vec3(0.2f, 0.4f, 1.0f), 2.0f, 0.0f});
    const RenderView v = eye_view({0, 1.2f, 1.8f}, 0.0f, {0, 0, width, height}, 70.0f);
    expect_golden(render(std::span<const RenderView>(&v, 1)), "material_light_permutations");
}

// The pipelines follow the frame's light setup: a renderer that drew one setup draws the
// next exactly as a fresh renderer does.
TEST_F(Golden, ARendererFollowsTheLightSetupFromFrameToFrame) {
    grid_room();
    const RenderView v = eye_view({0, 1.2f, 1.8f}, 0.0f, {0, 0, width, height}, 70.0f);
    update_world_transforms(world_);
    build_draw_list(world_, assets_, draws_);
    Renderer renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 2, options_);
    OffscreenTarget target(gpu_, renderer, width, height);
    const ImageRgba8 one_sun = target.render(draws_, std::span<const RenderView>(&v, 1));
    const Entity lamp = world_.create();
    world_.add<Transform>(lamp, vec3(0.0f, 1.0f, -1.0f));
    world_.add<Light>(lamp, Light{Light::Type::point, vec3(1.0f, 0.6f, 0.2f), 4.0f, 3.0f});
    update_world_transforms(world_);
    build_draw_list(world_, assets_, draws_);
    const ImageRgba8 with_lamp = target.render(draws_, std::span<const RenderView>(&v, 1));
    EXPECT_LT(compare_images(one_sun, with_lamp, 8).fraction_within, 0.9) << "the lamp must show";
    EXPECT_EQ(compare_images(with_lamp, render(std::span<const RenderView>(&v, 1)), 0).fraction_within, 1.0);
    world_.destroy(lamp);
    build_draw_list(world_, assets_, draws_);
    EXPECT_EQ(compare_images(one_sun, target.render(draws_, std::span<const RenderView>(&v, 1)), 0).fraction_within, 1.0);
}

// The emissive and metallic permutations against the formula: a black dielectric that
// glows shows its emission (plus the 4 % specular), a metal with the light behind it only
// its ambient reflection of its colour.
TEST_F(Golden, EmissionAndMetalReachThePixel) {
    Material glowing;
    glowing.base_color_factor = vec4(0, 0, 0, 1);
    glowing.metallic = 0.0f;
    glowing.roughness = 1.0f;
    glowing.emissive = vec3(0.5f, 0.25f, 0.0f);
    object(mesh(make_cube(1.0f)), assets_.add(glowing), {-0.8f, 0, -2});
    Material metal;
    metal.base_color_factor = vec4(1, 1, 1, 1);
    metal.metallic = 1.0f;
    metal.roughness = 1.0f;
    object(mesh(make_cube(1.0f)), assets_.add(metal), {0.8f, 0, -2});
    sun({0, 180, 0});  // shining away from the camera: the faces seen get no direct light
    const RenderView v = eye_view({0, 0, 0}, 0.0f, {0, 0, width, height}, 60.0f);
    const ImageRgba8 image = render(std::span<const RenderView>(&v, 1));
    auto srgb = [](float linear) {
        return static_cast<int>(std::lround(255.0f * (linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f)));
    };
    // The glowing cube's front face: emission only (black albedo, no direct light).
    const auto glow = image.at(width / 2 - 52, height / 2);
    EXPECT_NEAR(glow[0], srgb(0.5f), 3);
    EXPECT_NEAR(glow[1], srgb(0.25f), 3);
    EXPECT_LE(glow[2], 3);
    // The metal's front face: no diffuse (metallic 1), the ambient at a horizontal normal
    // ((sky + ground) / 2) times albedo 1, and no specular from a light behind it.
    const auto shine = image.at(width / 2 + 52, height / 2);
    EXPECT_NEAR(shine[0], srgb(0.16f), 3);
    EXPECT_NEAR(shine[1], srgb(0.165f), 3);
    EXPECT_NEAR(shine[2], srgb(0.18f), 3);
}

TEST_F(Golden, TenThousandInstancedCubes) {
    const Entity field = world_.create();
    world_.add<Transform>(field);
    MeshInstances m;
    m.mesh = mesh(make_cube(0.8f));
    m.material = material(vec4(1));
    for (int z = 0; z < 100; ++z)
        for (int x = 0; x < 100; ++x) {
            const vec3 p(static_cast<float>(x - 50), 0.0f, static_cast<float>(-z));
            const vec4 c(static_cast<float>(x) / 99.0f, 0.4f, static_cast<float>(z) / 99.0f, 1.0f);
            m.instances.push_back({glm::translate(mat4(1.0f), p), c});
        }
    world_.add<MeshInstances>(field, std::move(m));
    sun({-60, 20, 0});
    const RenderView v = eye_view({0, 12, 10}, 0.0f, {0, 0, width, height}, 60.0f);
    RenderView tilted = v;
    tilted.view = glm::lookAtRH(vec3(0, 14, 12), vec3(0, 0, -40), vec3(0, 1, 0));
    const ImageRgba8 image = render(std::span<const RenderView>(&tilted, 1));
    EXPECT_EQ(draws_.batches.size(), 1u);
    EXPECT_EQ(draws_.instances.size(), 10000u);
    // The cubes beside the near rows are out of view and culled; the golden predates
    // culling, so matching it shows culling took nothing visible away.
    EXPECT_LT(last_stats_.triangles, 10000u * 12u);
    EXPECT_GT(last_stats_.triangles, 5000u * 12u);
    expect_golden(image, "instanced_cubes_10k");
}

TEST_F(Golden, AlphaBlendedQuads) {
    object(mesh(make_cube(1.0f)), material(vec4(0.9f, 0.9f, 0.9f, 1)), {0, 0, -2});
    const MeshHandle quad = mesh(make_plane(1.2f, 1.2f));
    const quat facing = glm::angleAxis(glm::radians(90.0f), vec3(1, 0, 0));
    object(quad, material(vec4(1, 0.3f, 0, 0.5f), 0.5f, AlphaMode::blend), {-0.3f, 0, -1.0f}, facing);
    object(quad, material(vec4(0, 0.4f, 1, 0.5f), 0.5f, AlphaMode::blend), {0.3f, 0.2f, -0.8f}, facing);
    sun({-30, 20, 0});
    const RenderView v = eye_view({0, 0, 1.5f}, 0.0f, {0, 0, width, height}, 60.0f);
    expect_golden(render(std::span<const RenderView>(&v, 1)), "alpha_blend");
}

// Debug lines (an aim ray, depth tested; axes on top) and billboard particles: additive
// fire over alpha-blended smoke, facing the camera.
TEST_F(Golden, LinesAndParticles) {
    object(mesh(make_plane(6, 6)), material(vec4(0.5f, 0.5f, 0.5f, 1)), {0, 0, 0});
    object(mesh(make_cube(0.5f)), material(vec4(0.3f, 0.3f, 0.8f, 1)), {0.8f, 0.25f, -0.5f});
    sun({-60, 30, 0});
    const Entity overlay = world_.create();
    world_.add<Transform>(overlay);
    DebugLines ray;
    ray.segments.push_back({vec3(-1.5f, 1.0f, 1.0f), vec3(1.2f, 0.2f, -1.5f), vec4(1, 1, 0, 1)});  // passes behind the cube
    world_.add<DebugLines>(overlay, ray);
    const Entity axes = world_.create();
    world_.add<Transform>(axes, vec3(-1.5f, 0.0f, 0.5f));
    DebugLines gizmo;
    gizmo.depth_test = false;
    gizmo.segments = {
        {vec3(0), vec3(0.5f, 0, 0), vec4(1, 0, 0, 1)}, {vec3(0), vec3(0, 0.5f, 0), vec4(0, 1, 0, 1)}, {vec3(0), vec3(0, 0, 0.5f), vec4(0, 0, 1, 1)}};
    world_.add<DebugLines>(axes, gizmo);
    const Entity smoke = world_.create();
    ParticleSystem smoke_particles;
    for (int i = 0; i < 12; ++i) {
        const float t = static_cast<float>(i) / 11.0f;
        smoke_particles.particles.push_back(
            {vec3(-0.3f + 0.2f * std::sin(t * 6.0f), 0.6f + 1.4f * t, -0.8f), 0.5f + 0.6f * t, vec4(0.2f, 0.2f, 0.22f, 0.5f)});
    }
    world_.add<ParticleSystem>(smoke, smoke_particles);
    const Entity fire = world_.create();
    ParticleSystem fire_particles;
    fire_particles.blend = ParticleBlend::additive;
    for (int i = 0; i < 20; ++i) {
        const float a = static_cast<float>(i) * 2.4f;
        fire_particles.particles.push_back({vec3(-0.3f + 0.15f * std::cos(a), 0.15f + 0.03f * static_cast<float>(i), -0.8f + 0.15f * std::sin(a)),
                                            0.35f, vec4(1.0f, 0.45f, 0.1f, 0.6f)});
    }
    world_.add<ParticleSystem>(fire, fire_particles);
    const RenderView v = eye_view({0, 1.0f, 2.5f}, 0.0f, {0, 0, width, height}, 60.0f);
    const ImageRgba8 image = render(std::span<const RenderView>(&v, 1));
    EXPECT_EQ(draws_.lines.size(), 2u);
    EXPECT_EQ(draws_.overlay_lines.size(), 6u);
    EXPECT_EQ(draws_.particles[0].size(), 12u);
    EXPECT_EQ(draws_.particles[1].size(), 20u);
    expect_golden(image, "lines_and_particles");
}

// Alpha-blended sprites of different colours blend back to front whatever order they were
// emitted in, and the same order serves views that look different ways from one eye (a
// CAVE's walls): in every view the sprite nearer the eye is the one on top.
TEST_F(Golden, AlphaParticlesBlendBackToFrontInEveryView) {
    const vec3 eye(0, 1, 0);
    ParticleSystem smoke;
    // Ahead (-z): red near, emitted first, then blue far; to the right (+x): blue near,
    // emitted last, green far. Big enough to cover their view's centre; opaque-ish.
    smoke.particles.push_back({eye + vec3(0, 0, -2), 1.5f, vec4(1, 0, 0, 0.8f)});
    smoke.particles.push_back({eye + vec3(0, 0, -4), 3.0f, vec4(0, 0, 1, 0.8f)});
    smoke.particles.push_back({eye + vec3(4, 0, 0), 3.0f, vec4(0, 1, 0, 0.8f)});
    smoke.particles.push_back({eye + vec3(2, 0, 0), 1.5f, vec4(0, 0, 1, 0.8f)});
    const Entity e = world_.create();
    world_.add<ParticleSystem>(e, smoke);
    const RenderView views[] = {eye_view(eye, 0.0f, {0, 0, 96, 96}, 60.0f), eye_view(eye, -90.0f, {96, 0, 96, 96}, 60.0f)};
    const ImageRgba8 image = render(views, 192, 96);
    const std::uint8_t* ahead = image.at(48, 48);
    const std::uint8_t* right = image.at(144, 48);
    // Near over far at 0.8 alpha: the near colour is 0.8, the far one 0.16 (sRGB-encoded
    // here, so compare the channels with each other, not with numbers).
    EXPECT_GT(ahead[0], 2 * ahead[2]) << "ahead: red (near) over blue: " << int(ahead[0]) << " " << int(ahead[1]) << " " << int(ahead[2]);
    EXPECT_GT(ahead[2], 40) << "the far blue shows through";
    EXPECT_GT(right[2], 2 * right[1]) << "right: blue (near) over green: " << int(right[0]) << " " << int(right[1]) << " " << int(right[2]);
    EXPECT_GT(right[1], 40) << "the far green shows through";
}

// A flip-book's frames: a 2 x 1 atlas, its left frame red, its right one green (each a
// disc, premultiplied, transparent round it): frame 0 draws red, frame 1 green, frame 0.5
// both at half, and the tint multiplies the frame.
TEST_F(Golden, FlipbookParticlesDrawTheirFrame) {
    Texture atlas;
    atlas.width = 32;
    atlas.height = 16;
    atlas.rgba.assign(32 * 16 * 4, 0);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x) {
            const int cx = x < 16 ? 8 : 24;
            if ((x - cx) * (x - cx) + (y - 8) * (y - 8) > 36) continue;
            std::uint8_t* p = &atlas.rgba[static_cast<std::size_t>(y * 32 + x) * 4];
            p[x < 16 ? 0 : 1] = 255;
            p[3] = 255;
        }
    ParticleSystem fire;
    fire.blend = ParticleBlend::additive;
    fire.flipbook = assets_.add(std::move(atlas));
    fire.flipbook_columns = 2;
    const vec3 eye(0, 1, 0);
    fire.particles.push_back({eye + vec3(-1.0f, 0, -3), 1.2f, vec4(1), 0.0f});
    fire.particles.push_back({eye + vec3(0.0f, 0, -3), 1.2f, vec4(1), 1.0f});
    fire.particles.push_back({eye + vec3(1.0f, 0, -3), 1.2f, vec4(1), 0.5f});
    fire.particles.push_back({eye + vec3(0.0f, 1.0f, -3), 0.6f, vec4(1, 1, 1, 1)});  // no frame: the round sprite
    const Entity e = world_.create();
    world_.add<ParticleSystem>(e, fire);
    const RenderView v = eye_view(eye, 0.0f, {0, 0, 192, 96}, 60.0f);
    const ImageRgba8 image = render(std::span<const RenderView>(&v, 1), 192, 96);
    // 60 degrees over 96 pixels: 27.7 pixels a metre at 3 m.
    const std::uint8_t *red = image.at(96 - 28, 48), *green = image.at(96, 48), *both = image.at(96 + 28, 48);
    EXPECT_GT(red[0], 200);
    EXPECT_LT(red[1], 20);
    EXPECT_GT(green[1], 200);
    EXPECT_LT(green[0], 20);
    EXPECT_GT(both[0], 100);
    EXPECT_GT(both[1], 100);
    EXPECT_LT(both[0], 230);  // half of each (sRGB-encoded: more than 128)
    EXPECT_EQ(image.at(96 - 28 + 13, 48 + 13)[0], 0) << "round the disc the frame is transparent: no square";
    EXPECT_GT(image.at(96, 48 - 28)[2], 100) << "the particle without a frame is the soft round sprite";
}

// Soft particles: a sprite standing half into a floor fades towards the line where it meets
// it instead of ending at a hard edge; drawn hard, it is as bright right down to the floor.
TEST_F(Golden, SoftParticlesFadeWhereTheyMeetTheScene) {
    object(mesh(make_plane(6, 6)), material(vec4(0.1f, 0.1f, 0.1f, 1.0f), 0.9f), {0, 0, 0});
    sun({-60, 20, 0}, 0.2f);
    const vec3 eye(0, 1.2f, 2.5f);
    auto brightness_above_floor = [&](float soft_m) {
        std::vector<Entity> old;
        world_.view<ParticleSystem>().each([&](Entity e, ParticleSystem&) { old.push_back(e); });
        for (const Entity e : old) world_.destroy(e);
        ParticleSystem glow;
        glow.blend = ParticleBlend::additive;
        glow.soft_m = soft_m;
        glow.particles.push_back({vec3(0, 0, 0), 1.6f, vec4(1.0f, 0.6f, 0.2f, 1.0f)});
        world_.add<ParticleSystem>(world_.create(), glow);
        RenderView v = eye_view(eye, 0.0f, {0, 0, 96, 96}, 50.0f);
        v.view = glm::lookAt(eye, vec3(0, 0.1f, 0), vec3(0, 1, 0));
        const ImageRgba8 image = render(std::span<const RenderView>(&v, 1), 96, 96);
        // The column through the sprite's middle, from its top down to the floor line.
        std::vector<int> column;
        for (std::uint32_t y = 0; y < 96; ++y) column.push_back(image.at(48, y)[0]);
        return column;
    };
    const std::vector<int> hard = brightness_above_floor(0.0f), soft = brightness_above_floor(0.4f);
    int fainter = 0, brighter = 0;
    for (std::size_t y = 0; y < hard.size(); ++y) {
        fainter += soft[y] + 8 < hard[y] ? 1 : 0;
        brighter += soft[y] > hard[y] + 2 ? 1 : 0;
    }
    EXPECT_GT(fainter, 4) << "the soft sprite fades near the floor";
    EXPECT_EQ(brighter, 0) << "and is nowhere brighter than the hard one";
}

// The paper's CAVE layout scaled by 1/8: 384x96 output, three 96x96 views looking left,
// ahead and right with 90-degree fields of view, 16-pixel black stripes on both sides.
TEST_F(Golden, ThreeViewStripWithBlackStripes) {
    grid_room();
    const vec3 head(0, 1.2f, 0);
    const RenderView views[] = {eye_view(head, 90.0f, {16, 0, 96, 96}), eye_view(head, 0.0f, {144, 0, 96, 96}),
                                eye_view(head, -90.0f, {272, 0, 96, 96})};
    const ImageRgba8 image = render(views, 384, 96);
    // Pixels outside every viewport stay black.
    for (std::uint32_t y = 0; y < 96; ++y)
        for (std::uint32_t x : {0u, 15u, 112u, 143u, 240u, 271u, 368u, 383u}) {
            const std::uint8_t* p = image.at(x, y);
            ASSERT_EQ(p[0] + p[1] + p[2], 0) << "x " << x << " y " << y;
        }
    expect_golden(image, "three_view_strip");
}

// The Kassel CAVE (at a quarter of its 3072x768 output) rendered by the tracked rig:
// from the cube's centre the walls' images meet like the paper's cameras; from an
// off-centre head the off-axis frusta still make the grid continuous across the corners.
std::vector<RenderView> cave_views(const DisplayConfig& display, vec3 head) {
    return rig_views(display, HeadPose{head, quat(1, 0, 0, 0)}, RigMode::tracked);
}

TEST_F(Golden, KasselCaveFromTheCentre) {
    grid_room();
    const DisplayConfig cave = load_display_config(test::content("displays/kassel-cave.json")).scaled(0.25);
    const auto views = cave_views(cave, cave.default_head);
    const ImageRgba8 image = render(views, cave.width, cave.height);
    for (std::uint32_t y = 0; y < cave.height; ++y)
        for (std::uint32_t x : {0u, 31u, 224u, 287u, 480u, 543u, 736u, 767u}) ASSERT_EQ(image.at(x, y)[0] + image.at(x, y)[1] + image.at(x, y)[2], 0);
    expect_golden(image, "kassel_cave_centre");
}

TEST_F(Golden, KasselCaveFromAnOffCentreHead) {
    grid_room();
    const DisplayConfig cave = load_display_config(test::content("displays/kassel-cave.json")).scaled(0.25);
    const auto views = cave_views(cave, vec3(-0.5f, 1.7f, 0.6f));
    expect_golden(render(views, cave.width, cave.height), "kassel_cave_off_centre");
}

// Every stereo output mode on one screen in front of the viewer (a 0.6 m x 0.45 m window
// 0.8 m away), eyes 6.5 cm apart: pairs, packed side-by-side and top-bottom, anaglyph,
// column-interleaved.
TEST_F(Golden, StereoOutputModes) {
    grid_room();
    DisplayConfig display = parse_display_config(parse_json(R"({"output": {"width": 256, "height": 192},
        "screens": [{"name": "window", "lower_left": [-0.3, 0.975, 0.2], "lower_right": [0.3, 0.975, 0.2],
                     "upper_left": [-0.3, 1.425, 0.2], "viewport": [0, 0, 256, 192]}]})",
                                                            "stereo-test.json"));
    const HeadPose head{vec3(0, 1.2f, 1.0f), quat(1, 0, 0, 0)};
    for (StereoMode mode :
         {StereoMode::pairs, StereoMode::side_by_side, StereoMode::top_bottom, StereoMode::anaglyph, StereoMode::column_interleaved}) {
        display.stereo = mode;
        const auto views = rig_views(display, head, RigMode::tracked);
        std::vector<RenderView> first, second;
        for (const auto& v : views) (v.image == 0 ? first : second).push_back(v);
        const ImageRgba8 a = render(first, display.width, display.height);
        const std::string name = std::string("stereo_") + to_string(mode);
        switch (stereo_output(mode)) {
            case StereoOutput::single: expect_golden(a, name); break;
            case StereoOutput::two_images: {
                const ImageRgba8 b = render(second, display.width, display.height);
                EXPECT_LT(compare_images(a, b, 2).fraction_within, 0.99) << "the eyes see different images";
                expect_golden(a, name + "_left");
                expect_golden(b, name + "_right");
                break;
            }
            case StereoOutput::anaglyph: expect_golden(compose_anaglyph(a, render(second, display.width, display.height)), name); break;
            case StereoOutput::column_interleaved:
                expect_golden(compose_column_interleaved(a, render(second, display.width, display.height)), name);
                break;
        }
    }
}

// The mirror stereo rig (24-inch monitor, 0.30 m mirror) at a quarter size: the left
// window for the left eye, the right window flipped for the mirror.
TEST_F(Golden, MirrorStereoRig) {
    const DisplayConfig display = load_display_config(test::content("displays/mirror-24in.json")).scaled(0.25);
    object(mesh(make_cube(0.08f)), material(vec4(0.9f, 0.3f, 0.1f, 1)), {-0.12f, 0.0f, -0.15f}, glm::angleAxis(0.6f, vec3(0, 1, 0)));
    object(mesh(make_sphere(0.04f)), material(vec4(0.2f, 0.5f, 0.9f, 1)), {-0.06f, 0.05f, -0.05f});
    object(mesh(make_plane(2.0f, 2.0f)), material(vec4(0.5f, 0.5f, 0.5f, 1)), {0, -0.15f, 0});
    sun({-40, 30, 0});
    const auto views = rig_views(display, HeadPose{}, RigMode::tracked);
    ASSERT_EQ(views.size(), 2u);
    EXPECT_TRUE(views[1].flip_x);
    expect_golden(render(views, display.width, display.height), "mirror_stereo");
}

// A flipped view is the mirror image of the unflipped one (front faces swapped, so the
// same surfaces are culled).
TEST_F(Golden, FlippedViewIsTheMirrorImage) {
    grid_room();
    RenderView v = eye_view({0.3f, 1.1f, 1.6f}, 10.0f, {0, 0, width, height}, 70.0f);
    const ImageRgba8 plain = render(std::span<const RenderView>(&v, 1));
    v.flip_x = true;
    const ImageRgba8 flipped = render(std::span<const RenderView>(&v, 1));
    ImageRgba8 mirrored = plain;
    for (std::uint32_t y = 0; y < height; ++y)
        for (std::uint32_t x = 0; x < width; ++x) std::copy_n(plain.at(width - 1 - x, y), 4, &mirrored.pixels[(std::size_t{y} * width + x) * 4]);
    const ImageDifference d = compare_images(flipped, mirrored, 2);
    EXPECT_GE(d.fraction_within, 0.99) << "max difference " << d.max_channel_difference;
    expect_golden(flipped, "flipped_view");
}

TEST_F(Golden, FramesInFlightDeliverInOrder) {
    grid_room();
    update_world_transforms(world_);
    build_draw_list(world_, assets_, draws_);
    Renderer renderer(gpu_, assets_, VK_FORMAT_R8G8B8A8_SRGB, 2);
    OffscreenTarget target(gpu_, renderer, 64, 48);
    std::vector<std::uint64_t> delivered;
    std::vector<ImageRgba8> images;
    target.set_sink([&](std::uint64_t frame, const ImageRgba8& image) {
        delivered.push_back(frame);
        images.push_back(image);
    });
    for (int i = 0; i < 5; ++i) {
        const RenderView v = eye_view({0, 1.2f, 1.5f}, static_cast<float>(i * 20), {0, 0, 64, 48});
        target.submit(draws_, std::span<const RenderView>(&v, 1));
    }
    target.finish();
    EXPECT_EQ(delivered, (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
    EXPECT_NE(images[0].pixels, images[4].pixels);  // each slot kept its own frame
}

}  // namespace cave

namespace cave {
namespace {

// What a smoke box does to the pixels behind it: the Beer-Lambert law, exp(-extinction x
// the length inside), towards the smoke's grey (lighting.glsl's SMOKE_GREY), in both
// lighting tiers; and a layer under a room's ceiling, as a golden.
class SmokeGolden : public Golden, public ::testing::WithParamInterface<RendererOptions::Lighting> {};

TEST_P(SmokeGolden, SmokeDimsWhatLiesBehindItByBeerLambert) {
    options_ = RendererOptions{GetParam()};
    Material glowing;
    glowing.base_color_factor = vec4(0, 0, 0, 1);
    glowing.roughness = 1.0f;
    glowing.emissive = vec3(0.5f, 0.5f, 0.5f);
    object(mesh(make_cube(1.0f)), assets_.add(glowing), {0, 0, -3}, quat(1, 0, 0, 0), vec3(8, 8, 1));  // its face at z = -2.5
    sun({0, 180, 0});
    // 1 m of smoke with extinction 1/m straight ahead, only above the eye's height.
    const Entity smoke = world_.create();
    world_.add<SmokeVolume>(smoke, SmokeVolume{vec3(-10, 0, -1.5f), vec3(10, 10, -0.5f), 1.0f, 1.0f});
    const RenderView v = eye_view({0, 0, 0}, 0.0f, {0, 0, width, height}, 60.0f);
    const ImageRgba8 image = render(std::span<const RenderView>(&v, 1));
    auto srgb = [](float linear) {
        return static_cast<int>(std::lround(255.0f * (linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f)));
    };
    // A little above the centre the ray rises 2 % over its run: still ~1.0 m in the smoke.
    const float t = std::exp(-1.0f * std::sqrt(1.0f + 0.02f * 0.02f));
    const auto above = image.at(width / 2, height / 2 - 2);
    EXPECT_NEAR(above[0], srgb(0.16f * (1 - t) + 0.5f * t), 3);
    EXPECT_NEAR(above[1], srgb(0.155f * (1 - t) + 0.5f * t), 3);
    EXPECT_NEAR(above[2], srgb(0.145f * (1 - t) + 0.5f * t), 3);
    // Below the eye the ray never enters the box: the wall as it is.
    const auto below = image.at(width / 2, height / 2 + 20);
    EXPECT_NEAR(below[0], srgb(0.5f), 3);
    EXPECT_NEAR(below[2], srgb(0.5f), 3);
    // No smoke, no change: the same wall without the box.
    world_.destroy(smoke);
    const ImageRgba8 clear = render(std::span<const RenderView>(&v, 1));
    EXPECT_NEAR(clear.at(width / 2, height / 2 - 2)[0], srgb(0.5f), 3);
}

INSTANTIATE_TEST_SUITE_P(BothTiers, SmokeGolden, ::testing::Values(RendererOptions::Lighting::per_pixel, RendererOptions::Lighting::per_vertex));

TEST_F(Golden, ASmokeLayerUnderTheCeiling) {
    // The grid room with a dense layer from 1.6 m to its 5 m top: the eye (1.2 m) under it
    // sees the floor and the objects, the walls' tops vanish into it.
    grid_room();
    const Entity smoke = world_.create();
    world_.add<SmokeVolume>(smoke, SmokeVolume{vec3(-2.5f, 1.6f, -2.5f), vec3(2.5f, 5.0f, 2.5f), 2.5f, 1.0f});
    const RenderView v = eye_view({0, 1.2f, 2.0f}, 0.0f, {0, 0, width, height});
    expect_golden(render(std::span<const RenderView>(&v, 1)), "smoke_layer_grid_room");
}

}  // namespace
}  // namespace cave
