#pragma once
// The paper's prediction (sec. 3, our reading of it): a particle's track is a smooth curve
// -- here its coordinates as Chebyshev series in time over the track's length -- and the
// curve's coefficients are a function of how the track began. Offline, the effect is
// simulated under a grid of impulses (directions on a sphere x magnitudes); each track's
// coefficients are fitted, and one support vector regression per coefficient (a polynomial
// kernel, libsvm) learns them from the track's first `matched` samples (the paper's "first
// 10 %"). Live, a particle is simulated for those samples, matched -- its first samples
// through the SVRs -- and the rest of its track is the curve, shifted to where the
// simulation left it. Evaluating the curve is a few multiply-adds per coordinate a frame;
// the matching is the SVRs' cost, once per particle.
#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/physics_predict/ballistic.hpp"

namespace cave::predict {

inline constexpr int max_basis_degree = 15;

struct SvrSettings {
    int degree = 3;  // the polynomial kernel's order ("selected experimentally", sec. 3.1)
    double C = 10.0;
    double epsilon = 0.01;  // of a coefficient scaled to unit deviation
};

struct TrajectoryModelConfig {
    std::size_t samples = 160;  // a track's length
    std::size_t matched = 16;  // simulated before the match (10 %)
    int basis_degree = 8;  // Chebyshev polynomials T0 .. T_degree per coordinate
    SvrSettings svr;
};

// Four floats the compiler keeps in one SIMD register (GCC's and Clang's vector
// extension: SSE on x86-64, NEON on ARM, plain code elsewhere): a coefficient's x, y, z
// and a zero, so a curve's term is one multiply-add for all three coordinates.
using Lanes4 = float __attribute__((vector_size(16)));

// A particle's predicted track: positions relative to where it started.
struct PredictedTrack {
    // T_k's coefficient for x, y, z (and 0), k = 0 .. basis degree.
    std::array<Lanes4, max_basis_degree + 1> coefficients{};
    Lanes4 offset{};  // where the simulation left it, less where the curve has it then (w 0)
};

class TrajectoryModel {
public:
    TrajectoryModel();
    ~TrajectoryModel();
    TrajectoryModel(TrajectoryModel&&) noexcept;
    TrajectoryModel& operator=(TrajectoryModel&&) noexcept;

    // Throws std::invalid_argument for tracks shorter than `samples` or a bad config.
    static TrajectoryModel train(std::span<const Track> tracks, const TrajectoryModelConfig& config);
    // A folder: model.json and one libsvm file per coefficient. Throws std::runtime_error
    // naming the file for a missing or bad one.
    static TrajectoryModel load(const std::filesystem::path& dir);
    void save(const std::filesystem::path& dir) const;

    // From a track's first `matched` samples (relative to its start).
    PredictedTrack match(std::span<const vec3> first) const;
    // The same from the two samples it looks at, relative to the start: sample matched / 2
    // and sample matched - 1 (what a live effect keeps of each particle instead of its track).
    PredictedTrack match(vec3 half, vec3 end) const;
    // The predicted position at `sample` (0 .. samples-1), relative to the start: a
    // multiply-add per term (inline: a live effect calls it per particle per step).
    vec3 position(const PredictedTrack& track, std::size_t sample) const {
        const std::size_t n = static_cast<std::size_t>(config_.basis_degree) + 1;
        const float* t = &basis_[(sample < config_.samples ? sample : config_.samples - 1) * n];
        // Three sums side by side: one chain of dependent adds would wait on each add's
        // latency in turn (the curve's cost, not its arithmetic).
        Lanes4 a = track.offset, b{}, c{};
        std::size_t k = 0;
        for (; k + 3 <= n; k += 3) {
            a += track.coefficients[k] * t[k];
            b += track.coefficients[k + 1] * t[k + 1];
            c += track.coefficients[k + 2] * t[k + 2];
        }
        for (; k < n; ++k) a += track.coefficients[k] * t[k];
        const Lanes4 p = a + (b + c);
        return vec3(p[0], p[1], p[2]);
    }
    // Every sample's position at once, into `out` (samples values).
    void positions(const PredictedTrack& track, std::span<vec3> out) const;
    // A box holding the predicted track from sample `from` to its end: the curve at every
    // `stride`-th sample and the last, grown by `margin` (m) for what lies between them and
    // for the prediction's error.
    Aabb remaining_bounds(const PredictedTrack& track, std::size_t from, float margin, std::size_t stride = 8) const;
    // The same piece by piece: one box per `stride` samples (the curve at both ends, grown
    // by `margin`), into `out` (cleared). What a session asks before it trusts a
    // prediction: does the rest of this track come near anything that matters? (An arc's
    // pieces hug it; one box over the whole arc would take in what lies under it.)
    void remaining_segments(const PredictedTrack& track, std::size_t from, float margin, std::vector<Aabb>& out, std::size_t stride = 8) const;

    const TrajectoryModelConfig& config() const { return config_; }
    // For tests: output j's SVR evaluated by libsvm on scaled features (what the
    // polynomial evaluation in match() must equal), and the features match() computes.
    double svr_output(std::size_t output, std::span<const double> scaled_features) const;
    std::array<double, 6> scaled_features(std::span<const vec3> first) const { return features(first.first(config_.matched)); }
    double polynomial_output(std::size_t output, std::span<const double> scaled_features) const;
    std::size_t support_vectors() const;  // over every SVR

private:
    TrajectoryModelConfig config_;
    std::vector<float> basis_;  // samples x (degree + 1): T_k at each sample's time
    std::array<double, 6> feature_mean_{}, feature_scale_{};
    std::vector<double> target_mean_, target_scale_;  // per (coordinate, k)
    struct Models;
    std::unique_ptr<Models> models_;
    // The SVRs as polynomials in the features (Svr::polynomial): monomials_ x outputs.
    std::vector<std::vector<int>> monomials_;
    std::vector<double> weights_;  // per output (coordinate, k): one weight per monomial
    // The same in float with each output's target scale folded in, monomial-major and laid
    // out as the track's coefficients are (per monomial: degree + 1 Lanes4 of x, y, z, 0):
    // match() adds a monomial's share to every coefficient four lanes at a time.
    std::vector<Lanes4> match_weights_, match_bias_;
    void make_basis();
    void expand();
    std::array<double, 6> features(std::span<const vec3> first) const;
    std::array<double, 6> scaled(vec3 half, vec3 end) const;  // the features, scaled
};

// The normalised track error the paper's Table 2 reports: the mean Euclidean distance
// between predicted and simulated positions over every particle's predicted samples,
// divided by the diagonal of the box that holds all the simulated tracks.
double normalised_track_error(std::span<const Track> simulated, std::span<const Track> predicted, std::size_t from_sample);

}  // namespace cave::predict
