// The generated sounds: intended durations, levels, no clipping, clean loop seams, and the
// crackle's character following the fire's intensity; the WAV files round-trip.
#include <gtest/gtest.h>

#include <cmath>

#include "cave/audio/audio_engine.hpp"
#include "cave/audio/sound_file.hpp"
#include "cave/audio/sound_hooks.hpp"
#include "cave/audio/sound_synth.hpp"
#include "test_paths.hpp"

using namespace cave::audio;

namespace {
// Crackles per second: upward crossings of a threshold by the sample-to-sample difference.
int transients_per_second(const SynthSound& s) {
    int n = 0;
    bool above = false;
    for (std::size_t i = 1; i < s.samples.size(); ++i) {
        const bool a = std::fabs(s.samples[i] - s.samples[i - 1]) > 0.12f;
        if (a && !above) ++n;
        above = a;
    }
    return static_cast<int>(n / (static_cast<double>(s.samples.size()) / s.sample_rate));
}
}  // namespace

TEST(SoundSynth, EveryGameSoundHasItsDurationLevelAndNoClipping) {
    struct Expect {
        const char* name;
        double seconds, min_rms, max_rms;
    };
    const Expect expected[] = {{"fire_crackle_low", 4.0, -40, -20},
                               {"fire_crackle_high", 4.0, -30, -12},
                               {"extinguisher_hiss", 2.0, -20, -6},
                               {"smoke_alarm", 4.0, -14, -4},
                               {"crowd_murmur", 6.0, -32, -14},
                               {"footstep", 0.25, -30, -12},
                               {"door", 1.2, -36, -15}};
    const auto sounds = game_sounds();
    ASSERT_EQ(sounds.size(), std::size(expected));
    for (std::size_t i = 0; i < sounds.size(); ++i) {
        SCOPED_TRACE(sounds[i].name);
        EXPECT_EQ(sounds[i].name, expected[i].name);
        EXPECT_NEAR(static_cast<double>(sounds[i].samples.size()) / sounds[i].sample_rate, expected[i].seconds, 1e-3);
        EXPECT_GE(rms_dbfs(sounds[i].samples), expected[i].min_rms);
        EXPECT_LE(rms_dbfs(sounds[i].samples), expected[i].max_rms);
        EXPECT_LT(peak(sounds[i].samples), 0.95f);  // headroom: never clips
        EXPECT_GT(peak(sounds[i].samples), 0.3f);
        if (sounds[i].loopable) {  // the seam: both ends near silence, no click when looping
            EXPECT_LT(std::fabs(sounds[i].samples.front()), 0.01f);
            EXPECT_LT(std::fabs(sounds[i].samples.back()), 0.01f);
        }
    }
}

TEST(SoundSynth, CrackleFollowsTheFiresIntensity) {
    const SynthSound low = fire_crackle(0.1f, 4.0, 3), high = fire_crackle(1.0f, 4.0, 3);
    EXPECT_GT(rms_dbfs(high.samples), rms_dbfs(low.samples) + 4.0);
    EXPECT_GT(transients_per_second(high), 2 * transients_per_second(low));
    // The same seed gives the same sound.
    EXPECT_EQ(fire_crackle(0.5f, 1.0, 9).samples, fire_crackle(0.5f, 1.0, 9).samples);
}

TEST(SoundSynth, TheAlarmBeepsInTheTemporalThreePattern) {
    const SynthSound a = smoke_alarm();
    const auto level = [&](double from, double to) {
        std::vector<float> part(a.samples.begin() + static_cast<long>(from * a.sample_rate),
                                a.samples.begin() + static_cast<long>(to * a.sample_rate));
        return rms_dbfs(part);
    };
    for (int beep = 0; beep < 3; ++beep) {
        EXPECT_GT(level(beep + 0.05, beep + 0.45), -12.0);  // on
        EXPECT_LT(level(beep + 0.55, beep + 0.95), -100.0);  // off
    }
    EXPECT_LT(level(2.55, 3.95), -100.0);  // the long pause
}

TEST(SoundFile, WavRoundTripAndBadFilesNameThemselves) {
    const auto dir = cave::test::output_dir("sound_file");
    const SynthSound s = footstep(1);
    write_wav16(dir / "step.wav", s.sample_rate, 1, s.samples);
    const PcmData d = read_sound(dir / "step.wav");
    EXPECT_EQ(d.sample_rate, 48000);
    EXPECT_EQ(d.channels, 1);
    ASSERT_EQ(d.frames(), s.samples.size());
    for (std::size_t i = 0; i < s.samples.size(); i += 97) EXPECT_NEAR(d.samples[i], s.samples[i], 1.0f / 16384);
    try {
        read_sound(cave::test::content("scenes/demo.json"));
        FAIL();
    } catch (const SoundFileError& e) {
        EXPECT_NE(std::string(e.what()).find("demo.json"), std::string::npos);
    }
}

TEST(AudioEngine, NoDeviceIsAClearStateAndEveryCallANoOp) {
    AudioSettings settings;
    settings.device = "no such sound card";
    AudioEngine engine(settings);
    EXPECT_FALSE(engine.ok());
    EXPECT_EQ(engine.error(), "audio device 'no such sound card' could not be opened");
    const std::vector<float> tone(480, 0.1f);
    EXPECT_EQ(engine.add_sound("tone", tone, 48000), 0u);
    EXPECT_EQ(engine.play(1, {}, {0, 0, 0}), 0u);
    engine.set_listener({0, 1, 0}, {1, 0, 0, 0});
    engine.update();
    EXPECT_FALSE(engine.playing(1));
}

TEST(AudioEngine, TheGeneratedOpenAlConfig) {
    AudioSettings s;
    s.layout = SpeakerLayout::surround51;
    s.wave_file = "/tmp/x.wav";
    const std::string c = openal_config_text(s);
    EXPECT_NE(c.find("channels = surround51"), std::string::npos);
    EXPECT_NE(c.find("drivers = wave"), std::string::npos);
    EXPECT_NE(c.find("file = /tmp/x.wav"), std::string::npos);
    s.wave_file.clear();
    s.hrtf = true;
    s.layout = SpeakerLayout::stereo;
    EXPECT_EQ(openal_config_text(s).find("drivers"), std::string::npos);
    EXPECT_NE(openal_config_text(s).find("hrtf = true"), std::string::npos);
}

TEST(SoundHooks, FireAndCrowdMixesFollowTheGame) {
    EXPECT_FLOAT_EQ(fire_mix(0.0f).low_gain + fire_mix(0.0f).high_gain, 0.0f);  // no fire, no sound
    const FireMix small = fire_mix(0.2f), big = fire_mix(0.9f);
    EXPECT_GT(small.low_gain, small.high_gain);  // a small fire: sparse crackle
    EXPECT_GT(big.high_gain, big.low_gain);  // a big one: dense crackle
    const auto power = [](FireMix m) { return m.low_gain * m.low_gain + m.high_gain * m.high_gain; };
    EXPECT_GT(power(big), power(small));  // and louder
    EXPECT_NEAR(power(fire_mix(0.5f)), 0.5f, 1e-5f);  // equal power: level^2 = intensity
    const CrowdMix calm = crowd_mix(1.0f, 0.0f), panic = crowd_mix(1.0f, 1.0f);
    EXPECT_GT(panic.gain, calm.gain);
    EXPECT_GT(panic.pitch, calm.pitch);
    EXPECT_FLOAT_EQ(calm.pitch, 1.0f);
    EXPECT_FLOAT_EQ(crowd_mix(0.0f, 1.0f).gain, 0.0f);  // nobody there
}
