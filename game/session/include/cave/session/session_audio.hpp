#pragma once
// A session's sound: the OpenAL Soft output, the scene's AudioSources, the listener on
// the tracked head (the CAVE) or the scene camera (desktop), and the game's hooks -- the
// extinguisher's hiss while the lever is squeezed, at the nozzle. With no audio device the
// session runs silent and says why.
#include <filesystem>
#include <memory>
#include <string>

#include "cave/audio/audio_engine.hpp"
#include "cave/audio/audio_scene.hpp"
#include "cave/audio/sound_hooks.hpp"
#include "cave/ecs/world.hpp"

namespace cave {

class SessionInput;
class SessionGame;

class SessionAudio {
public:
    SessionAudio(const audio::AudioSettings& settings, std::vector<std::filesystem::path> sound_dirs);
    // Once per presented frame.
    void update(World& world, Entity head, const SessionInput* input, const SessionGame* game = nullptr);
    void render_until(double seconds) { engine_.render_until(seconds); }
    bool ok() const { return engine_.ok(); }
    const std::string& error() const { return engine_.error(); }
    std::string device_name() const { return engine_.device_name(); }
    const audio::AudioScene& scene() const { return scene_; }

private:
    audio::AudioEngine engine_;
    audio::AudioScene scene_;
    audio::ExtinguisherSound extinguisher_;
};

}  // namespace cave
