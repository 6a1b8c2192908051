#include "cave/core/view.hpp"

namespace cave {

const char* to_string(Eye eye) {
    switch (eye) {
        case Eye::mono: return "mono";
        case Eye::left: return "left";
        case Eye::right: return "right";
    }
    return "?";
}

}  // namespace cave
