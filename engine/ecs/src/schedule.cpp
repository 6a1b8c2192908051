#include "cave/ecs/schedule.hpp"

#include <algorithm>
#include <stdexcept>

namespace cave {

std::string_view to_string(Phase phase) {
    switch (phase) {
        case Phase::input: return "input";
        case Phase::fixed_update: return "fixed_update";
        case Phase::late_update: return "late_update";
        case Phase::presentation: return "presentation";
    }
    return "?";
}

void Schedule::add(Phase phase, std::string name, SystemFn fn, int order) {
    if (!fn) throw std::invalid_argument("Schedule: system '" + name + "' has no function");
    for (const auto& s : systems_) {
        if (s.name == name) throw std::invalid_argument("Schedule: a system named '" + name + "' already exists");
    }
    systems_.push_back(System{std::move(name), phase, order, next_sequence_++, std::move(fn)});
    std::stable_sort(systems_.begin(), systems_.end(), [](const System& a, const System& b) {
        if (a.phase != b.phase) return a.phase < b.phase;
        if (a.order != b.order) return a.order < b.order;
        return a.sequence < b.sequence;
    });
}

bool Schedule::remove(std::string_view name) {
    auto it = std::find_if(systems_.begin(), systems_.end(), [&](const System& s) { return s.name == name; });
    if (it == systems_.end()) return false;
    systems_.erase(it);
    return true;
}

void Schedule::run_phase(Phase phase, World& world, const FrameContext& context) {
    world.flush();
    for (auto& system : systems_) {
        if (system.phase != phase) continue;
        system.fn(world, context);
        world.flush();
    }
}

int Schedule::run_frame(World& world, FixedStepClock& clock, Nanoseconds frame_time, JobSystem* jobs) {
    FrameContext context;
    context.frame = frame_;
    context.jobs = jobs;
    context.dt = ns_to_seconds(frame_time);
    context.time = ns_to_seconds(clock.simulation_time());
    run_phase(Phase::input, world, context);

    const std::uint64_t first_step = clock.steps_taken();
    const int steps = clock.advance(frame_time);
    FrameContext fixed = context;
    fixed.dt = clock.step_seconds();
    for (int i = 0; i < steps; ++i) {
        fixed.step = first_step + static_cast<std::uint64_t>(i);
        fixed.time = ns_to_seconds(static_cast<Nanoseconds>(fixed.step) * clock.step());
        run_phase(Phase::fixed_update, world, fixed);
    }

    context.alpha = clock.alpha();
    context.time = ns_to_seconds(clock.simulation_time());
    run_phase(Phase::late_update, world, context);
    run_phase(Phase::presentation, world, context);
    ++frame_;
    return steps;
}

std::vector<const Schedule::System*> Schedule::systems(Phase phase) const {
    std::vector<const System*> out;
    for (const auto& s : systems_) {
        if (s.phase == phase) out.push_back(&s);
    }
    return out;
}

}  // namespace cave
