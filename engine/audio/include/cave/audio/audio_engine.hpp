#pragma once
// Spatial audio through OpenAL Soft: the device and context, the listener (the tracked
// head in the CAVE, the camera on a desktop), sound buffers, voices (playing sources, one
// shot or looped, spatial or not, streamed for long sounds) and a gain bus per category.
//
// The engine generates OpenAL Soft's configuration (output layout, HRTF, frequency, and
// the wave backend when the mix goes to a file) into a private file that ALSOFT_CONF
// names, before the library starts -- never a hand-edited ~/.alsoftrc. OpenAL Soft reads
// its configuration once per process, so one process has one output configuration.
//
// Failure is a state, not an exception: with no audio device (or no OpenAL at all) ok()
// is false, error() says why, and every call is a cheap no-op -- the game runs silent.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cave/core/math.hpp"

namespace cave::audio {

enum class SpeakerLayout : std::uint8_t { stereo, surround51 };
const char* to_string(SpeakerLayout l);
bool parse_speaker_layout(const std::string& text, SpeakerLayout& out);  // "stereo", "5.1"

enum class Bus : std::uint8_t { effects, voice, ambience };
inline constexpr int bus_count = 3;
bool parse_bus(const std::string& text, Bus& out);

struct AudioSettings {
    SpeakerLayout layout = SpeakerLayout::stereo;  // desktop: stereo; the CAVE: 5.1 (display config)
    bool hrtf = false;  // headphones
    int frequency = 48000;
    std::filesystem::path wave_file;  // not empty: the mix goes to this WAV (OpenAL Soft's wave backend)
    std::string device;  // a playback device name; empty: the default
    // With a wave_file: mix in lock-step with the simulation instead of in real time --
    // OpenAL Soft's loopback device renders exactly the samples render() asks for and the
    // engine writes them (a headless session renders faster or slower than real time, and
    // its sound must still be the session's own time). Without: the wave backend.
    bool lockstep = false;
};

// The alsoft.conf text the engine generates for the settings.
std::string openal_config_text(const AudioSettings& settings);

struct VoiceParams {
    float gain = 1.0f, pitch = 1.0f;
    bool loop = false;
    bool spatial = true;  // false: plays as is, relative to the listener
    float reference_distance = 1.0f;  // inverse distance clamped: gain = ref / (ref + rolloff (d - ref))
    float max_distance = 100.0f;
    float rolloff = 1.0f;
    float cone_inner_deg = 360.0f, cone_outer_deg = 360.0f, cone_outer_gain = 0.0f;  // directional sources
    Bus bus = Bus::effects;
};

using SoundId = std::uint32_t;  // 0: none
using VoiceId = std::uint32_t;  // 0: none

class AudioEngine {
public:
    explicit AudioEngine(const AudioSettings& settings);
    ~AudioEngine();
    AudioEngine(const AudioEngine&) = delete;
    AudioEngine& operator=(const AudioEngine&) = delete;

    bool ok() const;
    const std::string& error() const;
    std::string device_name() const;
    const AudioSettings& settings() const;

    // Sounds: a mono buffer for spatial voices (stereo files play non-spatially).
    SoundId add_sound(const std::string& name, std::span<const float> mono, int sample_rate);
    SoundId load_sound(const std::string& name, const std::filesystem::path& file);  // throws SoundFileError
    SoundId find_sound(const std::string& name) const;  // 0 when unknown

    VoiceId play(SoundId sound, const VoiceParams& params, vec3 position, vec3 direction = {0, 0, -1});
    // A long sound read from its file in chunks while it plays (ambience, music).
    VoiceId stream(const std::filesystem::path& file, const VoiceParams& params, vec3 position);
    void set_position(VoiceId v, vec3 position, vec3 direction = {0, 0, -1});
    void set_gain(VoiceId v, float gain);
    void set_pitch(VoiceId v, float pitch);
    void stop(VoiceId v);
    bool playing(VoiceId v) const;

    void set_listener(vec3 position, quat orientation);  // orientation: local -z forward, +y up
    void set_bus_gain(Bus bus, float gain);
    float bus_gain(Bus bus) const;

    // Refills streams, frees finished one-shot voices. Call once per frame.
    void update();
    // Lock-step output: mixes until `seconds` of output exist (no-op otherwise).
    void render_until(double seconds);
    double rendered_seconds() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace cave::audio
