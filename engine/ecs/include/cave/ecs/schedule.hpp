#pragma once
// Systems run in phases, in a fixed order within each phase:
//   input -> fixed_update (0..n times per frame, at the fixed step) -> late_update -> presentation
// Order inside a phase is (order, registration sequence), never hash-map or pointer order,
// so every run of the same program runs systems in the same sequence.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/ecs/world.hpp"

namespace cave {

class JobSystem;

enum class Phase { input, fixed_update, late_update, presentation };
inline constexpr Phase all_phases[] = {Phase::input, Phase::fixed_update, Phase::late_update, Phase::presentation};
std::string_view to_string(Phase phase);

struct FrameContext {
    double dt = 0;  // seconds: the fixed step in fixed_update, the frame time elsewhere
    double time = 0;  // simulation time in seconds at the start of this step/frame
    double alpha = 0;  // presentation interpolation between the last two fixed steps
    std::uint64_t frame = 0;  // presentation frame number
    std::uint64_t step = 0;  // fixed step number (in fixed_update)
    JobSystem* jobs = nullptr;  // may be null: run serially
};

using SystemFn = std::function<void(World&, const FrameContext&)>;

class Schedule {
public:
    struct System {
        std::string name;
        Phase phase;
        int order;
        std::uint64_t sequence;
        SystemFn fn;
    };

    void add(Phase phase, std::string name, SystemFn fn, int order = 0);
    bool remove(std::string_view name);

    // Runs one phase's systems; the world's deferred commands are flushed after each.
    void run_phase(Phase phase, World& world, const FrameContext& context);

    // One presentation frame: input, as many fixed steps as the clock allows, late
    // update, presentation. Returns the number of fixed steps run.
    int run_frame(World& world, FixedStepClock& clock, Nanoseconds frame_time, JobSystem* jobs = nullptr);

    std::vector<const System*> systems(Phase phase) const;
    std::uint64_t frames_run() const { return frame_; }

private:
    std::vector<System> systems_;  // kept sorted by (phase, order, sequence)
    std::uint64_t next_sequence_ = 0;
    std::uint64_t frame_ = 0;
};

}  // namespace cave
