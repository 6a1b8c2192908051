#include "cave/audio/audio_scene.hpp"

#include <algorithm>

#include "cave/audio/sound_file.hpp"
#include "cave/audio/sound_synth.hpp"
#include "cave/core/log.hpp"
#include "cave/scene/components.hpp"
#include "cave/scene/transform.hpp"

namespace cave::audio {

VoiceParams voice_params(const AudioSource& s) {
    VoiceParams p;
    p.gain = s.gain, p.pitch = s.pitch, p.loop = s.loop, p.spatial = s.spatial;
    p.reference_distance = s.reference_distance, p.max_distance = s.max_distance, p.rolloff = s.rolloff;
    p.cone_inner_deg = s.cone_inner_deg, p.cone_outer_deg = s.cone_outer_deg, p.cone_outer_gain = s.cone_outer_gain;
    if (!parse_bus(s.bus, p.bus)) p.bus = Bus::effects;
    return p;
}

AudioScene::AudioScene(AudioEngine& engine, std::vector<std::filesystem::path> sound_dirs) : engine_(engine), sound_dirs_(std::move(sound_dirs)) {}

std::filesystem::path AudioScene::file_of(const std::string& clip) const {
    std::error_code ec;
    for (const auto& dir : sound_dirs_)
        if (std::filesystem::is_regular_file(dir / (clip + ".wav"), ec)) return dir / (clip + ".wav");
    return {};
}

SoundId AudioScene::sound(const std::string& clip) {
    if (SoundId id = engine_.find_sound(clip)) return id;
    if (!engine_.ok()) return 0;
    const std::filesystem::path file = file_of(clip);
    if (!file.empty()) {
        try {
            return engine_.load_sound(clip, file);
        } catch (const SoundFileError& e) {
            log_warn("audio", "{}; using the built-in sound", e.what());
        }
    }
    if (const auto s = game_sound(clip)) return engine_.add_sound(clip, s->samples, s->sample_rate);
    if (std::find(missing_.begin(), missing_.end(), clip) == missing_.end()) {
        log_warn("audio", "no sound '{}' (no {}.wav in the sound folders, no built-in one); its sources stay silent", clip, clip);
        missing_.push_back(clip);
    }
    return 0;
}

VoiceId AudioScene::voice_of(Entity e) const {
    const auto it = voices_.find(e);
    return it == voices_.end() ? 0 : it->second;
}

void AudioScene::sync(World& world) {
    if (!engine_.ok()) return;
    // Sources that went away (entity destroyed, component removed) stop.
    for (auto it = voices_.begin(); it != voices_.end();) {
        if (!world.alive(it->first) || !world.has<AudioSource>(it->first)) {
            engine_.stop(it->second);
            it = voices_.erase(it);
        } else {
            ++it;
        }
    }
    world.view<AudioSource, Transform>().each([&](Entity e, AudioSource& a, Transform& t) {
        const mat4& m = t.world_matrix();
        const vec3 position(m[3]);
        const vec3 forward = glm::length(vec3(m[2])) > 0 ? -glm::normalize(vec3(m[2])) : vec3(0, 0, -1);
        const auto it = voices_.find(e);
        if (it == voices_.end()) {
            if (!a.play_on_start) return;
            VoiceId v = 0;
            if (a.stream) {
                try {
                    const std::filesystem::path file = file_of(a.clip);
                    if (file.empty()) throw SoundFileError("no " + a.clip + ".wav in the sound folders");
                    v = engine_.stream(file, voice_params(a), position);
                } catch (const SoundFileError& err) {
                    log_warn("audio", "{}: cannot stream ({}); playing from memory", a.clip, err.what());
                }
            }
            if (!v) v = engine_.play(sound(a.clip), voice_params(a), position, forward);
            voices_[e] = v;  // 0 too: a missing clip is not retried every frame
            return;
        }
        engine_.set_position(it->second, position, forward);
    });
    engine_.update();
}

}  // namespace cave::audio
