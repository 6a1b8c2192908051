#include "cave/training/oil_pan.hpp"

#include <algorithm>
#include <cmath>

#include "cave/core/hash.hpp"

namespace cave::training {

namespace {
constexpr double ambient_c = 20;
constexpr double water_boils_under_oil_c = 150;  // well above 100: the water sinks and flashes to steam
constexpr double flare_up_water_kg = 0.005;  // a few spoonfuls on the hot oil are enough
constexpr double starved_access = 0.1;  // below it the flames cannot live
constexpr double sealed_leak = 0.03, reignited_leak = 0.35;  // covered: what still gets in
}  // namespace

const char* to_string(OilEvent e) {
    switch (e) {
        case OilEvent::none: return "none";
        case OilEvent::smothered: return "smothered";
        case OilEvent::rekindled: return "rekindled";
        case OilEvent::reignited: return "reignited";
        case OilEvent::flare_up: return "flare_up";
    }
    return "?";
}

double OilPan::oxygen_access() const {
    if (sealed()) return temperature_c_ >= spec_.autoignition_c + spec_.reignite_margin_c ? reignited_leak : sealed_leak;
    return 1.0 - 0.8 * cover_;  // a blanket over part of the pan slows the flames, never starves them
}

double OilPan::fireball_kw(double since_s) const {
    if (!flared_up() || since_s < 0 || since_s >= spec_.flare_up_s) return 0;
    return spec_.flare_up_kw * (1.0 - since_s / spec_.flare_up_s);
}

OilEvent OilPan::step(double dt, const OilInputs& in) {
    time_ += dt;
    // The soap layer: wet chemical builds it, the hot oil slowly breaks it down.
    seal_kg_per_m2_ = seal_kg_per_m2_ * std::exp(-spec_.seal_decay_per_s * dt) + in.wet_chemical_kg / spec_.area_m2();
    seal_ = std::min(1.0, seal_kg_per_m2_ / spec_.wet_chemical_seal_kg_per_m2);
    cover_ = std::max(std::clamp(in.blanket_cover, 0.0, 1.0), seal_);
    // The heat balance, W.
    double watts = (in.power_on ? spec_.stove_kw * 1000 : 0) + (in.burning ? spec_.flame_feedback_kw * 1000 : 0);
    watts -= (sealed() ? spec_.covered_loss_w_per_k : spec_.loss_w_per_k) * (temperature_c_ - ambient_c);
    temperature_c_ += watts * dt / spec_.heat_capacity_j_per_k;
    temperature_c_ -= in.wet_chemical_kg * spec_.wet_chemical_cooling_kj_per_kg * 1000 / spec_.heat_capacity_j_per_k;
    temperature_c_ = std::clamp(temperature_c_, ambient_c, spec_.boiling_c);
    max_temperature_c_ = std::max(max_temperature_c_, temperature_c_);

    if (temperature_c_ >= water_boils_under_oil_c) water_kg_ += in.water_kg;
    if (!flared_up() && water_kg_ >= flare_up_water_kg) {
        flare_up_at_ = time_;
        return OilEvent::flare_up;
    }
    if (in.burning) {
        hot_open_s_ = 0;
        starved_s_ = oxygen_access() < starved_access ? starved_s_ + dt : 0;
        if (starved_s_ >= spec_.smother_s - 1e-9) {
            starved_s_ = 0;
            return OilEvent::smothered;
        }
        return OilEvent::none;
    }
    starved_s_ = 0;
    if (sealed()) {
        hot_open_s_ = 0;
        return temperature_c_ >= spec_.autoignition_c + spec_.reignite_margin_c ? OilEvent::reignited : OilEvent::none;
    }
    hot_open_s_ = cover_ < 0.5 && temperature_c_ >= spec_.autoignition_c ? hot_open_s_ + dt : 0;
    if (hot_open_s_ >= spec_.reflash_s - 1e-9) {
        hot_open_s_ = 0;
        return OilEvent::rekindled;
    }
    return OilEvent::none;
}

std::uint64_t OilPan::state_hash() const {
    StateHasher h;
    h.value(temperature_c_).value(water_kg_).value(cover_).value(seal_kg_per_m2_).value(starved_s_).value(hot_open_s_).value(flare_up_at_);
    return h.digest();
}

}  // namespace cave::training
