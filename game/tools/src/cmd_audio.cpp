// cave make-sounds: the game's sounds, synthesised, as WAV files (the build writes them to
// build/content/sounds). cave audio-check: a test tone at a position through the engine's
// OpenAL Soft output -- a speaker check for a CAVE, and what the audio tests measure.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cave/audio/audio_engine.hpp"
#include "cave/audio/sound_file.hpp"
#include "cave/audio/sound_synth.hpp"
#include "cave/core/config.hpp"
#include "cave/options/args.hpp"
#include "cave/tools/tool_commands.hpp"

namespace cave {

namespace {

constexpr const char* make_sounds_usage = R"(usage: cave make-sounds --out DIR [--seed N] [--json]

Synthesises the game's sounds (no downloaded assets) and writes them as 16-bit WAV files:
fire_crackle_low, fire_crackle_high (crackle density and brightness follow the fire's
intensity), extinguisher_hiss, smoke_alarm (temporal-three, 3.1 kHz), crowd_murmur,
footstep, door. Prints each one's duration, RMS level and peak.

options:
  --out DIR    where the .wav files go (created)
  --seed N     the synthesis seed (default 1)
  --json       print the summary as JSON
  -h, --help   this text
)";

constexpr const char* audio_check_usage = R"(usage: cave audio-check [options]

Plays a test tone (or a named sound) at a position around a listener standing at the
origin, through OpenAL Soft with the engine's generated configuration, and reports what it
opened. With --wav the mix goes to a WAV file through OpenAL Soft's wave backend (what the
tests measure); without it, to the sound card -- a speaker check for the CAVE's 5.1 set.

options:
  --layout L        stereo (default) or 5.1
  --hrtf            binaural rendering for headphones
  --wav FILE        mix into FILE instead of a sound card
  --device NAME     a playback device by name (default: the default one)
  --source X,Y,Z    where the sound is, metres (default 0,0,-2: in front); the listener
                    looks along -z with +y up, as the engine's head does
  --head-yaw DEG    turn the listener's head left by DEG degrees (right when negative)
  --sound NAME      a generated sound instead of the tone (fire_crackle_high, door, ...)
  --tone HZ         the test tone's frequency (default 500)
  --seconds S       how long it plays (default 1)
  --rolloff R       distance attenuation: gain = 1 / (1 + R (d - 1)) beyond 1 m (default 1)
  --stream          stream the sound from a WAV file (written beside --wav, or in the
                    temporary folder) instead of playing it from memory
  --bus B           effects (default), voice or ambience
  --bus-gain G      that bus's gain (default 1)
  --json            print what was opened as JSON
  -h, --help        this text
exit status: 0 played (or, with no device, nothing to play on: see the message), 1 no audio
output could be opened, 2 usage error.
)";

vec3 parse_vec3(const cli::Args& args, const std::string& name, vec3 fallback) {
    const auto list = args.number_list(name, -1e4, 1e4);
    if (!list) return fallback;
    if (list->size() != 3) throw cli::UsageError("--" + name + " expects X,Y,Z");
    return {static_cast<float>((*list)[0]), static_cast<float>((*list)[1]), static_cast<float>((*list)[2])};
}

}  // namespace

int cmd_make_sounds(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"out", "seed"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << make_sounds_usage;
        return 0;
    }
    const auto out = args.value("out");
    if (!out) throw cli::UsageError("--out DIR is required");
    const auto seed = static_cast<std::uint64_t>(args.integer_or("seed", 1, 0, 1LL << 62));
    std::filesystem::create_directories(*out);
    Json summary = Json::array();
    for (const audio::SynthSound& s : audio::game_sounds(seed)) {
        const auto file = std::filesystem::path(*out) / (s.name + ".wav");
        audio::write_wav16(file, s.sample_rate, 1, s.samples);
        const double seconds = static_cast<double>(s.samples.size()) / s.sample_rate;
        summary.push_back({{"name", s.name},
                           {"file", file.string()},
                           {"seconds", seconds},
                           {"rms_dbfs", audio::rms_dbfs(s.samples)},
                           {"peak", audio::peak(s.samples)},
                           {"loopable", s.loopable},
                           {"description", s.description}});
        if (!args.flag("json"))
            std::printf("  %-20s %5.2f s  RMS %6.1f dBFS  peak %.2f  %s\n", s.name.c_str(), seconds, audio::rms_dbfs(s.samples),
                        static_cast<double>(audio::peak(s.samples)), s.description.c_str());
    }
    if (args.flag("json")) std::cout << summary.dump(2) << "\n";
    return 0;
}

int cmd_audio_check(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"layout", "wav", "device", "source", "head-yaw", "sound", "tone", "seconds", "rolloff", "bus", "bus-gain"},
                                {"help", "hrtf", "json", "stream"},
                                0});
    if (args.flag("help")) {
        std::cout << audio_check_usage;
        return 0;
    }
    audio::AudioSettings settings;
    const std::string layout = args.value_or("layout", "stereo");
    if (!audio::parse_speaker_layout(layout, settings.layout)) throw cli::UsageError("--layout expects stereo or 5.1, got '" + layout + "'");
    settings.hrtf = args.flag("hrtf");
    if (auto w = args.value("wav")) settings.wave_file = *w;
    settings.device = args.value_or("device", "");
    const vec3 source = parse_vec3(args, "source", {0, 0, -2});
    const double yaw = args.number_or("head-yaw", 0.0, -360.0, 360.0);
    const double seconds = args.number_or("seconds", 1.0, 0.05, 600.0);
    const double tone = args.number_or("tone", 500.0, 20.0, 20000.0);
    const float rolloff = static_cast<float>(args.number_or("rolloff", 1.0, 0.0, 100.0));

    audio::AudioEngine engine(settings);
    Json report = {{"device", engine.device_name()},
                   {"layout", audio::to_string(settings.layout)},
                   {"hrtf", settings.hrtf},
                   {"wav", settings.wave_file.string()},
                   {"ok", engine.ok()},
                   {"error", engine.error()}};
    if (!engine.ok()) {
        std::cerr << "cave audio-check: " << engine.error() << "\n";
        if (args.flag("json")) std::cout << report.dump(2) << "\n";
        return 1;
    }
    std::vector<float> samples;
    if (auto name = args.value("sound")) {
        if (auto s = audio::game_sound(*name)) samples = std::move(s->samples);
        if (samples.empty()) throw cli::UsageError("--sound: no sound '" + *name + "' (cave make-sounds lists them)");
    } else {
        samples.resize(48000);  // one second: a whole number of periods for the default tone
        for (std::size_t i = 0; i < samples.size(); ++i)
            samples[i] = 0.5f * static_cast<float>(std::sin(6.283185307179586 * tone * static_cast<double>(i) / 48000.0));
    }
    engine.set_listener({0, 0, 0}, glm::angleAxis(static_cast<float>(glm::radians(yaw)), vec3(0, 1, 0)));
    audio::VoiceParams p;
    p.loop = true;
    p.rolloff = rolloff;
    p.max_distance = 1000.0f;
    const std::string bus = args.value_or("bus", "effects");
    if (!audio::parse_bus(bus, p.bus)) throw cli::UsageError("--bus expects effects, voice or ambience, got '" + bus + "'");
    engine.set_bus_gain(p.bus, static_cast<float>(args.number_or("bus-gain", 1.0, 0.0, 10.0)));
    if (args.flag("stream")) {
        const auto dir =
            settings.wave_file.empty() ? std::filesystem::temp_directory_path() : std::filesystem::absolute(settings.wave_file).parent_path();
        const auto file = dir / "audio-check-stream.wav";
        audio::write_wav16(file, 48000, 1, samples);
        engine.stream(file, p, source);
    } else {
        engine.play(engine.add_sound("check", samples, 48000), p, source);
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        engine.update();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (args.flag("json")) std::cout << report.dump(2) << "\n";
    else
        std::printf("cave audio-check: played %.2f s at (%.2f, %.2f, %.2f) on %s (%s%s)%s%s\n", seconds, static_cast<double>(source.x),
                    static_cast<double>(source.y), static_cast<double>(source.z), engine.device_name().c_str(), audio::to_string(settings.layout),
                    settings.hrtf ? ", HRTF" : "", settings.wave_file.empty() ? "" : " into ", settings.wave_file.string().c_str());
    return 0;
}

}  // namespace cave
