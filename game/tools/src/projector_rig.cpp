#include "cave/tools/projector_rig.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

namespace {

// The image's light at a pixel position, bilinear in linear light (a projector's pixels blur a little).
vec3 sample(const ImageRgba8& img, vec2 p) {
    const float x = p.x - 0.5f, y = p.y - 0.5f;
    const float fx0 = std::floor(x), fy0 = std::floor(y);
    const float fx = x - fx0, fy = y - fy0;
    const auto texel = [&](float tx, float ty) {
        const auto cx = static_cast<std::uint32_t>(std::clamp(tx, 0.0f, static_cast<float>(img.width - 1)));
        const auto cy = static_cast<std::uint32_t>(std::clamp(ty, 0.0f, static_cast<float>(img.height - 1)));
        const std::uint8_t* q = img.at(cx, cy);
        return vec3(srgb_to_linear(q[0]), srgb_to_linear(q[1]), srgb_to_linear(q[2]));
    };
    const vec3 top = texel(fx0, fy0) * (1.0f - fx) + texel(fx0 + 1, fy0) * fx;
    const vec3 bottom = texel(fx0, fy0 + 1) * (1.0f - fx) + texel(fx0 + 1, fy0 + 1) * fx;
    return top * (1.0f - fy) + bottom * fy;
}

}  // namespace

std::optional<vec2> Pinhole::project(vec3 point) const {
    const vec3 c = world_to_camera * (point - position);
    if (c.z <= 1e-4f) return std::nullopt;
    return vec2(focal * c.x / c.z + static_cast<float>(width) * 0.5f, focal * c.y / c.z + static_cast<float>(height) * 0.5f);
}

vec3 Pinhole::ray(vec2 pixel) const {
    const vec3 c((pixel.x - static_cast<float>(width) * 0.5f) / focal, (pixel.y - static_cast<float>(height) * 0.5f) / focal, 1.0f);
    return glm::normalize(glm::transpose(world_to_camera) * c);
}

Pinhole look_at(vec3 position, vec3 target, float horizontal_fov_deg, std::uint32_t width, std::uint32_t height) {
    Pinhole p;
    p.position = position;
    const vec3 forward = glm::normalize(target - position);
    const vec3 right = glm::normalize(glm::cross(forward, vec3(0, 1, 0)));
    const vec3 down = glm::cross(forward, right);
    p.world_to_camera = glm::transpose(mat3(right, down, forward));  // rows: right, down, forward
    p.width = width;
    p.height = height;
    p.focal = static_cast<float>(width) * 0.5f / std::tan(glm::radians(horizontal_fov_deg) * 0.5f);
    return p;
}

std::optional<vec3> CylinderScreen::hit(vec3 o, vec3 d) const {
    // |(o + t d).xz| = r, the far root (from inside).
    const float a = d.x * d.x + d.z * d.z, b = 2.0f * (o.x * d.x + o.z * d.z), c = o.x * o.x + o.z * o.z - radius * radius;
    const float disc = b * b - 4.0f * a * c;
    if (a < 1e-8f || disc < 0.0f) return std::nullopt;
    const float t = (-b + std::sqrt(disc)) / (2.0f * a);
    if (t <= 0.0f) return std::nullopt;
    const vec3 p = o + t * d;
    const float angle = glm::degrees(std::atan2(p.x, -p.z));
    if (std::abs(angle) > half_angle_deg || p.y < bottom || p.y > top) return std::nullopt;
    return p;
}

ProjectorRig simulated_rig(std::size_t projectors) {
    ProjectorRig rig;
    // The camera at the sweet spot, the trainee's eyes, seeing the whole segment.
    rig.camera = look_at({0.0f, 1.3f, 0.0f}, {0.0f, 1.3f, -2.5f}, 110.0f, 480, 270);
    if (projectors <= 1) {
        rig.projectors.push_back(look_at({0.0f, 2.1f, 1.2f}, {0.0f, 1.25f, -2.5f}, 80.0f, 512, 320));
    } else {
        // Side by side, each turned out a little: they overlap across the middle.
        rig.projectors.push_back(look_at({-0.4f, 2.1f, 1.2f}, {-1.2f, 1.25f, -2.2f}, 60.0f, 512, 320));
        rig.projectors.push_back(look_at({0.4f, 2.1f, 1.2f}, {1.2f, 1.25f, -2.2f}, 60.0f, 512, 320));
    }
    return rig;
}

ImageRgba8 photograph(const ProjectorRig& rig, std::span<const ImageRgba8> images) {
    const Pinhole& cam = rig.camera;
    ImageRgba8 photo;
    photo.width = cam.width;
    photo.height = cam.height;
    photo.pixels.assign(std::size_t{cam.width} * cam.height * 4, 255);
    constexpr float ambient = 0.01f;
    for (std::uint32_t y = 0; y < cam.height; ++y)
        for (std::uint32_t x = 0; x < cam.width; ++x) {
            vec3 light(0.0f);
            if (const auto p = rig.screen.hit(cam.position, cam.ray({static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f}))) {
                light = vec3(ambient);
                for (std::size_t k = 0; k < rig.projectors.size() && k < images.size(); ++k) {
                    const Pinhole& pr = rig.projectors[k];
                    if (images[k].pixels.empty()) continue;
                    const auto q = pr.project(*p);
                    if (!q || q->x < 0.0f || q->y < 0.0f || q->x >= static_cast<float>(pr.width) || q->y >= static_cast<float>(pr.height)) continue;
                    light += sample(images[k], *q);
                }
            }
            std::uint8_t* o = &photo.pixels[(std::size_t{y} * cam.width + x) * 4];
            for (int c = 0; c < 3; ++c) o[c] = linear_to_srgb(light[c]);
        }
    return photo;
}

}  // namespace cave
