#pragma once
// The training score, 0..100, from what the session measured. The weights are the
// instructor's view of a good drill (docs/training.md):
//   outcome      40  the fire is out (partly: the share of the fire's peak that was knocked down);
//                    in an evacuation, the share of the people who got out
//   PASS         32  8 for each step detected ...
//   order         8  ... and 8 more when they came in order
//   stand-off    10  full between 1.5 and 4 m (closer is dangerous, farther wastes agent)
//   on the base  10  the share of the agent that reached the flames' base
// minus 10 for squeezing the locked lever before pulling the pin, and 3 for each
// rekindle or flashback (at most 15). In the kitchen (a pan of oil): a fire put out with
// the blanket scores the drill instead of PASS, the stand-off and the agent:
//   stove off    20  the power switched off before the pan was covered
//   covered      20  the share of the pan's rim the blanket covered when let go
//   left on      20  the blanket not lifted while the oil was still hot
// and with an extinguisher the stove left on costs 10, splashing the oil (wet chemical from
// too near) 10 and water on the oil 20.

#include <optional>
#include <string>
#include <vector>

#include "cave/training/extinguisher.hpp"
#include "cave/training/fire_field.hpp"
#include "cave/training/pass_detector.hpp"

namespace cave::training {

struct ScoreInput {
    bool extinguished = false;
    // An evacuation: the share of the people out makes the outcome's points instead.
    std::optional<float> evacuated_share;
    float knocked_down_share = 0;  // 1 - (intensity at the end / peak intensity)
    PassResult pass;
    AgentAccount agent;
    std::uint32_t rekindles = 0, flashbacks = 0;
    struct Kitchen {
        bool blanket = false;  // the drill was the blanket's (no extinguisher used)
        bool power_off_first = false;  // before the pan was covered or the agent came
        double cover_when_laid = 0;
        bool lifted_hot = false;
        bool water_on_oil = false;
        bool splashed = false;
    };
    std::optional<Kitchen> kitchen;
};

struct ScoreItem {
    std::string name;
    double points = 0, max = 0;
};

struct Score {
    int total = 0;
    std::vector<ScoreItem> items;
};

Score score_session(const ScoreInput& in);

}  // namespace cave::training
