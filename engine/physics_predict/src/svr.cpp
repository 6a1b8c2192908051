#include "svr.hpp"

#include <svm.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

namespace cave::predict {

namespace {

void quiet(const char*) {}  // libsvm reports its iterations on stdout otherwise

void silence_libsvm() {
    static std::once_flag once;
    std::call_once(once, [] { svm_set_print_string_function(quiet); });
}

std::vector<svm_node> nodes(std::span<const double> x) {
    std::vector<svm_node> out;
    out.reserve(x.size() + 1);
    for (std::size_t i = 0; i < x.size(); ++i) out.push_back({static_cast<int>(i + 1), x[i]});
    out.push_back({-1, 0.0});
    return out;
}

}  // namespace

Svr::Svr() = default;
Svr::~Svr() {
    if (model_) svm_free_and_destroy_model(&model_);
}
Svr::Svr(Svr&& o) noexcept : model_(o.model_), rows_(std::move(o.rows_)) { o.model_ = nullptr; }
Svr& Svr::operator=(Svr&& o) noexcept {
    if (this != &o) {
        if (model_) svm_free_and_destroy_model(&model_);
        model_ = o.model_;
        o.model_ = nullptr;
        rows_ = std::move(o.rows_);
    }
    return *this;
}

Svr Svr::train(std::span<const double> rows, std::size_t features, std::span<const double> targets, const SvrParams& params) {
    silence_libsvm();
    if (features == 0 || rows.size() != targets.size() * features) throw std::invalid_argument("svr: rows and targets do not match");
    Svr s;
    s.rows_.reserve(targets.size());
    std::vector<svm_node*> x;
    for (std::size_t r = 0; r < targets.size(); ++r) s.rows_.push_back(nodes(rows.subspan(r * features, features)));
    for (auto& row : s.rows_) x.push_back(row.data());
    std::vector<double> y(targets.begin(), targets.end());
    svm_problem problem{};
    problem.l = static_cast<int>(targets.size());
    problem.y = y.data();
    problem.x = x.data();
    svm_parameter p{};
    p.svm_type = EPSILON_SVR;
    p.kernel_type = POLY;
    p.degree = params.degree;
    p.gamma = params.gamma;
    p.coef0 = params.coef0;
    p.cache_size = 64;
    p.eps = 1e-3;
    p.C = params.C;
    p.p = params.epsilon;
    p.shrinking = 1;
    p.probability = 0;
    if (const char* error = svm_check_parameter(&problem, &p)) throw std::invalid_argument(std::string("svr: ") + error);
    s.model_ = svm_train(&problem, &p);
    // The model keeps pointers to the rows (s.rows_, kept) but not to y or x: those may go.
    return s;
}

Svr Svr::load(const std::filesystem::path& file) {
    silence_libsvm();
    Svr s;
    s.model_ = svm_load_model(file.c_str());
    if (!s.model_) throw std::runtime_error(file.string() + ": not a libsvm model");
    if (svm_get_svm_type(s.model_) != EPSILON_SVR) throw std::runtime_error(file.string() + ": not an epsilon-SVR model");
    return s;
}

void Svr::save(const std::filesystem::path& file) const {
    if (!model_ || svm_save_model(file.c_str(), model_) != 0) throw std::runtime_error(file.string() + ": cannot write the model");
}

double Svr::predict(std::span<const double> x) const {
    query_.clear();
    for (std::size_t i = 0; i < x.size(); ++i) query_.push_back({static_cast<int>(i + 1), x[i]});
    query_.push_back({-1, 0.0});
    return svm_predict(model_, query_.data());
}

int Svr::support_vectors() const { return model_ ? svm_get_nr_sv(model_) : 0; }

std::vector<double> Svr::polynomial(const std::vector<std::vector<int>>& monomials) const {
    const svm_parameter& p = model_->param;
    const int d = p.degree;
    const auto factorial = [](int n) {
        double f = 1;
        for (int i = 2; i <= n; ++i) f *= i;
        return f;
    };
    std::vector<double> w(monomials.size(), 0.0);
    for (std::size_t m = 0; m < monomials.size(); ++m) {
        const std::vector<int>& k = monomials[m];
        int total = 0;
        double multinomial = factorial(d);
        for (const int e : k) total += e, multinomial /= factorial(e);
        if (total > d) continue;
        multinomial /= factorial(d - total);
        const double scale = multinomial * std::pow(p.coef0, d - total) * std::pow(p.gamma, total);
        double sum = 0;
        for (int i = 0; i < model_->l; ++i) {
            double term = model_->sv_coef[0][i];
            std::vector<double> x(k.size(), 0.0);
            for (const svm_node* n = model_->SV[i]; n->index != -1; ++n)
                if (n->index >= 1 && static_cast<std::size_t>(n->index) <= k.size()) x[static_cast<std::size_t>(n->index - 1)] = n->value;
            for (std::size_t j = 0; j < k.size(); ++j) term *= std::pow(x[j], k[j]);
            sum += term;
        }
        w[m] = scale * sum;
        if (total == 0) w[m] -= model_->rho[0];
    }
    return w;
}

}  // namespace cave::predict
