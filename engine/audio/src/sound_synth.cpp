#include "cave/audio/sound_synth.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/rng.hpp"

namespace cave::audio {

namespace {

constexpr double two_pi = 6.28318530717958647692;
constexpr int rate = 48000;

std::size_t frames(double seconds) { return static_cast<std::size_t>(seconds * rate); }

// One-pole low-pass, the building block of the noise colours.
struct OnePole {
    double a, y = 0;
    explicit OnePole(double cutoff_hz) : a(1.0 - std::exp(-two_pi * cutoff_hz / rate)) {}
    double operator()(double x) { return y += a * (x - y); }
};

// Scales to a peak of `target` (below full scale: no clipping, headroom for mixing).
void normalise(std::vector<float>& s, float target) {
    const float p = peak(s);
    if (p <= 0) return;
    for (float& v : s) v *= target / p;
}

// A short fade at both ends so a looping source does not click at the seam.
void fade_ends(std::vector<float>& s, double seconds) {
    const std::size_t n = std::min(frames(seconds), s.size() / 2);
    for (std::size_t i = 0; i < n; ++i) {
        const float g = static_cast<float>(i) / static_cast<float>(n);
        s[i] *= g;
        s[s.size() - 1 - i] *= g;
    }
}

double white(Pcg32& rng) { return rng.uniform_double() * 2.0 - 1.0; }

SynthSound silence(std::string name, std::string description, bool loopable, double seconds) {
    SynthSound s;
    s.name = std::move(name);
    s.description = std::move(description);
    s.loopable = loopable;
    s.samples.assign(frames(seconds), 0.0f);
    return s;
}

}  // namespace

double rms_dbfs(const std::vector<float>& s) {
    if (s.empty()) return -300.0;
    double sum = 0;
    for (float v : s) sum += static_cast<double>(v) * static_cast<double>(v);
    const double rms = std::sqrt(sum / static_cast<double>(s.size()));
    return rms > 0 ? 20.0 * std::log10(rms) : -300.0;
}

float peak(const std::vector<float>& s) {
    float p = 0;
    for (float v : s) p = std::max(p, std::fabs(v));
    return p;
}

SynthSound fire_crackle(float intensity, double seconds, std::uint64_t seed) {
    intensity = std::clamp(intensity, 0.0f, 1.0f);
    const double level = static_cast<double>(intensity);
    Pcg32 rng = Pcg32::from_seed(seed);
    SynthSound out = silence(intensity < 0.5f ? "fire_crackle_low" : "fire_crackle_high",
                             "fire crackle, intensity " + std::to_string(intensity).substr(0, 4), true, seconds);
    // The bed: brown-ish rumble of the flames.
    OnePole rumble(180.0 + 400.0 * level), rumble2(60.0);
    const double bed = 0.25 + 0.35 * level;
    for (float& v : out.samples) v = static_cast<float>(bed * rumble2(rumble(white(rng))) * 6.0);
    // Crackles: Poisson arrivals, each a noise burst with a fast exponential decay.
    const double density = 2.0 + 38.0 * level;  // per second
    const double brightness = 1500.0 + 5000.0 * level;
    double t = 0;
    while (true) {
        t += -std::log(1.0 - rng.uniform_double()) / density;
        const std::size_t start = frames(t);
        if (start >= out.samples.size()) break;
        const double amp = 0.3 + 0.7 * rng.uniform_double();
        const double decay = 0.002 + 0.01 * rng.uniform_double();
        OnePole tone(brightness * (0.5 + rng.uniform_double()));
        const std::size_t len = std::min(frames(decay * 6), out.samples.size() - start);
        for (std::size_t i = 0; i < len; ++i) {
            const double env = std::exp(-static_cast<double>(i) / (decay * rate));
            out.samples[start + i] += static_cast<float>(amp * env * tone(white(rng)) * 3.0);
        }
    }
    fade_ends(out.samples, 0.02);
    normalise(out.samples, 0.5f + 0.4f * intensity);
    return out;
}

SynthSound extinguisher_hiss(double seconds, std::uint64_t seed) {
    Pcg32 rng = Pcg32::from_seed(seed);
    SynthSound out = silence("extinguisher_hiss", "extinguisher discharge hiss", true, seconds);
    OnePole low(900.0), air(9000.0);
    OnePole flutter(8.0);
    for (float& v : out.samples) {
        const double n = white(rng);
        const double hp = air(n) - low(n);  // a band of hiss, 0.9-9 kHz
        const double wobble = 1.0 + 2.0 * flutter(white(rng));  // the jet's unsteadiness
        v = static_cast<float>(hp * wobble);
    }
    fade_ends(out.samples, 0.03);
    normalise(out.samples, 0.7f);
    return out;
}

SynthSound smoke_alarm() {
    SynthSound out = silence("smoke_alarm", "smoke alarm, temporal-three pattern at 3.1 kHz", true, 4.0);
    for (int beep = 0; beep < 3; ++beep) {
        const std::size_t start = frames(beep * 1.0), len = frames(0.5);
        for (std::size_t i = 0; i < len; ++i) {
            const double t = static_cast<double>(i) / rate;
            const double env = std::min({1.0, t / 0.005, (0.5 - t) / 0.005});  // 5 ms ramps: no clicks
            // A piezo's square-ish tone: the fundamental and a little third harmonic.
            out.samples[start + i] = static_cast<float>(env * (0.8 * std::sin(two_pi * 3100.0 * t) + 0.15 * std::sin(two_pi * 9300.0 * t)));
        }
    }
    normalise(out.samples, 0.8f);
    return out;
}

SynthSound crowd_murmur(double seconds, std::uint64_t seed) {
    Pcg32 rng = Pcg32::from_seed(seed);
    SynthSound out = silence("crowd_murmur", "crowd murmur", true, seconds);
    // Twelve voices, each a chain of syllables: noise through a formant-ish band with a
    // raised-cosine envelope of 120-300 ms, pitch-like amplitude modulation at 100-220 Hz.
    for (int voice = 0; voice < 12; ++voice) {
        const double f0 = 100.0 + 120.0 * rng.uniform_double();
        double t = rng.uniform_double() * 0.3;
        while (t < seconds) {
            const double len = 0.12 + 0.18 * rng.uniform_double();
            const double formant = 400.0 + 1800.0 * rng.uniform_double();
            OnePole lo(formant * 0.6), hi(formant * 1.4);
            const std::size_t start = frames(t), n = std::min(frames(len), out.samples.size() - std::min(out.samples.size(), start));
            const double amp = 0.4 + 0.6 * rng.uniform_double();
            for (std::size_t i = 0; i < n; ++i) {
                const double x = static_cast<double>(i) / static_cast<double>(n);
                const double env = 0.5 - 0.5 * std::cos(two_pi * x);
                const double w = white(rng);
                const double band = hi(w) - lo(w);
                const double glottal = 0.6 + 0.4 * std::sin(two_pi * f0 * (t + static_cast<double>(i) / rate));
                out.samples[start + i] += static_cast<float>(amp * env * band * glottal);
            }
            t += len + 0.05 + 0.25 * rng.uniform_double();  // pauses between syllables and words
        }
    }
    fade_ends(out.samples, 0.05);
    normalise(out.samples, 0.5f);
    return out;
}

SynthSound footstep(std::uint64_t seed) {
    Pcg32 rng = Pcg32::from_seed(seed);
    SynthSound out = silence("footstep", "a boot on a hard floor", false, 0.25);
    OnePole body(220.0), click(3000.0);
    for (std::size_t i = 0; i < out.samples.size(); ++i) {
        const double t = static_cast<double>(i) / rate;
        const double n = white(rng);
        const double thump = std::exp(-t / 0.03) * body(n) * 4.0 + std::exp(-t / 0.004) * click(n);
        const double scuff = t > 0.06 ? 0.15 * std::exp(-(t - 0.06) / 0.05) * n : 0.0;
        out.samples[i] = static_cast<float>(thump + scuff);
    }
    normalise(out.samples, 0.7f);
    return out;
}

SynthSound door(std::uint64_t seed) {
    Pcg32 rng = Pcg32::from_seed(seed);
    SynthSound out = silence("door", "a door creaking open and its latch", false, 1.2);
    // The creak: a slowly gliding, rough tone (stick-slip pulses of the hinge).
    double phase = 0;
    OnePole rough(1200.0);
    const std::size_t creak = frames(0.9);
    for (std::size_t i = 0; i < creak; ++i) {
        const double x = static_cast<double>(i) / static_cast<double>(creak);
        const double f = 180.0 + 260.0 * x + 40.0 * std::sin(two_pi * 3.0 * x);
        phase += f / rate;
        const double pulse = std::pow(0.5 + 0.5 * std::sin(two_pi * phase), 8.0);
        const double env = std::sin(3.14159265358979 * x);
        out.samples[i] = static_cast<float>(env * (pulse + 0.2 * rough(white(rng))) * 0.6);
    }
    // The latch: a sharp knock.
    OnePole knock(1800.0);
    for (std::size_t i = 0; i < frames(0.2); ++i) {
        const double t = static_cast<double>(i) / rate;
        out.samples[frames(0.95) + i] += static_cast<float>(std::exp(-t / 0.01) * knock(white(rng)) * 5.0);
    }
    normalise(out.samples, 0.8f);
    return out;
}

namespace {
// The game's sounds by name, each with its own seed offset, in the order game_sounds() lists them.
struct SoundRecipe {
    const char* name;
    SynthSound (*make)(std::uint64_t seed);
};
constexpr SoundRecipe recipes[] = {
    {"fire_crackle_low", [](std::uint64_t seed) { return fire_crackle(0.2f, 4.0, seed + 1); }},
    {"fire_crackle_high", [](std::uint64_t seed) { return fire_crackle(0.9f, 4.0, seed + 2); }},
    {"extinguisher_hiss", [](std::uint64_t seed) { return extinguisher_hiss(2.0, seed + 3); }},
    {"smoke_alarm", [](std::uint64_t) { return smoke_alarm(); }},
    {"crowd_murmur", [](std::uint64_t seed) { return crowd_murmur(6.0, seed + 4); }},
    {"footstep", [](std::uint64_t seed) { return footstep(seed + 5); }},
    {"door", [](std::uint64_t seed) { return door(seed + 6); }},
};
}  // namespace

std::vector<SynthSound> game_sounds(std::uint64_t seed) {
    std::vector<SynthSound> all;
    for (const SoundRecipe& r : recipes) all.push_back(r.make(seed));
    return all;
}

std::optional<SynthSound> game_sound(const std::string& name, std::uint64_t seed) {
    for (const SoundRecipe& r : recipes)
        if (name == r.name) return r.make(seed);
    return std::nullopt;
}

}  // namespace cave::audio
