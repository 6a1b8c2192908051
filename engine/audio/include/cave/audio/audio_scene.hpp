#pragma once
// Plays a world's AudioSource components: each entity's clip is found (<clip>.wav in the
// sound folders, else the built-in synthesised sound of that name), started when the
// component has play_on_start, moved with the entity's world transform every frame, and
// stopped when the component or the entity goes. The listener is set by the caller (the
// tracked head in the CAVE, the camera on a desktop).
#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "cave/audio/audio_engine.hpp"
#include "cave/ecs/world.hpp"
#include "cave/scene/components.hpp"

namespace cave::audio {

class AudioScene {
public:
    // `sound_dirs`: where <clip>.wav files are looked for, first match wins.
    AudioScene(AudioEngine& engine, std::vector<std::filesystem::path> sound_dirs);
    void sync(World& world);
    // A clip by name (loaded or synthesised once); 0 when there is no such sound.
    SoundId sound(const std::string& clip);
    VoiceId voice_of(Entity e) const;
    std::size_t voices() const { return voices_.size(); }
    const std::vector<std::string>& missing_clips() const { return missing_; }

private:
    AudioEngine& engine_;
    std::vector<std::filesystem::path> sound_dirs_;
    std::filesystem::path file_of(const std::string& clip) const;  // empty when no folder has it
    std::unordered_map<Entity, VoiceId> voices_;
    std::vector<std::string> missing_;
};

VoiceParams voice_params(const AudioSource& source);

}  // namespace cave::audio
