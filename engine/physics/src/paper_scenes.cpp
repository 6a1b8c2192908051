#include "cave/physics/paper_scenes.hpp"

#include <cmath>
#include <stdexcept>

#include "cave/physics/cloth.hpp"
#include "cave/physics/voxel_body.hpp"

namespace cave {

PbdSystem make_paper_scene(int scene) {
    PbdSystem s;
    if (scene == 0) {
        for (int c = 0; c < 4; ++c) {
            ClothSpec spec;
            spec.columns = 60;
            spec.rows = 20;
            spec.origin = vec3(-1.5f + 0.8f * static_cast<float>(c), 2.0f, 0.0f);
            spec.u = vec3(0.6f, 0, 0);
            spec.v = vec3(0, -0.2f, 0);  // 0.6 m x 0.2 m flags hanging from their first row
            spec.pin_first_row = true;
            add_cloth(s, spec);
        }
        s.settings.wind = vec3(0, 0, 6);
        s.settings.wind_drag = 1.0f;
    } else if (scene == 1) {
        for (int c = 0; c < 16; ++c) {
            ClothSpec spec;
            spec.columns = spec.rows = 30;
            spec.origin = vec3(-0.5f, 1.0f + 0.05f * static_cast<float>(c), -0.5f);
            spec.u = vec3(1, 0, 0);
            spec.v = vec3(0, 0, 1);
            spec.bending = false;
            add_cloth(s, spec);
        }
        s.colliders.push_back({Collider::Kind::capsule, vec3(-0.6f, 0.5f, 0), vec3(0.6f, 0.5f, 0), 0.2f});
        s.colliders.push_back({Collider::Kind::plane, vec3(0, 0, 0), vec3(0, 1, 0)});
    } else if (scene == 2) {
        // A lumpy blob: a sphere with two bumps, voxelised finely enough for the paper's counts.
        const auto inside = [](vec3 p) {
            const float body = glm::length((p - vec3(0, 0.5f, 0)) * vec3(1.0f, 1.3f, 1.0f)) - 0.32f;
            const float bump_a = glm::length(p - vec3(0.22f, 0.75f, 0.05f)) - 0.12f;
            const float bump_b = glm::length(p - vec3(-0.2f, 0.72f, -0.05f)) - 0.11f;
            return std::min(body, std::min(bump_a, bump_b)) < 0.0f;
        };
        add_voxel_body(s, vec3(-0.5f, 0.0f, -0.5f), 1.0f / 41.0f, glm::ivec3(41, 41, 41), inside, 5.0f);
        s.colliders.push_back({Collider::Kind::plane, vec3(0, 0.05f, 0), vec3(0, 1, 0)});
    } else {
        throw std::invalid_argument("make_paper_scene: scenes are 0, 1 and 2");
    }
    return s;
}

PaperTimes paper_times(int scene) {
    switch (scene) {
        case 0: return {151.6, 102.1, 40.6};
        case 1: return {104.2, 48.8, 9.7};
        default: return {256.4, 122.1, 82.0};
    }
}

}  // namespace cave
