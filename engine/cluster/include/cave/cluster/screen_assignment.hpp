#pragma once
// Which MPI rank draws which screen of a display rig: a screen's "node": k when the
// display config names one, else round-robin over the render ranks 1..N-1 (all on the
// master when it runs alone). Pure; the launcher, the master and every node agree on it
// because they compute it from the same file.
#include <cstdint>
#include <string>
#include <vector>

#include "cave/display/display_config.hpp"

namespace cave {

// One entry per screen, in the display's order: the rank that draws it. Throws
// ConfigError naming `file` (the display config's) and the screen when its "node" is not a
// rank of a job of `ranks`.
std::vector<std::uint32_t> assign_screens(const DisplayConfig& display, std::uint32_t ranks, const std::string& file);

// The screens `rank` draws (names, in the display's order).
std::vector<std::string> screens_of_rank(const DisplayConfig& display, const std::vector<std::uint32_t>& assignment, std::uint32_t rank);

}  // namespace cave
