#pragma once
// A pan of cooking oil on a stove (the kitchen scenario's class F fire), as a lumped heat
// balance: the oil and the pan at one temperature, heated by the stove while its power is
// on and by its own flames while they burn, losing heat to the room (less under a cover).
// The oil lights by its temperature, not by the fire field's heat:
//  - covered (a fire blanket over the rim, or wet chemical's soap layer) its flames starve
//    of O2 and go out after `smother_s`; uncovered again while the oil is still above its
//    autoignition temperature, it lights again after `reflash_s` (a rekindle);
//  - covered with the stove still on, the oil keeps heating; once it is hotter than the
//    autoignition temperature by `reignite_margin_c` its vapour, leaking at the cover's
//    edges, self-ignites (a reignition), and burns on around the cover;
//  - water on hot oil boils under it at once and throws the oil up as a fireball (a
//    flare-up): the drill's worst mistake;
//  - wet chemical cools the oil and saponifies its surface into a soap layer that seals it.
// The numbers are a small pan's (docs/fire.md): a real pan stays dangerous for half an hour,
// this one within a training session. Deterministic: no clock of its own.
#include <cstdint>
#include <string>

#include "cave/core/math.hpp"

namespace cave::training {

struct OilPanSpec {
    std::string surface;  // the burnable surface that is the oil's top (class F)
    vec3 rim_centre{0.0f};  // the centre of the pan's rim, world
    float radius = 0.14f, depth = 0.07f;  // m
    double heat_capacity_j_per_k = 600;  // oil and pan
    double start_c = 380;  // it self-ignited on the stove at full power
    double autoignition_c = 370;
    double reignite_margin_c = 40;  // under a cover, the leaking vapour needs this much more
    double boiling_c = 430;  // hotter it does not get: the heat beyond boils the oil off
    double stove_kw = 1.2;  // the ring's heat into the pan while the power is on
    double flame_feedback_kw = 1.5;  // the flames' heat back into the oil: a pan fire keeps itself hot
    double loss_w_per_k = 4.0, covered_loss_w_per_k = 2.5;  // to the room, open and covered
    double smother_s = 2.0;  // starved this long, the flames are out
    double reflash_s = 1.5;  // hot and open this long, it lights again
    double flare_up_kw = 1500, flare_up_s = 2.5, flare_up_radius_m = 1.2;  // the fireball
    double splash_within_m = 1.0;  // wet chemical from nearer than this splashes the burning oil about
    double wet_chemical_cooling_kj_per_kg = 150;  // what a kg of wet chemical takes from the oil
    double wet_chemical_seal_kg_per_m2 = 4.0;  // a whole soap layer
    double seal_decay_per_s = 0.004;  // the hot oil breaks the soap down
    double area_m2() const { return 3.14159265358979 * static_cast<double>(radius) * static_cast<double>(radius); }
};

enum class OilEvent : std::uint8_t { none, smothered, rekindled, reignited, flare_up };
const char* to_string(OilEvent e);

// What happened at the pan this step.
struct OilInputs {
    bool power_on = true;
    double blanket_cover = 0;  // the share of the rim the blanket covers, 0..1
    double water_kg = 0, wet_chemical_kg = 0;  // agent that reached the oil's cells
    bool burning = false;  // any of the oil's cells
};

class OilPan {
public:
    explicit OilPan(OilPanSpec spec) : spec_(std::move(spec)), temperature_c_(spec_.start_c) {}
    OilEvent step(double dt, const OilInputs& in);

    const OilPanSpec& spec() const { return spec_; }
    double temperature_c() const { return temperature_c_; }
    double max_temperature_c() const { return max_temperature_c_; }
    double cover() const { return cover_; }  // the blanket's or the soap layer's, 0..1
    double seal() const { return seal_; }  // the soap layer alone, 0..1
    bool sealed() const { return cover_ >= sealed_cover; }
    // The share of the air the flames can reach (the zone model's O2 at the pan).
    double oxygen_access() const;
    // Below its autoignition temperature: whatever covers it may come off.
    bool safe() const { return temperature_c_ < spec_.autoignition_c; }
    bool flared_up() const { return flare_up_at_ >= 0; }
    // The fireball's heat release `t` seconds after the flare-up: from its peak to nothing.
    double fireball_kw(double since_s) const;
    std::uint64_t state_hash() const;

    static constexpr double sealed_cover = 0.999;  // every rim sample covered

private:
    OilPanSpec spec_;
    double temperature_c_, max_temperature_c_ = 0;
    double cover_ = 0, seal_kg_per_m2_ = 0, seal_ = 0;
    double starved_s_ = 0, hot_open_s_ = 0, time_ = 0, flare_up_at_ = -1;
    double water_kg_ = 0;  // water that reached the hot oil
};

}  // namespace cave::training
