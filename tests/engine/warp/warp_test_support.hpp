#pragma once
// The warp tests' shared helper: what a loader says of a file.
#include <functional>
#include <string>

#include "cave/core/config.hpp"

namespace cave::test {

// The ConfigError `load` throws ("(loaded)" when it does not).
inline std::string config_error_of(const std::function<void()>& load) {
    try {
        load();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "(loaded)";
}

}  // namespace cave::test
