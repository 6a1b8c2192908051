#pragma once
// The instructor's keys scripted for a session on simulated devices (`cave run --bot
// --instructor F3@40,F2@25`): a keyboard device, id "keyboard" with the GLFW keyboard's
// stream, that presses each key at its time for a tenth of a second. Recorded like the
// real keyboard, so the replay repeats the instructor's actions exactly.
#include <memory>
#include <string>
#include <vector>

#include "cave/hal/device.hpp"

namespace cave {

struct ScriptedKey {
    double at_s = 0;
    std::string key;  // a GLFW key name: F1 .. F12, A, Space, ...
};

// "KEY@SECONDS,..." in any order; throws std::invalid_argument naming what is wrong.
std::vector<ScriptedKey> parse_key_script(const std::string& text);
std::unique_ptr<Device> make_scripted_keyboard(std::vector<ScriptedKey> keys);

}  // namespace cave
