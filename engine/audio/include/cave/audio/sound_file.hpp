#pragma once
// WAV files through libsndfile: the generated sounds are written with it, sound buffers
// are loaded with it, and the tests read OpenAL Soft's wave-backend output with it.
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace cave::audio {

class SoundFileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct PcmData {
    int sample_rate = 0;
    int channels = 0;
    std::vector<float> samples;  // interleaved, [-1, 1]
    std::size_t frames() const { return channels ? samples.size() / static_cast<std::size_t>(channels) : 0; }
    // One channel's samples from `from_seconds` on.
    std::vector<float> channel(int c, double from_seconds = 0.0) const;
};

// Throws SoundFileError naming the file.
PcmData read_sound(const std::filesystem::path& path);
void write_wav16(const std::filesystem::path& path, int sample_rate, int channels, const std::vector<float>& interleaved);

}  // namespace cave::audio
