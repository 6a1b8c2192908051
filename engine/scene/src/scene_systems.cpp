#include "cave/scene/scene_systems.hpp"

#include "cave/core/hash.hpp"
#include "cave/scene/animation.hpp"
#include "cave/scene/behaviour.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"

namespace cave {

void add_scene_systems(Schedule& schedule, const AssetStore& assets) {
    schedule.add(
        Phase::fixed_update, "scene.behaviours", [](World& w, const FrameContext& c) { run_behaviours(w, c); }, 0);
    schedule.add(
        Phase::fixed_update, "scene.animators", [&assets](World& w, const FrameContext& c) { update_animators(w, assets, static_cast<float>(c.dt)); },
        100);
    schedule.add(
        Phase::late_update, "scene.transforms", [](World& w, const FrameContext&) { update_world_transforms(w); }, 0);
}

std::uint64_t hash_scene_state(World& world) {
    StateHasher h;
    auto* pool = world.find_pool<Transform>();
    if (!pool) return h.digest();
    // Dense order depends only on the sequence of adds/removes, which is deterministic.
    const auto entities = pool->entities();
    for (std::size_t i = 0; i < entities.size(); ++i) {
        if (world.has<RenderOnly>(entities[i])) continue;
        const Transform& t = pool->value_at(i);
        h.value(entities[i].index).value(entities[i].generation);
        const vec3 p = t.position(), s = t.scale();
        const quat r = t.rotation();
        const float values[10] = {p.x, p.y, p.z, r.x, r.y, r.z, r.w, s.x, s.y, s.z};
        h.bytes(values, sizeof values);
    }
    return h.digest();
}

}  // namespace cave
