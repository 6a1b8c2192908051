#pragma once
// A thin owner of one libsvm epsilon-SVR model with a polynomial kernel
// (gamma <x, y> + coef0)^degree: trained from rows of features, or loaded from the text
// libsvm writes. libsvm's trained model points into its training data, so the rows are
// kept with it.
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

struct svm_model;
struct svm_node;

namespace cave::predict {

struct SvrParams {
    int degree = 3;
    double gamma = 1.0, coef0 = 1.0;
    double C = 100.0;  // the cost of a deviation beyond epsilon
    double epsilon = 1e-3;  // the insensitive tube's half width (in the target's units)
};

class Svr {
public:
    Svr();
    ~Svr();
    Svr(Svr&&) noexcept;
    Svr& operator=(Svr&&) noexcept;

    // Rows of `features` values each; throws std::invalid_argument for a bad parameter.
    static Svr train(std::span<const double> rows, std::size_t features, std::span<const double> targets, const SvrParams& params);
    static Svr load(const std::filesystem::path& file);  // throws std::runtime_error naming it
    void save(const std::filesystem::path& file) const;

    double predict(std::span<const double> x) const;
    int support_vectors() const;

    // The model as the explicit polynomial its kernel makes of it: the weight of each
    // monomial of `monomials` (exponent vectors over the features, total degree <= the
    // kernel's), and the constant term apart. Evaluating it is the same function as
    // predict() -- the multinomial expansion of sum_i a_i (gamma <x_i, x> + coef0)^d - rho --
    // at a cost that does not grow with the support vectors.
    std::vector<double> polynomial(const std::vector<std::vector<int>>& monomials) const;

private:
    svm_model* model_ = nullptr;
    std::vector<std::vector<svm_node>> rows_;  // the training rows the model points into
    mutable std::vector<svm_node> query_;
};

}  // namespace cave::predict
