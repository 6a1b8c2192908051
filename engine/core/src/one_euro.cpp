#include "cave/core/one_euro.hpp"

#include <cmath>

namespace cave {

double OneEuroFilter::alpha(double cutoff) const {
    constexpr double two_pi = 6.28318530717958647692;
    const double te = 1.0 / freq_;
    const double tau = 1.0 / (two_pi * cutoff);
    return 1.0 / (1.0 + tau / te);
}

double OneEuroFilter::filter(double value, double t) {
    if (last_t_ >= 0.0 && t > last_t_) freq_ = 1.0 / (t - last_t_);
    last_t_ = t;
    if (!initialised_) {
        // The first sample passes through; its speed is taken as zero.
        initialised_ = true;
        x_hat_ = value;
        dx_hat_ = 0.0;
        return value;
    }
    // The speed is taken against the previous *filtered* value, as in the paper's
    // pseudo-code and the reference that made the conformance vector.
    const double dx = (value - x_hat_) * freq_;
    dx_hat_ = alpha(p_.d_cutoff) * dx + (1.0 - alpha(p_.d_cutoff)) * dx_hat_;
    const double cutoff = p_.min_cutoff + p_.beta * std::fabs(dx_hat_);
    const double a = alpha(cutoff);
    x_hat_ = a * value + (1.0 - a) * x_hat_;
    return x_hat_;
}

}  // namespace cave
