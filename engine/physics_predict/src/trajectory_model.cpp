#include "cave/physics_predict/trajectory_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "cave/core/config.hpp"
#include "svr.hpp"

namespace cave::predict {

struct TrajectoryModel::Models {
    std::vector<Svr> svr;  // per (coordinate, k), coordinate-major
};

namespace {

// T_0 .. T_degree at x in [-1, 1].
void chebyshev(double x, int degree, double* out) {
    out[0] = 1.0;
    if (degree >= 1) out[1] = x;
    for (int k = 2; k <= degree; ++k) out[k] = 2.0 * x * out[k - 1] - out[k - 2];
}

// Solves the symmetric positive definite n x n system a x = b in place (Cholesky); false
// when it is not positive definite.
bool solve_spd(std::vector<double>& a, std::vector<double>& b, std::size_t n) {
    for (std::size_t j = 0; j < n; ++j) {
        double d = a[j * n + j];
        for (std::size_t k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
        if (d <= 0.0) return false;
        a[j * n + j] = std::sqrt(d);
        for (std::size_t i = j + 1; i < n; ++i) {
            double s = a[i * n + j];
            for (std::size_t k = 0; k < j; ++k) s -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = s / a[j * n + j];
        }
    }
    for (std::size_t i = 0; i < n; ++i) {  // L y = b
        double s = b[i];
        for (std::size_t k = 0; k < i; ++k) s -= a[i * n + k] * b[k];
        b[i] = s / a[i * n + i];
    }
    for (std::size_t i = n; i-- > 0;) {  // L^T x = y
        double s = b[i];
        for (std::size_t k = i + 1; k < n; ++k) s -= a[k * n + i] * b[k];
        b[i] = s / a[i * n + i];
    }
    return true;
}

std::string svr_file(int coordinate, int k) { return std::string("svr-") + "xyz"[coordinate] + "-" + std::to_string(k) + ".txt"; }

}  // namespace

TrajectoryModel::TrajectoryModel() : models_(std::make_unique<Models>()) {}
TrajectoryModel::~TrajectoryModel() = default;
TrajectoryModel::TrajectoryModel(TrajectoryModel&&) noexcept = default;
TrajectoryModel& TrajectoryModel::operator=(TrajectoryModel&&) noexcept = default;

void TrajectoryModel::expand() {
    // Every exponent vector over the 6 features of total degree <= the kernel's.
    monomials_.clear();
    std::vector<int> k(6, 0);
    const int d = config_.svr.degree;
    const auto walk = [&](auto&& self, std::size_t j, int left) -> void {
        if (j == k.size()) {
            monomials_.push_back(k);
            return;
        }
        for (int e = 0; e <= left; ++e) {
            k[j] = e;
            self(self, j + 1, left - e);
        }
        k[j] = 0;
    };
    walk(walk, 0, d);
    weights_.clear();
    for (const Svr& s : models_->svr) {
        const std::vector<double> w = s.polynomial(monomials_);
        weights_.insert(weights_.end(), w.begin(), w.end());
    }
    // Output j = coordinate * n + k (libsvm files' order) goes to lane `coordinate` of term k.
    const std::size_t n = static_cast<std::size_t>(config_.basis_degree) + 1, monomials = monomials_.size();
    match_weights_.assign(monomials * n, Lanes4{});
    match_bias_.assign(n, Lanes4{});
    for (std::size_t j = 0; j < models_->svr.size(); ++j) {
        const std::size_t c = j / n, term = j % n;
        match_bias_[term][c] = static_cast<float>(target_mean_[j]);
        for (std::size_t m = 0; m < monomials; ++m)
            match_weights_[m * n + term][c] = static_cast<float>(target_scale_[j] * weights_[j * monomials + m]);
    }
}

double TrajectoryModel::polynomial_output(std::size_t output, std::span<const double> f) const {
    double y = 0;
    for (std::size_t m = 0; m < monomials_.size(); ++m) {
        double v = weights_[output * monomials_.size() + m];
        for (std::size_t j = 0; j < 6; ++j) v *= std::pow(f[j], monomials_[m][j]);
        y += v;
    }
    return y;
}

double TrajectoryModel::svr_output(std::size_t output, std::span<const double> f) const { return models_->svr[output].predict(f); }

void TrajectoryModel::make_basis() {
    const std::size_t n = static_cast<std::size_t>(config_.basis_degree) + 1;
    basis_.assign(config_.samples * n, 0.0f);
    std::array<double, max_basis_degree + 1> t{};
    for (std::size_t i = 0; i < config_.samples; ++i) {
        const double x = config_.samples > 1 ? 2.0 * static_cast<double>(i) / static_cast<double>(config_.samples - 1) - 1.0 : 0.0;
        chebyshev(x, config_.basis_degree, t.data());
        for (std::size_t k = 0; k < n; ++k) basis_[i * n + k] = static_cast<float>(t[k]);
    }
}

std::array<double, 6> TrajectoryModel::features(std::span<const vec3> first) const {
    // Where the particle got to halfway through the matched samples and at their end: its
    // speed and direction, and how drag and gravity began to bend them.
    return scaled(first[first.size() / 2] - first[0], first.back() - first[0]);
}

std::array<double, 6> TrajectoryModel::scaled(vec3 half, vec3 end) const {
    std::array<double, 6> f = {half.x, half.y, half.z, end.x, end.y, end.z};
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = (f[i] - feature_mean_[i]) / feature_scale_[i];
    return f;
}

TrajectoryModel TrajectoryModel::train(std::span<const Track> tracks, const TrajectoryModelConfig& config) {
    if (config.basis_degree < 1 || config.basis_degree > max_basis_degree)
        throw std::invalid_argument("basis_degree must be 1 to " + std::to_string(max_basis_degree));
    if (config.matched < 3 || config.matched >= config.samples) throw std::invalid_argument("matched must be at least 3 and below samples");
    if (tracks.size() < 8) throw std::invalid_argument("too few training tracks");
    for (const Track& t : tracks)
        if (t.size() < config.samples) throw std::invalid_argument("a training track is shorter than the samples asked for");
    TrajectoryModel m;
    m.config_ = config;
    m.make_basis();
    const std::size_t n = static_cast<std::size_t>(config.basis_degree) + 1, samples = config.samples;

    // Least squares: each track's coefficients per coordinate (the normal equations of the basis).
    std::vector<double> normal(n * n, 0.0);
    for (std::size_t i = 0; i < samples; ++i)
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = 0; b < n; ++b)
                normal[a * n + b] += static_cast<double>(m.basis_[i * n + a]) * static_cast<double>(m.basis_[i * n + b]);
    std::vector<double> targets(tracks.size() * 3 * n);  // per track: coordinate-major coefficients
    for (std::size_t t = 0; t < tracks.size(); ++t) {
        for (int c = 0; c < 3; ++c) {
            std::vector<double> rhs(n, 0.0), lhs = normal;
            for (std::size_t i = 0; i < samples; ++i)
                for (std::size_t k = 0; k < n; ++k) rhs[k] += static_cast<double>(m.basis_[i * n + k]) * static_cast<double>(tracks[t][i][c]);
            if (!solve_spd(lhs, rhs, n)) throw std::invalid_argument("the basis is degenerate for these samples");
            std::copy(rhs.begin(), rhs.end(), targets.begin() + static_cast<std::ptrdiff_t>((t * 3 + static_cast<std::size_t>(c)) * n));
        }
    }
    // Features, scaled to unit deviation (the kernel's gamma then fits every effect).
    std::vector<std::array<double, 6>> raw(tracks.size());
    for (std::size_t t = 0; t < tracks.size(); ++t) {
        const vec3 half = tracks[t][config.matched / 2] - tracks[t][0], end = tracks[t][config.matched - 1] - tracks[t][0];
        raw[t] = {half.x, half.y, half.z, end.x, end.y, end.z};
    }
    for (std::size_t i = 0; i < 6; ++i) {
        double mean = 0, var = 0;
        for (const auto& r : raw) mean += r[i];
        mean /= static_cast<double>(raw.size());
        for (const auto& r : raw) var += (r[i] - mean) * (r[i] - mean);
        m.feature_mean_[i] = mean;
        m.feature_scale_[i] = std::max(std::sqrt(var / static_cast<double>(raw.size())), 1e-9);
    }
    std::vector<double> rows;
    rows.reserve(tracks.size() * 6);
    for (const auto& r : raw)
        for (std::size_t i = 0; i < 6; ++i) rows.push_back((r[i] - m.feature_mean_[i]) / m.feature_scale_[i]);
    // One SVR per coefficient, on targets scaled to unit deviation.
    m.target_mean_.assign(3 * n, 0.0);
    m.target_scale_.assign(3 * n, 1.0);
    SvrParams p;
    p.degree = config.svr.degree;
    p.gamma = 1.0 / 6.0;
    p.coef0 = 1.0;
    p.C = config.svr.C;
    p.epsilon = config.svr.epsilon;
    std::vector<double> y(tracks.size());
    for (std::size_t j = 0; j < 3 * n; ++j) {
        double mean = 0, var = 0;
        for (std::size_t t = 0; t < tracks.size(); ++t) mean += targets[t * 3 * n + j];
        mean /= static_cast<double>(tracks.size());
        for (std::size_t t = 0; t < tracks.size(); ++t) var += (targets[t * 3 * n + j] - mean) * (targets[t * 3 * n + j] - mean);
        const double scale = std::max(std::sqrt(var / static_cast<double>(tracks.size())), 1e-9);
        m.target_mean_[j] = mean;
        m.target_scale_[j] = scale;
        for (std::size_t t = 0; t < tracks.size(); ++t) y[t] = (targets[t * 3 * n + j] - mean) / scale;
        m.models_->svr.push_back(Svr::train(rows, 6, y, p));
    }
    m.expand();
    return m;
}

PredictedTrack TrajectoryModel::match(std::span<const vec3> first) const {
    if (first.size() < config_.matched) throw std::invalid_argument("match needs the first " + std::to_string(config_.matched) + " samples");
    return match(first[config_.matched / 2] - first[0], first[config_.matched - 1] - first[0]);
}

PredictedTrack TrajectoryModel::match(vec3 half, vec3 end) const {
    PredictedTrack out;
    const auto f = scaled(half, end);
    const std::size_t n = static_cast<std::size_t>(config_.basis_degree) + 1;
    // The monomials of the features once, then every SVR's polynomial over them.
    const int d = config_.svr.degree;
    std::array<std::array<float, 11>, 6> power{};
    for (std::size_t j = 0; j < 6; ++j) {
        power[j][0] = 1.0f;
        for (int e = 1; e <= d; ++e) power[j][static_cast<std::size_t>(e)] = power[j][static_cast<std::size_t>(e - 1)] * static_cast<float>(f[j]);
    }
    std::copy(match_bias_.begin(), match_bias_.end(), out.coefficients.begin());
    for (std::size_t m = 0; m < monomials_.size(); ++m) {
        float v = 1.0f;
        for (std::size_t j = 0; j < 6; ++j) v *= power[j][static_cast<std::size_t>(monomials_[m][j])];
        const Lanes4* w = &match_weights_[m * n];
        for (std::size_t k = 0; k < n; ++k) out.coefficients[k] += w[k] * v;
    }
    const vec3 at = end - position(out, config_.matched - 1);
    out.offset = Lanes4{at.x, at.y, at.z, 0.0f};
    return out;
}

void TrajectoryModel::positions(const PredictedTrack& track, std::span<vec3> out) const {
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = position(track, i);
}

Aabb TrajectoryModel::remaining_bounds(const PredictedTrack& track, std::size_t from, float margin, std::size_t stride) const {
    // The pieces' union: each is already the curve at its ends grown by the margin.
    std::vector<Aabb> pieces;
    remaining_segments(track, from, margin, pieces, stride);
    Aabb box;
    for (const Aabb& piece : pieces) box.add(piece);
    return box;
}

void TrajectoryModel::remaining_segments(const PredictedTrack& track, std::size_t from, float margin, std::vector<Aabb>& out,
                                         std::size_t stride) const {
    out.clear();
    const std::size_t last = config_.samples - 1;
    stride = std::max<std::size_t>(stride, 1);
    vec3 a = position(track, std::min(from, last));
    for (std::size_t s = std::min(from, last); s < last;) {
        s = std::min(s + stride, last);
        const vec3 b = position(track, s);
        out.push_back({glm::min(a, b) - vec3(margin), glm::max(a, b) + vec3(margin)});
        a = b;
    }
    if (out.empty()) out.push_back({a - vec3(margin), a + vec3(margin)});
}

std::size_t TrajectoryModel::support_vectors() const {
    std::size_t total = 0;
    for (const Svr& s : models_->svr) total += static_cast<std::size_t>(s.support_vectors());
    return total;
}

void TrajectoryModel::save(const std::filesystem::path& dir) const {
    std::filesystem::create_directories(dir);
    const std::size_t n = static_cast<std::size_t>(config_.basis_degree) + 1;
    Json j{{"format", "cave-trajectory-model-1"},
           {"samples", config_.samples},
           {"matched", config_.matched},
           {"basis_degree", config_.basis_degree},
           {"svr", {{"kernel", "polynomial"}, {"degree", config_.svr.degree}, {"C", config_.svr.C}, {"epsilon", config_.svr.epsilon}}},
           {"feature_mean", feature_mean_},
           {"feature_scale", feature_scale_},
           {"target_mean", target_mean_},
           {"target_scale", target_scale_}};
    std::ofstream(dir / "model.json") << j.dump(1) << "\n";
    for (std::size_t k = 0; k < 3 * n; ++k) models_->svr[k].save(dir / svr_file(static_cast<int>(k / n), static_cast<int>(k % n)));
}

TrajectoryModel TrajectoryModel::load(const std::filesystem::path& dir) {
    const JsonDocument doc = load_json_file(dir / "model.json");  // ConfigError names the file and field
    const ConfigNode root(doc);
    if (root["format"].as_string() != "cave-trajectory-model-1") throw std::runtime_error((dir / "model.json").string() + ": not a trajectory model");
    TrajectoryModel m;
    // A count in [lo, hi], or the file's error naming the field.
    const auto count = [](const ConfigNode& node, std::int64_t lo, std::int64_t hi) {
        const std::int64_t v = node.as_int();
        if (v < lo || v > hi) node.fail("expected " + std::to_string(lo) + " to " + std::to_string(hi));
        return v;
    };
    m.config_.samples = static_cast<std::size_t>(count(root["samples"], 2, 1 << 20));
    m.config_.matched = static_cast<std::size_t>(count(root["matched"], 3, static_cast<std::int64_t>(m.config_.samples) - 1));
    m.config_.basis_degree = static_cast<int>(count(root["basis_degree"], 1, max_basis_degree));
    m.config_.svr.degree = static_cast<int>(count(root["svr"]["degree"], 1, 10));
    m.config_.svr.C = root["svr"]["C"].as_double();
    m.config_.svr.epsilon = root["svr"]["epsilon"].as_double();
    const std::size_t n = static_cast<std::size_t>(m.config_.basis_degree) + 1;
    const auto read = [&](const char* key, std::size_t size) {
        const ConfigNode node = root[key];
        if (!node.is_array() || node.size() != size) node.fail("expected " + std::to_string(size) + " numbers");
        std::vector<double> v;
        for (const ConfigNode& e : node.elements()) v.push_back(e.as_double());
        return v;
    };
    const auto fm = read("feature_mean", 6), fs = read("feature_scale", 6);
    std::copy(fm.begin(), fm.end(), m.feature_mean_.begin());
    std::copy(fs.begin(), fs.end(), m.feature_scale_.begin());
    m.target_mean_ = read("target_mean", 3 * n);
    m.target_scale_ = read("target_scale", 3 * n);
    m.make_basis();
    for (std::size_t k = 0; k < 3 * n; ++k) m.models_->svr.push_back(Svr::load(dir / svr_file(static_cast<int>(k / n), static_cast<int>(k % n))));
    m.expand();
    return m;
}

double normalised_track_error(std::span<const Track> simulated, std::span<const Track> predicted, std::size_t from_sample) {
    vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (const Track& t : simulated)
        for (const vec3& p : t) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diagonal = std::max(static_cast<double>(glm::length(hi - lo)), 1e-9);
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < simulated.size() && i < predicted.size(); ++i)
        for (std::size_t s = from_sample; s < simulated[i].size() && s < predicted[i].size(); ++s, ++count)
            sum += static_cast<double>(glm::length(predicted[i][s] - simulated[i][s]));
    return count ? sum / static_cast<double>(count) / diagonal : 0.0;
}

}  // namespace cave::predict
