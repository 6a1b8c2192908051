#include "cave/cluster/screen_assignment.hpp"

#include "cave/core/config.hpp"

namespace cave {

std::vector<std::uint32_t> assign_screens(const DisplayConfig& display, std::uint32_t ranks, const std::string& file) {
    if (ranks == 0) throw ConfigError(file, "", "a cluster needs at least one rank");
    std::vector<std::uint32_t> out;
    out.reserve(display.screens.size());
    // Round-robin counts only the screens without a node, so pinning one screen does not
    // shift the others.
    std::uint32_t next = 0;
    for (std::size_t s = 0; s < display.screens.size(); ++s) {
        const Screen& screen = display.screens[s];
        if (screen.node) {
            if (*screen.node >= ranks)
                throw ConfigError(file, "/screens/" + std::to_string(s) + "/node",
                                  "screen \"" + screen.name + "\" is on node " + std::to_string(*screen.node) + ", but the job has ranks 0.." +
                                      std::to_string(ranks - 1));
            out.push_back(*screen.node);
        } else {
            out.push_back(ranks == 1 ? 0 : 1 + next++ % (ranks - 1));
        }
    }
    return out;
}

std::vector<std::string> screens_of_rank(const DisplayConfig& display, const std::vector<std::uint32_t>& assignment, std::uint32_t rank) {
    std::vector<std::string> names;
    for (std::size_t s = 0; s < display.screens.size() && s < assignment.size(); ++s)
        if (assignment[s] == rank) names.push_back(display.screens[s].name);
    return names;
}

}  // namespace cave
