#include "cave/render/scene_camera.hpp"

#include <stdexcept>

#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

std::optional<Entity> find_camera(World& world, const std::string& name) {
    // Called every presented frame: no allocation unless the named camera is missing.
    std::optional<Entity> named, primary, first;
    world.view<Camera, Transform>().each([&](Entity e, Camera& c, Transform&) {
        const Name* n = world.try_get<Name>(e);
        if (!name.empty() && !named && n && n->value == name) named = e;
        if (c.primary && !primary) primary = e;
        if (!first) first = e;
    });
    if (!name.empty()) {
        if (!named) {
            std::string names;
            world.view<Camera, Transform>().each([&](Entity e, Camera&, Transform&) {
                const Name* n = world.try_get<Name>(e);
                names += (names.empty() ? "" : ", ") + (n ? n->value : std::string());
            });
            throw std::invalid_argument("no camera named \"" + name + "\" (cameras: " + (names.empty() ? "none" : names) + ")");
        }
        return named;
    }
    return primary ? primary : first;
}

RenderView camera_view(World& world, Entity camera, PixelRect viewport) {
    const Camera& c = world.get<Camera>(camera);
    const float aspect = static_cast<float>(viewport.width) / static_cast<float>(std::max(viewport.height, 1u));
    const Name* n = world.try_get<Name>(camera);
    return view_from_camera_matrix(world.get<Transform>(camera).world_matrix(), c.projection_matrix(aspect), viewport, n ? n->value : "camera");
}

RenderView choose_view(World& world, const DrawList& draws, PixelRect viewport, const std::string& camera_name) {
    if (auto camera = find_camera(world, camera_name)) return camera_view(world, *camera, viewport);
    const float aspect = static_cast<float>(viewport.width) / static_cast<float>(std::max(viewport.height, 1u));
    return frame_bounds(draws.bounds, glm::radians(45.0f), aspect, viewport);
}

}  // namespace cave
