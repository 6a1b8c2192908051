#pragma once
// The 1€ filter (Casiez, Roussel, Vogel, CHI 2012): a first-order low-pass whose cutoff
// rises with the signal's speed -- little jitter when still, little lag when moving. Used
// for the extinguisher's aim and the tracked head. Matches the authors' reference
// implementation (tests/engine/core/one_euro_test.cpp runs their conformance vector):
// the rate is re-derived from the timestamps, the speed is taken against the previous
// filtered value.
namespace cave {

struct OneEuroParams {
    double frequency = 120.0;  // Hz, until two timestamps give the real rate
    double min_cutoff = 1.0;  // Hz: the cutoff at rest (lower: less jitter, more lag)
    double beta = 0.0;  // cutoff increase per unit of speed (higher: less lag when moving)
    double d_cutoff = 1.0;  // Hz: the cutoff of the speed estimate
};

class OneEuroFilter {
public:
    explicit OneEuroFilter(OneEuroParams p = {}) : p_(p), freq_(p.frequency) {}
    // `t` in seconds; equal or decreasing timestamps keep the previous rate.
    double filter(double value, double t);
    void reset() { initialised_ = false, last_t_ = -1.0, freq_ = p_.frequency; }
    const OneEuroParams& params() const { return p_; }

private:
    double alpha(double cutoff) const;
    OneEuroParams p_;
    double freq_;
    bool initialised_ = false;
    double last_t_ = -1.0;
    double x_hat_ = 0, dx_hat_ = 0;
};

}  // namespace cave
