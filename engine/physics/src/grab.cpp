#include "cave/physics/grab.hpp"

#include "cave/physics/soft_body.hpp"

namespace cave {

std::optional<ParticlePick> pick_particle(const Particles& particles, vec3 origin, vec3 direction, float radius, float max_distance) {
    const float length = glm::length(direction);
    if (!(length > 0.0f) || !(radius > 0.0f)) return std::nullopt;
    const vec3 unit = direction / length;
    std::optional<ParticlePick> best;
    for (std::size_t i = 0; i < particles.size(); ++i) {
        if (particles.inv_mass[i] == 0.0f) continue;  // pinned: nothing to drag
        const vec3 to = particles.position[i] - origin;
        const float along = glm::dot(to, unit);
        if (along < 0.0f || along > max_distance) continue;
        const vec3 off = to - along * unit;
        if (glm::dot(off, off) > radius * radius) continue;
        if (!best || along < best->distance) best = ParticlePick{static_cast<std::uint32_t>(i), along};
    }
    return best;
}

bool ParticleGrab::grab(PbdSystem& system, vec3 origin, vec3 direction, float radius) {
    release(system);
    held_ = pick_particle(system.particles, origin, direction, radius);
    if (!held_) return false;
    inverse_mass_ = system.particles.inv_mass[held_->particle];
    system.particles.inv_mass[held_->particle] = 0.0f;
    system.particles.velocity[held_->particle] = vec3(0.0f);
    return true;
}

void ParticleGrab::drag(PbdSystem& system, vec3 origin, vec3 direction) const {
    const float length = glm::length(direction);
    if (!held_ || !(length > 0.0f) || held_->particle >= system.particles.size()) return;
    system.particles.position[held_->particle] = origin + direction * (held_->distance / length);
}

void ParticleGrab::release(PbdSystem& system) {
    if (held_ && held_->particle < system.particles.size()) system.particles.inv_mass[held_->particle] = inverse_mass_;
    held_.reset();
}

void update_soft_body_grab(World& world, SoftBodyGrab& state, vec3 origin, vec3 direction, bool held) {
    SoftBody* current = state.grab.holding() && world.alive(state.body) ? world.try_get<SoftBody>(state.body) : nullptr;
    if (!held || (state.grab.holding() && (!current || !current->system))) {
        if (current && current->system) state.grab.release(*current->system);
        state.grab = ParticleGrab{};
        return;
    }
    if (state.grab.holding()) {
        state.grab.drag(*current->system, origin, direction);
        return;
    }
    // Pressed: the nearest particle along the ray over every soft body.
    std::optional<std::pair<Entity, ParticlePick>> best;
    world.view<SoftBody>().each([&](Entity e, SoftBody& body) {
        if (!body.system) return;
        if (const auto pick = pick_particle(body.system->particles, origin, direction, state.radius))
            if (!best || pick->distance < best->second.distance) best = std::pair{e, *pick};
    });
    if (!best) return;
    state.body = best->first;
    SoftBody& body = *world.try_get<SoftBody>(best->first);
    state.grab.grab(*body.system, origin, direction, state.radius);
}

}  // namespace cave
