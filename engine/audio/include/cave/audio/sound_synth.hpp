#pragma once
// The game's sounds, synthesised from a seed (no downloaded assets): mono float samples
// in [-1, 1], peak-normalised below full scale so nothing clips. `cave make-sounds`
// writes them to content/sounds/ as WAV; the build does so into build/content/sounds.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cave::audio {

struct SynthSound {
    std::string name;  // the clip name scenes use ("fire_crackle_high")
    int sample_rate = 48000;
    std::vector<float> samples;
    bool loopable = false;  // starts and ends without a click, for looping sources
    std::string description;
};

// Fire crackle: a low rumble bed plus random crackles (sharp decaying bursts); intensity in
// [0, 1] raises the crackle density (2 to 40 per second), their brightness and the bed's level.
SynthSound fire_crackle(float intensity, double seconds, std::uint64_t seed);
// Powder/CO2 discharge: broadband noise, high-passed, a short attack, looped while squeezed.
SynthSound extinguisher_hiss(double seconds, std::uint64_t seed);
// A smoke alarm's temporal-three pattern (ISO 8201): three 0.5 s beeps of 3.1 kHz with
// 0.5 s gaps, then 1.5 s of silence -- one 4 s cycle.
SynthSound smoke_alarm();
// Crowd murmur: many overlapping "syllables" of band-passed noise with speech-like envelopes.
SynthSound crowd_murmur(double seconds, std::uint64_t seed);
SynthSound footstep(std::uint64_t seed);
SynthSound door(std::uint64_t seed);  // a creak, then the latch

// Everything the game uses, with their names.
std::vector<SynthSound> game_sounds(std::uint64_t seed = 1);
// One of them by name (only that one is synthesised); nullopt for an unknown name.
std::optional<SynthSound> game_sound(const std::string& name, std::uint64_t seed = 1);

// Measurements the tests and the tool report.
double rms_dbfs(const std::vector<float>& samples);
float peak(const std::vector<float>& samples);

}  // namespace cave::audio
