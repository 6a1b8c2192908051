#include "cave/sim_devices/synthetic_depth_camera.hpp"

#include <algorithm>
#include <cmath>

#include "cave/render/draw_list.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/primitives.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

mat4 projection_from_intrinsics(const DepthIntrinsics& k, std::uint32_t width, std::uint32_t height, float near_m, float far_m) {
    const float w = static_cast<float>(width), h = static_cast<float>(height);
    mat4 p(0.0f);
    p[0][0] = 2.0f * k.fx / w;
    p[1][1] = 2.0f * k.fy / h;
    // Pixel u's centre is at u + 0.5 in framebuffer coordinates.
    p[2][0] = 1.0f - 2.0f * (k.cx + 0.5f) / w;
    p[2][1] = 2.0f * (k.cy + 0.5f) / h - 1.0f;
    p[2][2] = far_m / (near_m - far_m);
    p[2][3] = -1.0f;
    p[3][2] = -(far_m * near_m) / (far_m - near_m);
    return p;
}

mat4 view_from_camera_pose(const CameraPose& pose) {
    // Eye space: x right, y up (= -down), z backwards (= -forward).
    const mat4 world_from_eye(vec4(pose.rotation[0], 0.0f), vec4(-pose.rotation[1], 0.0f), vec4(-pose.rotation[2], 0.0f), vec4(pose.position, 1.0f));
    return glm::inverse(world_from_eye);
}

namespace {

MeshHandle add_mesh(AssetStore& assets, MeshPrimitive p) {
    Mesh m;
    m.primitives.push_back(std::move(p));
    compute_bounds(m);
    return assets.add(std::move(m));
}

void add_box(World& world, MeshHandle cube, MaterialHandle material, vec3 centre, vec3 size) {
    const Entity e = world.create();
    world.add<Transform>(e, centre, quat(1, 0, 0, 0), size);
    world.add<MeshRenderer>(e, MeshRenderer{cube, material, true});
}

// How far past the sensor's edges (pixels, left/right and top/bottom) the pinhole picture
// must reach for every sensor pixel's ray: the undistorted positions of the border pixels.
glm::uvec2 lens_margin(const DepthIntrinsics& lens, std::uint32_t width, std::uint32_t height) {
    float over_x = 0.0f, over_y = 0.0f;
    const float right = static_cast<float>(width - 1), bottom = static_cast<float>(height - 1);
    auto reach = [&](float u, float v) {
        const vec2 p = lens.undistort({u, v});
        over_x = std::max({over_x, -p.x, p.x - right});
        over_y = std::max({over_y, -p.y, p.y - bottom});
    };
    for (std::uint32_t u = 0; u < width; ++u) reach(static_cast<float>(u), 0.0f), reach(static_cast<float>(u), bottom);
    for (std::uint32_t v = 0; v < height; ++v) reach(0.0f, static_cast<float>(v)), reach(right, static_cast<float>(v));
    // Beyond a quarter of the image more the lens model is being used outside its field.
    return {static_cast<std::uint32_t>(std::ceil(std::min(over_x, 0.25f * static_cast<float>(width)))) + 1,
            static_cast<std::uint32_t>(std::ceil(std::min(over_y, 0.25f * static_cast<float>(height)))) + 1};
}

}  // namespace

SyntheticDepthCamera::SyntheticDepthCamera(GpuContext& gpu, CameraPose pose, DepthIntrinsics intrinsics, std::uint32_t width, std::uint32_t height,
                                           DepthSensorModel model, std::uint64_t seed)
    : pose_(pose),
      intrinsics_(intrinsics),
      width_(width),
      height_(height),
      model_(model),
      rng_(Pcg32::from_seed(seed)),
      true_z_(static_cast<std::size_t>(width) * height, 0.0f) {
    box_ = add_mesh(assets_, make_cube(1.0f));
    ball_ = add_mesh(assets_, make_sphere(0.5f, 24, 16));
    Material grey;
    grey.base_color_factor = {0.7f, 0.7f, 0.7f, 1.0f};
    const MaterialHandle material = assets_.add(grey);

    // The Kassel CAVE: 2.5 m cube, floor, centre and side walls; beyond its open side the
    // room's floor and back wall.
    add_box(world_, box_, material, {0.0f, -0.05f, 0.0f}, {2.5f, 0.1f, 2.5f});
    add_box(world_, box_, material, {0.0f, 1.25f, -1.30f}, {2.6f, 2.5f, 0.1f});
    add_box(world_, box_, material, {-1.30f, 1.25f, 0.0f}, {0.1f, 2.5f, 2.6f});
    add_box(world_, box_, material, {1.30f, 1.25f, 0.0f}, {0.1f, 2.5f, 2.6f});
    add_box(world_, box_, material, {0.0f, -0.06f, 3.0f}, {8.0f, 0.1f, 3.5f});
    add_box(world_, box_, material, {0.0f, 1.5f, 4.8f}, {8.0f, 3.0f, 0.1f});

    for (std::size_t i = 0; i < max_people * body_part_count() + max_props; ++i) {
        const Entity e = world_.create();
        world_.add<Transform>(e);
        world_.add<MeshRenderer>(e, MeshRenderer{box_, material, false});
        parts_.push_back(e);
    }
    const Entity sun = world_.create();
    world_.add<Transform>(sun, vec3(0), quat(glm::radians(vec3(-55, 25, 0))));
    world_.add<Light>(sun, Light{Light::Type::directional, vec3(1), 1.0f});

    RendererOptions options;
    options.lighting = RendererOptions::Lighting::per_vertex;  // only the depth matters
    // The picture rendered: the sensor's own, or with a lens a larger pinhole one.
    DepthIntrinsics pinhole = intrinsics.pinhole();
    std::uint32_t render_w = width, render_h = height;
    if (intrinsics.distorted()) {
        const glm::uvec2 margin = lens_margin(intrinsics, width, height);
        render_w += 2 * margin.x, render_h += 2 * margin.y;
        pinhole.cx += static_cast<float>(margin.x), pinhole.cy += static_cast<float>(margin.y);
        pinhole_z_.assign(static_cast<std::size_t>(render_w) * render_h, 0.0f);
        lens_lookup_.resize(true_z_.size());
        for (std::uint32_t v = 0; v < height; ++v)
            for (std::uint32_t u = 0; u < width; ++u) {
                const vec2 p = intrinsics.undistort({static_cast<float>(u), static_cast<float>(v)}) + vec2(margin);
                const long x = std::lround(p.x), y = std::lround(p.y);
                const bool inside = x >= 0 && y >= 0 && x < static_cast<long>(render_w) && y < static_cast<long>(render_h);
                lens_lookup_[static_cast<std::size_t>(v) * width + u] = inside ? static_cast<std::int32_t>(y * render_w + x) : -1;
            }
    }
    renderer_ = std::make_unique<Renderer>(gpu, assets_, VK_FORMAT_R8G8B8A8_UNORM, 1, options);
    target_ = std::make_unique<OffscreenTarget>(gpu, *renderer_, render_w, render_h);
    target_->set_depth_sink([this](std::uint64_t, std::span<const float> depth) {
        // Window depth -> z-depth: z = n f / (f - d (f - n)); the far plane means nothing drawn.
        std::vector<float>& z = lens_lookup_.empty() ? true_z_ : pinhole_z_;
        for (std::size_t i = 0; i < depth.size(); ++i) {
            const float d = depth[i];
            z[i] = d >= 1.0f ? 0.0f : near_ * far_ / (far_ - d * (far_ - near_));
        }
        // A point's z is the same whichever pixel the lens shows it at.
        for (std::size_t i = 0; i < lens_lookup_.size(); ++i)
            true_z_[i] = lens_lookup_[i] < 0 ? 0.0f : pinhole_z_[static_cast<std::size_t>(lens_lookup_[i])];
    });
    view_.name = "depth camera";
    view_.eye_position = pose.position;
    view_.view = view_from_camera_pose(pose);
    view_.projection = projection_from_intrinsics(pinhole, render_w, render_h, near_, far_);
    view_.viewport = {0, 0, render_w, render_h};
}

SyntheticDepthCamera::~SyntheticDepthCamera() = default;

void SyntheticDepthCamera::capture(std::span<const PersonPose> people, float dark, std::span<std::uint16_t> out_mm) {
    capture(people, {}, dark, out_mm);
}

void SyntheticDepthCamera::capture(std::span<const PersonPose> people, std::span<const BodyPart> props, float dark, std::span<std::uint16_t> out_mm) {
    const std::size_t per = body_part_count();
    // Entities [first, first + count) show `parts` (hidden beyond them).
    auto place = [&](std::size_t first, std::size_t count, std::span<const BodyPart> parts) {
        for (std::size_t k = 0; k < count; ++k) {
            const Entity e = parts_[first + k];
            MeshRenderer& r = world_.get<MeshRenderer>(e);
            r.visible = k < parts.size();
            if (!r.visible) continue;
            r.mesh = parts[k].shape == BodyShape::box ? box_ : ball_;
            world_.get<Transform>(e).set_local(parts[k].centre, parts[k].rotation, parts[k].size);
        }
    };
    place(max_people * per, max_props, props);
    for (std::size_t p = 0; p < max_people; ++p) {
        const std::vector<BodyPart> parts = p < people.size() ? body_parts(people[p]) : std::vector<BodyPart>{};
        place(p * per, per, parts);
    }
    update_world_transforms(world_);
    build_draw_list(world_, assets_, draws_);
    target_->render(draws_, std::span<const RenderView>(&view_, 1));
    DepthSensorModel model = model_;
    model.dark = dark;
    apply_sensor_model(true_z_, width_, height_, intrinsics_, model, rng_, out_mm);
}

}  // namespace cave
