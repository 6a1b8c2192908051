#pragma once
// The instructor's console as an input device, "console.0": one line per console action
// (console_actions(): console.0.pause, console.0.escalate, ...), pressed for one step when
// the instructor's request comes in. It is polled on the session's thread like the
// scripted keyboard, so an action enters the session on the next step exactly as an F-key
// does -- and, being a device, it is recorded with the rest and replayed as that device.
#include <memory>

#include "cave/console/console_channel.hpp"
#include "cave/hal/device.hpp"

namespace cave {

inline constexpr const char* console_device_id = "console.0";

std::unique_ptr<Device> make_console_device(std::shared_ptr<ConsoleChannel> channel);

}  // namespace cave
