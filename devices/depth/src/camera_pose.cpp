#include "cave/depth/camera_pose.hpp"

#include <cmath>
#include <stdexcept>

namespace cave {

CameraPose camera_looking_at(vec3 position, vec3 target) {
    const vec3 to = target - position;
    if (glm::length(to) < 1e-6f) throw std::invalid_argument("a camera cannot look at its own position");
    const vec3 forward = glm::normalize(to);
    const vec3 side = glm::cross(forward, vec3{0.0f, 1.0f, 0.0f});
    if (glm::length(side) < 1e-4f) throw std::invalid_argument("a camera looking straight up or down has no level image rows");
    const vec3 right = glm::normalize(side);
    const vec3 down = glm::cross(forward, right);
    CameraPose pose;
    pose.rotation = mat3(right, down, forward);
    pose.position = position;
    return pose;
}

CameraPose paper_kinect_mount() { return camera_looking_at({0.0f, 2.80f, 1.60f}, {0.0f, 1.2f, -0.4f}); }

CameraPose parse_camera_pose(const ConfigNode& node) {
    node.expect_object();
    node.expect_only({"position", "look_at", "rotation"});
    const vec3 position = node.get<vec3>("position");
    const auto look_at = node.find("look_at");
    const auto rotation = node.find("rotation");
    if (look_at.has_value() == rotation.has_value()) node.fail("give exactly one of \"look_at\" and \"rotation\"");
    if (look_at) {
        try {
            return camera_looking_at(position, look_at->as_vec3());
        } catch (const std::invalid_argument& e) {
            look_at->fail(e.what());
        }
    }
    const ConfigNode& rows = rotation->expect_array();
    if (rows.size() != 3) rows.fail_expected("an array of 3 rows");
    mat3 r{1.0f};
    for (std::size_t i = 0; i < 3; ++i) {
        const vec3 row = rows[i].as_vec3();
        for (int j = 0; j < 3; ++j) r[j][static_cast<int>(i)] = row[j];  // GLM is column-major
    }
    const mat3 should_be_identity = glm::transpose(r) * r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::abs(should_be_identity[i][j] - (i == j ? 1.0f : 0.0f)) > 1e-3f)
                rotation->fail("is not a rotation (its rows must be orthonormal)");
    if (glm::determinant(r) < 0.0f) rotation->fail("is a reflection, not a rotation (determinant -1)");
    return CameraPose{r, position};
}

CameraPose load_camera_pose(const std::filesystem::path& path) {
    const JsonDocument doc = load_json_file(path);
    return parse_camera_pose(ConfigNode(doc));
}

}  // namespace cave
