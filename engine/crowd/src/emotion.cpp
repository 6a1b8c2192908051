#include "cave/crowd/emotion.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

float contagion_result(ContagionStrategy strategy, float self, float other, float continuous_rate) {
    switch (strategy) {
        case ContagionStrategy::strong: return other;
        case ContagionStrategy::steps: {
            // One step of the three-mood scale towards the perceived mood; a continuous e
            // (from other strategies or a scenario) snaps to the mood it moves to.
            const int from = mood_of(self), to = mood_of(other);
            return static_cast<float>(from + (to > from) - (to < from));
        }
        case ContagionStrategy::continuous: return std::clamp(self + continuous_rate * (other - self), -1.0f, 1.0f);
    }
    return self;
}

int mood_of(float e) {
    if (e <= -1.0f / 3.0f) return -1;
    if (e >= 1.0f / 3.0f) return 1;
    return 0;
}

const char* to_string(ContagionStrategy s) {
    switch (s) {
        case ContagionStrategy::strong: return "strong";
        case ContagionStrategy::steps: return "steps";
        case ContagionStrategy::continuous: return "continuous";
    }
    return "?";
}

const char* to_string(AppraisalTimer t) { return t == AppraisalTimer::fixed ? "fixed" : "exponential"; }

bool parse_strategy(std::string_view text, ContagionStrategy& out) {
    if (text == "strong") out = ContagionStrategy::strong;
    else if (text == "steps") out = ContagionStrategy::steps;
    else if (text == "continuous") out = ContagionStrategy::continuous;
    else return false;
    return true;
}

bool parse_timer(std::string_view text, AppraisalTimer& out) {
    if (text == "exponential") out = AppraisalTimer::exponential;
    else if (text == "fixed") out = AppraisalTimer::fixed;
    else return false;
    return true;
}

}  // namespace cave
