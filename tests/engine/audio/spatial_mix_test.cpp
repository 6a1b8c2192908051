// Real mixing through OpenAL Soft's wave backend: `cave audio-check` plays a tone at a
// position into a WAV file (one process per output configuration: OpenAL Soft reads its
// configuration once per process), and the test measures each channel's energy.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sys/wait.h>

#include "cave/audio/sound_file.hpp"
#include "test_paths.hpp"

using namespace cave::audio;

namespace {

struct Mix {
    int channels = 0;
    std::vector<double> db;  // per channel, energy in dB
};

// Runs the program and measures the file; the first 0.15 s (the device starting) skipped.
Mix mix(const std::string& name, const std::string& options) {
    const auto file = cave::test::output_dir("spatial_mix_" + name) / "out.wav";
    const std::string seconds = options.find("--seconds") == std::string::npos ? " --seconds 0.6" : "";
    std::string cmd = CAVE_BINARY " audio-check";  // appended in steps: GCC 12's -Warray-bounds false positive (bug 105329)
    cmd += seconds + " --wav " + file.string() + " " + options + " >/dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    const PcmData d = read_sound(file);
    Mix m;
    m.channels = d.channels;
    for (int c = 0; c < d.channels; ++c) {
        const std::vector<float> s = d.channel(c, 0.15);
        double sum = 0;
        for (float v : s) sum += static_cast<double>(v) * static_cast<double>(v);
        m.db.push_back(sum > 0 ? 10.0 * std::log10(sum / static_cast<double>(s.size())) : -300.0);
    }
    return m;
}

// 5.1 in the WAV's order: front left, front right, centre, LFE, surround left, surround right.
double front(const Mix& m) { return 10.0 * std::log10(std::pow(10.0, m.db[0] / 10) + std::pow(10.0, m.db[1] / 10) + std::pow(10.0, m.db[2] / 10)); }
double surround(const Mix& m) { return 10.0 * std::log10(std::pow(10.0, m.db[4] / 10) + std::pow(10.0, m.db[5] / 10)); }

}  // namespace

TEST(SpatialMix, StereoASourceToTheLeftIsLouderOnTheLeft) {
    const Mix m = mix("stereo_left", "--layout stereo --source -3,0,0");
    ASSERT_EQ(m.channels, 2);
    EXPECT_GE(m.db[0] - m.db[1], 10.0) << m.db[0] << " vs " << m.db[1];
    std::printf("stereo, source 3 m left: left - right = %.1f dB\n", m.db[0] - m.db[1]);
    // Turning the head 90 degrees left puts the source in front: both sides alike.
    const Mix turned = mix("stereo_turned", "--layout stereo --source -3,0,0 --head-yaw 90");
    EXPECT_LT(std::fabs(turned.db[0] - turned.db[1]), 3.0) << turned.db[0] << " vs " << turned.db[1];
    std::printf("stereo, head turned 90 deg to it: left - right = %.1f dB\n", turned.db[0] - turned.db[1]);
}

TEST(SpatialMix, SurroundBehindGoesToTheSurroundsInFrontToTheFronts) {
    const Mix behind = mix("51_behind", "--layout 5.1 --source 0,0,3");
    ASSERT_EQ(behind.channels, 6);
    EXPECT_GT(surround(behind), front(behind) + 6.0);
    const Mix ahead = mix("51_front", "--layout 5.1 --source 0,0,-3");
    EXPECT_GT(front(ahead), surround(ahead) + 6.0);
    // A source to the left, the tracked head turned 90 degrees right: now it is behind.
    const Mix left = mix("51_left_turned", "--layout 5.1 --source -3,0,0 --head-yaw -90");
    EXPECT_GT(surround(left), front(left) + 6.0);
    std::printf("5.1 surround - front: behind %.1f dB, in front %.1f dB, left with the head turned right %.1f dB\n", surround(behind) - front(behind),
                surround(ahead) - front(ahead), surround(left) - front(left));
}

TEST(SpatialMix, GainFollowsTheDistanceModelWithinOneDecibel) {
    // Inverse distance, clamped, reference 1 m, rolloff 1: -20 log10(d) dB.
    const Mix at1 = mix("distance_1", "--layout stereo --source 0,0,-1");
    for (const double d : {2.0, 4.0, 8.0}) {
        const Mix m = mix("distance_" + std::to_string(static_cast<int>(d)), "--layout stereo --source 0,0," + std::to_string(-d));
        const double measured = (m.db[0] + m.db[1]) / 2 - (at1.db[0] + at1.db[1]) / 2;
        EXPECT_NEAR(measured, -20.0 * std::log10(d), 1.0) << "at " << d << " m";
        std::printf("distance %.0f m: %.2f dB (model %.2f dB)\n", d, measured, -20.0 * std::log10(d));
    }
}

TEST(SpatialMix, HrtfHearsWithBothEars) {
    const Mix m = mix("hrtf_left", "--layout stereo --hrtf --source -3,0,0");
    ASSERT_EQ(m.channels, 2);
    EXPECT_GT(m.db[1], -60.0);  // binaural: the far ear hears it too ...
    EXPECT_GT(m.db[0] - m.db[1], 2.0);  // ... through the head's shadow
    std::printf("HRTF, source 3 m left: left - right = %.1f dB\n", m.db[0] - m.db[1]);
}

TEST(SpatialMix, StreamedSoundsAndBusGains) {
    // A 1 s tone streamed in 250 ms buffers for longer than the queue holds: it rewinds and
    // keeps its level; a bus at half gain is 6 dB down.
    const Mix memory = mix("from_memory", "--source 0,0,-1");
    const Mix streamed = mix("streamed", "--source 0,0,-1 --stream --seconds 1.6");
    EXPECT_NEAR(streamed.db[0], memory.db[0], 0.5);
    const Mix half = mix("bus_half", "--source 0,0,-1 --bus ambience --bus-gain 0.5");
    EXPECT_NEAR(half.db[0] - memory.db[0], -6.02, 0.5);
}

TEST(SpatialMix, NoAudioDeviceIsAClearMessage) {
    const std::string cmd = CAVE_BINARY " audio-check --device 'no such card' 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_TRUE(p);
    char buf[512] = {};
    const std::size_t n = std::fread(buf, 1, sizeof buf - 1, p);
    const int status = pclose(p);
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_NE(std::string(buf, n).find("audio device 'no such card' could not be opened"), std::string::npos) << buf;
}
