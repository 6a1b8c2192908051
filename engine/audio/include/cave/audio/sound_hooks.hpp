#pragma once
// What the game drives its sounds with (the game issue wires them to fires, the
// extinguisher, the building and the crowd): each hook owns its voices and maps the
// game's quantities to gains and pitches with a pure function the tests check.
#include "cave/audio/audio_engine.hpp"
#include "cave/audio/audio_scene.hpp"

namespace cave::audio {

// A fire: the low and high crackles cross-faded by intensity; louder as it grows.
struct FireMix {
    float low_gain, high_gain;
};
FireMix fire_mix(float intensity);  // intensity in [0, 1]; 0 is silent

class FireSound {
public:
    FireSound(AudioEngine& engine, AudioScene& sounds, vec3 position);
    ~FireSound();
    FireSound(const FireSound&) = delete;
    FireSound& operator=(const FireSound&) = delete;
    void set_intensity(float intensity);
    void set_position(vec3 position);

private:
    AudioEngine& engine_;
    VoiceId low_ = 0, high_ = 0;
};

// The extinguisher: hiss at the nozzle while the lever is squeezed and agent remains.
class ExtinguisherSound {
public:
    ExtinguisherSound(AudioEngine& engine, AudioScene& sounds) : engine_(engine), sounds_(sounds) {}
    ~ExtinguisherSound();
    ExtinguisherSound(const ExtinguisherSound&) = delete;
    ExtinguisherSound& operator=(const ExtinguisherSound&) = delete;
    // `agent_left` in [0, 1]: the jet weakens (quieter, lower) as the extinguisher empties.
    void update(bool squeezed, float agent_left, vec3 nozzle, vec3 direction);
    bool hissing() const { return voice_ != 0; }

private:
    AudioEngine& engine_;
    AudioScene& sounds_;
    VoiceId voice_ = 0;
};

// The crowd: murmur whose loudness follows how many people there are (0..1 of the
// scenario's crowd) and whose pitch and level rise with their mean fear (0..1).
struct CrowdMix {
    float gain, pitch;
};
CrowdMix crowd_mix(float loudness, float mean_fear);

class CrowdSound {
public:
    CrowdSound(AudioEngine& engine, AudioScene& sounds, vec3 position);
    ~CrowdSound();
    CrowdSound(const CrowdSound&) = delete;
    CrowdSound& operator=(const CrowdSound&) = delete;
    void set_mix(float loudness, float mean_fear);
    void set_position(vec3 position);

private:
    AudioEngine& engine_;
    VoiceId voice_ = 0;
};

// The building's smoke alarm (looped until stopped), doors and footsteps (one-shots).
VoiceId start_alarm(AudioEngine& engine, AudioScene& sounds, vec3 position);
VoiceId play_at(AudioEngine& engine, AudioScene& sounds, const std::string& clip, vec3 position, float gain = 1.0f);

}  // namespace cave::audio
