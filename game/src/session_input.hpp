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
#include "cave/record/mcap_reader.hpp"

namespace cave {

class SessionInput {
public:
    explicit SessionInput(std::shared_ptr<const McapReader> recording);

    // Delivers the samples due up to `step_end` (session time from the start).
    void step(Nanoseconds step_end);

    const std::optional<HeadPose>& head() const { return head_; }  // latest confident head pose
    std::uint64_t digest() const { return digest_; }
    std::uint64_t samples() const { return samples_; }
    bool finished() const { return hub_.all_finished(); }
    const DeviceHub& hub() const { return hub_; }

private:
    std::shared_ptr<const McapReader> recording_;
    ManualTimeSource clock_;
    DeviceHub hub_;
    std::vector<std::uint8_t> scratch_;
    std::optional<HeadPose> head_;
    std::uint64_t digest_;
    std::uint64_t samples_ = 0;
};

}  // namespace cave
