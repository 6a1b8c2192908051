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

// A particle's predicted track: positions relative to where it started.
struct PredictedTrack {
    std::array<std::array<float, max_basis_degree + 1>, 3> coefficients{};
    vec3 offset{0.0f};  // where the simulation left it, less where the curve has it then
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
    // The predicted position at `sample` (0 .. samples-1), relative to the start.
    vec3 position(const PredictedTrack& track, std::size_t sample) const;
    // Every sample's position at once, into `out` (samples values).
    void positions(const PredictedTrack& track, std::span<vec3> out) const;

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
    void make_basis();
    void expand();
    std::array<double, 6> features(std::span<const vec3> first) const;
};

// The normalised track error the paper's Table 2 reports: the mean Euclidean distance
// between predicted and simulated positions over every particle's predicted samples,
// divided by the diagonal of the box that holds all the simulated tracks.
double normalised_track_error(std::span<const Track> simulated, std::span<const Track> predicted, std::size_t from_sample);

}  // namespace cave::predict
