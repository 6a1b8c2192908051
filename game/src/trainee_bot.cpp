#include "trainee_bot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "training_game.hpp"

namespace cave {

BotProfile parse_bot_profile(const std::string& name) {
    if (name == "pass") return BotProfile::pass;
    if (name == "aim-high") return BotProfile::aim_high;
    if (name == "squeeze-first") return BotProfile::squeeze_first;
    if (name == "no-sweep") return BotProfile::no_sweep;
    throw std::invalid_argument("unknown trainee profile '" + name + "' (there are: pass, aim-high, squeeze-first, no-sweep)");
}

const char* to_string(BotProfile p) {
    switch (p) {
        case BotProfile::pass: return "pass";
        case BotProfile::aim_high: return "aim-high";
        case BotProfile::squeeze_first: return "squeeze-first";
        case BotProfile::no_sweep: return "no-sweep";
    }
    return "?";
}

namespace {
constexpr float arrive_m = 0.25f;
constexpr float pi = 3.14159265f;

float wrap(float a) {
    while (a > pi) a -= 2 * pi;
    while (a < -pi) a += 2 * pi;
    return a;
}
// The heading error towards `target` (radians; + means turn left, counter-clockwise).
float heading_error(const TrainingGame& g, vec2 target) {
    const vec2 d = target - vec2(g.position().x, g.position().z);
    const float wanted = std::atan2(-d.x, -d.y);  // yaw that faces d (0 faces -z)
    return wrap(wanted - g.yaw());
}
}  // namespace

void TraineeBot::steer(const TrainingGame& g, vec2 target, bool walk) {
    const float e = heading_error(g, target);
    // MoveX turns right for +1: a positive (leftward) error wants a negative stick.
    command_.stick.x = std::clamp(-e * 2.5f, -1.0f, 1.0f);
    if (std::abs(command_.stick.x) < 0.2f && std::abs(e) > 0.02f) command_.stick.x = e > 0 ? -0.2f : 0.2f;  // past the dead zone
    if (std::abs(e) < 0.02f) command_.stick.x = 0;
    const float distance = glm::length(target - vec2(g.position().x, g.position().z));
    command_.stick.y = walk && std::abs(e) < 0.3f ? std::clamp(distance * 1.5f, 0.3f, 1.0f) * std::cos(e) : 0.0f;
}

bool TraineeBot::face(const TrainingGame& g, vec2 target) {
    steer(g, target, false);
    return std::abs(heading_error(g, target)) < 0.04f;
}

void TraineeBot::aim_at(const TrainingGame& g, vec3 target) {
    const mat4 rig = g.rig_to_world();
    const vec3 nozzle = vec3(rig * vec4(remote_position_, 1.0f));
    const vec3 world_dir = glm::normalize(target - nozzle);
    command_.aim = glm::normalize(vec3(glm::inverse(rig) * vec4(world_dir, 0.0f)));
}

void TraineeBot::update(const TrainingGame& g, double t) {
    command_.interact = false;
    command_.stick = vec2(0.0f);
    const auto& route = g.scenario().route;
    const vec2 here(g.position().x, g.position().z);
    auto enter = [&](Phase p) {
        phase_ = p;
        phase_since_ = t;
    };
    switch (phase_) {
        case Phase::route: {
            if (step_ >= route.size()) {
                enter(Phase::standoff);
                break;
            }
            const auto& s = route[step_];
            if (glm::length(s.to - here) > arrive_m) {
                steer(g, s.to, true);
                break;
            }
            if (s.action.empty()) ++step_;
            else enter(Phase::act);
            break;
        }
        case Phase::act: {
            // Turn to what to use (a door: towards the next step through it; the
            // extinguisher: to it), then press the button briefly.
            const auto& s = route[step_];
            const vec3 e = g.scenario().extinguisher_position;
            const vec2 look = s.action == "pickup" ? vec2(e.x, e.z) : (step_ + 1 < route.size() ? route[step_ + 1].to : s.to);
            if (!face(g, look)) {
                phase_since_ = t;
                break;
            }
            command_.interact = t - phase_since_ < 0.2;
            if (t - phase_since_ > 0.3) enter(Phase::wait);
            break;
        }
        case Phase::wait:
            // The door swings (1 s); the extinguisher is in hand at once.
            if (t - phase_since_ > (route[step_].action == "open" ? 1.1 : 0.3)) {  // instruct, pickup: at once
                ++step_;
                enter(Phase::route);
            }
            break;
        case Phase::standoff: {
            const auto& so = g.scenario().standoff;
            if (glm::length(so.position - here) > arrive_m) {
                steer(g, so.position, true);
                break;
            }
            if (face(g, vec2(so.target.x, so.target.z))) {
                enter(Phase::fight);
                fight_start_ = t;
            }
            break;
        }
        case Phase::fight: fight(g, t); break;
    }
    if (phase_ != Phase::fight) aim_at(g, vec3(g.position()) + vec3(g.forward().x, 0.0f, g.forward().y) * 3.0f + vec3(0, 0.6f, 0));
}

void TraineeBot::fight(const TrainingGame& g, double t) {
    const double since = t - fight_start_;
    const auto& so = g.scenario().standoff;
    // The drill's timing, seconds after standing at the stand-off facing the fire.
    double pull_at = 0.6, aim_at_s = 1.2, squeeze_at = 2.0;
    if (profile_ == BotProfile::squeeze_first) {
        command_.lever = since > 0.5 && since < 1.5;  // the locked lever: nothing comes
        pull_at = 2.2, aim_at_s = 2.8, squeeze_at = 3.6;
    }
    if (since >= pull_at) command_.pin = true;
    // Aim at the base of what still burns (else where the fire was), sweeping across it.
    const training::FireField& fire = g.fire();
    vec3 base = so.target;
    if (fire.burning()) {
        const Aabb b = fire.burning_bounds();
        base = vec3(b.centre().x, b.min.y + 0.1f, b.centre().z);
    }
    const vec2 to_fire = glm::normalize(vec2(base.x - g.position().x, base.z - g.position().z));
    const vec3 side(-to_fire.y, 0.0f, to_fire.x);
    float sweep = 0;
    if (squeeze_start_ >= 0 && profile_ != BotProfile::no_sweep) {
        const Aabb b = fire.burning_bounds();
        const float half_width = b.empty() ? 0.5f : std::max(0.4f, 0.5f * glm::length(vec2(b.max.x - b.min.x, b.max.z - b.min.z)));
        sweep = half_width * static_cast<float>(std::sin(2.0 * 3.14159265358979 * 0.45 * (t - squeeze_start_)));
    }
    vec3 target = base + side * sweep;
    if (profile_ == BotProfile::aim_high) target += vec3(0, 1.9f, 0);
    if (since >= aim_at_s) aim_at(g, target);
    else aim_at(g, base + vec3(0, 0.8f, 0));
    // Keep squeezing while anything burns or glows, and a moment after.
    if (since >= squeeze_at) {
        const bool needed = !fire.out();
        if (needed) quiet_since_ = -1;
        else if (quiet_since_ < 0) quiet_since_ = t;
        const bool keep = needed || t - quiet_since_ < 1.0;
        command_.lever = keep && g.extinguisher().remaining_kg() > 0;
        if (command_.lever && squeeze_start_ < 0) squeeze_start_ = t;
    }
}

}  // namespace cave
