#include "cave/session/session_audio.hpp"

#include "cave/core/log.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"
#include "cave/session/session_game.hpp"
#include "cave/session/session_input.hpp"

namespace cave {

SessionAudio::SessionAudio(const audio::AudioSettings& settings, std::vector<std::filesystem::path> sound_dirs)
    : engine_(settings), scene_(engine_, std::move(sound_dirs)), extinguisher_(engine_, scene_) {
    if (!engine_.ok()) log_warn("audio", "{}; the session runs silent", engine_.error());
}

void SessionAudio::update(World& world, Entity head, const SessionInput* input, const SessionGame* game) {
    if (!engine_.ok()) return;
    if (game)  // the player's volume on every bus (a desktop's settings page changes it at once)
        for (int b = 0; b < audio::bus_count; ++b)
            if (engine_.bus_gain(static_cast<audio::Bus>(b)) != game->volume()) engine_.set_bus_gain(static_cast<audio::Bus>(b), game->volume());
    // The listener: the tracked head, else the scene's first camera.
    const Transform* listener = world.alive(head) ? world.try_get<Transform>(head) : nullptr;
    if (!listener)
        world.view<Camera, Transform>().each([&](Entity, Camera&, Transform& t) {
            if (!listener) listener = &t;
        });
    if (listener) {
        const mat4& m = listener->world_matrix();
        engine_.set_listener(vec3(m[3]), glm::quat_cast(mat3(glm::normalize(vec3(m[0])), glm::normalize(vec3(m[1])), glm::normalize(vec3(m[2])))));
    }
    // The extinguisher: hiss at the nozzle while agent comes (the game says; without one,
    // while the lever is squeezed, and it never runs out).
    if (const auto d = game ? game->discharge() : std::nullopt) {
        extinguisher_.update(d->spraying, d->fill, d->nozzle + 0.6f * d->direction, d->direction);
    } else {
        const bool spraying = input && input->actions().button("Spray");
        const AimRay aim = input ? input->actions().aim() : AimRay{};
        extinguisher_.update(spraying, 1.0f, aim.origin + 0.6f * aim.direction, aim.direction);
    }
    scene_.sync(world);
}

}  // namespace cave
