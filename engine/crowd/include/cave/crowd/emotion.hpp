#pragma once
// The emotion contagion model of Ramos, Peters & Qureshi (after Pereira et al. 2011),
// section 3.2, and the fear dimension added for evacuations.
//
// Each agent is <e, s>: e on [-1, 1] (-1 sad, 0 neutral, 1 happy), s the probability of
// being affected. Timing is explicit and in simulation time, never per rendered frame:
// every agent has its own appraisal clock. At each appraisal event agent B perceives one
// agent A chosen uniformly among those inside its field of view (radius, view cone);
// B draws random() in [0, 1) and is affected if random() < s; whatever the outcome B is
// then immune for the lapse t -- drawn from an exponential distribution of mean t
// (AppraisalTimer::exponential, a Poisson clock: the well-mixed crowd then follows the SI
// logistic model with beta = s / t) or exactly t (AppraisalTimer::fixed: the per-lapse
// probability s * i gives the rate -ln(1 - s * i) / t). Only expressed emotions are
// contagious: a neutral A shows nothing to catch (unless neutral_contagious), which is
// the paper's "when an emotional agent intersects the field of view".
#include <cstdint>
#include <string_view>

namespace cave {

enum class ContagionStrategy : std::uint8_t {
    strong,  // B copies A's e
    steps,  // B moves one step of {-1, 0, 1} towards A's e
    continuous,  // beyond the paper: B moves `continuous_rate` of the way towards A's e
};

enum class AppraisalTimer : std::uint8_t { exponential, fixed };

struct EmotionParams {
    ContagionStrategy strategy = ContagionStrategy::strong;
    AppraisalTimer timer = AppraisalTimer::exponential;
    float immunity = 1.0f;  // t, seconds between appraisals
    float view_radius = 5.0f;  // the paper's 5 m field of view
    float view_angle_deg = 360.0f;  // view cone (full angle); 360 sees all around
    bool well_mixed = false;  // every agent perceives every other (the SI model's assumption)
    bool neutral_contagious = false;
    float continuous_rate = 0.5f;

    // Non-static susceptibility (the paper's future work): s_effective =
    // clamp(s + history_gain * h + fear_gain * fear, 0, 1), h counting recent contagions
    // (each adds 1, decaying with history_time). Zero gains: the paper's static s.
    float history_gain = 0.0f;
    float history_time = 10.0f;
    float fear_gain = 0.0f;

    // Fear (0 calm .. 1 panic), continuous. A successful appraisal of a more frightened
    // agent moves fear `fear_transfer` of the way towards it; fire in view raises it at
    // fire_fear_rate * intensity * (1 - distance / fire_view_distance) per second; a
    // calming agent (trainee, firefighter) in view lowers it at calm_rate per second; it
    // decays at fear_decay per second otherwise.
    float fear_transfer = 0.5f;
    float fire_fear_rate = 0.5f;
    float fire_view_distance = 15.0f;
    float calm_rate = 0.3f;
    float fear_decay = 0.02f;
};

// e after B (state `self`) is affected by A (state `other`) under `strategy`.
float contagion_result(ContagionStrategy strategy, float self, float other, float continuous_rate);

// The discrete mood an e belongs to: -1 (e <= -1/3), 0, 1 (e >= 1/3).
int mood_of(float e);

const char* to_string(ContagionStrategy s);
const char* to_string(AppraisalTimer t);
bool parse_strategy(std::string_view text, ContagionStrategy& out);
bool parse_timer(std::string_view text, AppraisalTimer& out);

}  // namespace cave
