#include "cave/training/score.hpp"

#include <algorithm>
#include <cmath>

namespace cave::training {

namespace {
// The relights' penalty, then the sum, from 0 to 100.
Score total_of(Score& s, const ScoreInput& in) {
    const auto relights = in.rekindles + in.flashbacks;
    if (relights > 0) s.items.push_back({"rekindles_flashbacks", -std::min(15.0, 3.0 * relights), 0});
    double total = 0;
    for (const ScoreItem& i : s.items) total += i.points;
    s.total = static_cast<int>(std::lround(std::clamp(total, 0.0, 100.0)));
    return s;
}
}  // namespace

Score score_session(const ScoreInput& in) {
    Score s;
    auto add = [&](std::string name, double points, double max) { s.items.push_back({std::move(name), points, max}); };
    if (in.evacuated_share) add("outcome", 40.0 * std::clamp(static_cast<double>(*in.evacuated_share), 0.0, 1.0), 40);
    else add("outcome", in.extinguished ? 40.0 : 30.0 * std::clamp(static_cast<double>(in.knocked_down_share), 0.0, 1.0), 40);
    if (in.kitchen && in.kitchen->blanket) {
        const ScoreInput::Kitchen& k = *in.kitchen;
        add("stove_off", k.power_off_first ? 20.0 : 0.0, 20);
        add("blanket_cover", 20.0 * std::clamp(k.cover_when_laid, 0.0, 1.0), 20);
        add("blanket_left_on", k.lifted_hot ? 0.0 : 20.0, 20);
        return total_of(s, in);
    }
    if (in.kitchen && !in.kitchen->power_off_first) add("stove_left_on", -10, 0);
    if (in.kitchen && in.kitchen->water_on_oil) add("water_on_oil", -20, 0);
    if (in.kitchen && in.kitchen->splashed) add("oil_splashed", -10, 0);
    add("pass_steps", 8.0 * in.pass.steps_done(), 32);
    add("pass_order", in.pass.in_order() ? 8.0 : 0.0, 8);
    double standoff = 0;
    if (const auto m = in.pass.mean_standoff_m()) {
        const double d = *m;
        standoff = d < 1.5 ? 10.0 * std::max(0.0, (d - 0.5) / 1.0) : d <= 4.0 ? 10.0 : 10.0 * std::max(0.0, (6.0 - d) / 2.0);
    }
    add("standoff", standoff, 10);
    add("agent_on_base", in.agent.used > 0 ? 10.0 * std::clamp(in.agent.on_base / in.agent.used, 0.0, 1.0) : 0.0, 10);
    if (in.pass.squeezed_before_pull) add("squeezed_before_pull", -10, 0);
    return total_of(s, in);
}

}  // namespace cave::training
