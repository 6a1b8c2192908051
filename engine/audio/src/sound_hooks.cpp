#include "cave/audio/sound_hooks.hpp"

#include <algorithm>
#include <cmath>

namespace cave::audio {

FireMix fire_mix(float intensity) {
    const float i = std::clamp(intensity, 0.0f, 1.0f);
    // Equal-power cross-fade from the sparse crackle to the dense one, overall level
    // rising with the fire (a small fire is quiet, not just sparse).
    const float level = std::sqrt(i);
    const float x = i * 1.5707963f;
    return {level * std::cos(x), level * std::sin(x)};
}

namespace {
VoiceParams looped(float reference_distance) {
    VoiceParams p;
    p.loop = true;
    p.gain = 0.0f;
    p.reference_distance = reference_distance;
    return p;
}
}  // namespace

FireSound::FireSound(AudioEngine& engine, AudioScene& sounds, vec3 position) : engine_(engine) {
    low_ = engine_.play(sounds.sound("fire_crackle_low"), looped(1.5f), position);
    high_ = engine_.play(sounds.sound("fire_crackle_high"), looped(1.5f), position);
}

FireSound::~FireSound() {
    engine_.stop(low_);
    engine_.stop(high_);
}

void FireSound::set_intensity(float intensity) {
    const FireMix m = fire_mix(intensity);
    engine_.set_gain(low_, m.low_gain);
    engine_.set_gain(high_, m.high_gain);
}

void FireSound::set_position(vec3 position) {
    engine_.set_position(low_, position);
    engine_.set_position(high_, position);
}

ExtinguisherSound::~ExtinguisherSound() { engine_.stop(voice_); }

void ExtinguisherSound::update(bool squeezed, float agent_left, vec3 nozzle, vec3 direction) {
    const float left = std::clamp(agent_left, 0.0f, 1.0f);
    if (!squeezed || left <= 0.0f) {
        engine_.stop(voice_);
        voice_ = 0;
        return;
    }
    if (!voice_) {
        VoiceParams p;
        p.loop = true;
        p.reference_distance = 0.5f;
        voice_ = engine_.play(sounds_.sound("extinguisher_hiss"), p, nozzle, direction);
    }
    engine_.set_position(voice_, nozzle, direction);
    // The last fifth of the charge sputters out: quieter and lower.
    const float strength = std::min(1.0f, left * 5.0f);
    engine_.set_gain(voice_, 0.8f * strength);
    engine_.set_pitch(voice_, 0.8f + 0.2f * strength);
}

CrowdMix crowd_mix(float loudness, float mean_fear) {
    const float l = std::clamp(loudness, 0.0f, 1.0f), f = std::clamp(mean_fear, 0.0f, 1.0f);
    return {l * (0.6f + 0.4f * f), 1.0f + 0.25f * f};  // frightened voices are louder and higher
}

CrowdSound::CrowdSound(AudioEngine& engine, AudioScene& sounds, vec3 position) : engine_(engine) {
    VoiceParams p = looped(3.0f);
    p.bus = Bus::ambience;
    voice_ = engine_.play(sounds.sound("crowd_murmur"), p, position);
}

CrowdSound::~CrowdSound() { engine_.stop(voice_); }

void CrowdSound::set_mix(float loudness, float mean_fear) {
    const CrowdMix m = crowd_mix(loudness, mean_fear);
    engine_.set_gain(voice_, m.gain);
    engine_.set_pitch(voice_, m.pitch);
}

void CrowdSound::set_position(vec3 position) { engine_.set_position(voice_, position); }

VoiceId start_alarm(AudioEngine& engine, AudioScene& sounds, vec3 position) {
    VoiceParams p;
    p.loop = true;
    p.reference_distance = 2.0f;
    return engine.play(sounds.sound("smoke_alarm"), p, position);
}

VoiceId play_at(AudioEngine& engine, AudioScene& sounds, const std::string& clip, vec3 position, float gain) {
    VoiceParams p;
    p.gain = gain;
    return engine.play(sounds.sound(clip), p, position);
}

}  // namespace cave::audio
