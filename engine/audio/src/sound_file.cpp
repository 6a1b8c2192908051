#include "cave/audio/sound_file.hpp"

#include <sndfile.h>

namespace cave::audio {

std::vector<float> PcmData::channel(int c, double from_seconds) const {
    std::vector<float> out;
    const std::size_t first = static_cast<std::size_t>(from_seconds * sample_rate);
    for (std::size_t f = first; f < frames(); ++f) out.push_back(samples[f * static_cast<std::size_t>(channels) + static_cast<std::size_t>(c)]);
    return out;
}

PcmData read_sound(const std::filesystem::path& path) {
    SF_INFO info{};
    SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
    if (!f) throw SoundFileError(path.string() + ": cannot read as a sound file (" + sf_strerror(nullptr) + ")");
    PcmData d;
    d.sample_rate = info.samplerate;
    d.channels = info.channels;
    if (info.frames < 0 || info.channels <= 0 || info.frames > (1LL << 31)) {
        sf_close(f);
        throw SoundFileError(path.string() + ": implausible size (" + std::to_string(info.frames) + " frames)");
    }
    d.samples.resize(static_cast<std::size_t>(info.frames) * static_cast<std::size_t>(info.channels));
    const sf_count_t got = sf_readf_float(f, d.samples.data(), info.frames);
    sf_close(f);
    d.samples.resize(static_cast<std::size_t>(got) * static_cast<std::size_t>(info.channels));
    return d;
}

void write_wav16(const std::filesystem::path& path, int sample_rate, int channels, const std::vector<float>& interleaved) {
    SF_INFO info{};
    info.samplerate = sample_rate;
    info.channels = channels;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
    if (!f) throw SoundFileError(path.string() + ": cannot write (" + sf_strerror(nullptr) + ")");
    const sf_count_t n = static_cast<sf_count_t>(interleaved.size() / static_cast<std::size_t>(channels));
    const sf_count_t wrote = sf_writef_float(f, interleaved.data(), n);
    sf_close(f);
    if (wrote != n) throw SoundFileError(path.string() + ": short write");
}

}  // namespace cave::audio
