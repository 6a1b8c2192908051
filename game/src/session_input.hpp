#pragma once
// Recorded devices feeding a session. The recording's devices become replay devices on a
// hub whose clock is the simulation's: every fixed step polls them up to the step's end
// and applies what arrived (lock-step: the same recording gives the same steps, whatever
// the machine or thread count). The tracked head pose drives the display rig; every
// sample goes into a digest that joins the session's state hash.
#include <memory>
#include <optional>
#include <vector>

#include "cave/display/rig.hpp"
#include "cave/hal/device_hub.hpp"
#include "cave/input/action_map.hpp"
#include "cave/record/mcap_reader.hpp"
#include "cave/record/replay.hpp"

namespace cave {

class SessionInput {
public:
    SessionInput(std::shared_ptr<const McapReader> recording, ActionMapConfig actions, ReplayOptions options = {});

    // Delivers the samples due up to `step_end` (session time from the start) to the
    // action map and updates it for a step of `dt` seconds.
    void step(Nanoseconds step_end, double dt);

    // The tracked head pose; none until the tracker has streamed a confident one.
    std::optional<HeadPose> head() const;
    const ActionMap& actions() const { return actions_; }
    // Seconds each button action was held, in configuration order.
    const std::vector<double>& held_seconds() const { return held_seconds_; }
    std::uint64_t digest() const { return digest_; }
    std::uint64_t samples() const { return samples_; }
    bool finished() const { return hub_.all_finished(); }
    const DeviceHub& hub() const { return hub_; }

private:
    std::shared_ptr<const McapReader> recording_;
    ManualTimeSource clock_;
    DeviceHub hub_;
    std::vector<std::uint8_t> scratch_;
    ActionMap actions_;
    std::vector<double> held_seconds_;
    std::uint64_t digest_;
    std::uint64_t samples_ = 0;
};

}  // namespace cave
