#pragma once
// `cave debrief`'s console: the same page as a live session's, in debrief mode -- the
// session's timeline, a scrub bar, play at 1x, 2x or 1/2x -- answered from the replay
// (debrief_replay.hpp): GET /api/state?t=S, GET /api/frame?t=S&wall=NAME. The records
// page opens another recorded session in it (POST /api/debrief): a new replay with the
// same options, which takes the old one's place once it is ready.
#include <memory>

#include "cave/console/console_server.hpp"
#include "cave/debrief/debrief_replay.hpp"

namespace cave::debrief {

// `replay` may be none (cave debrief without a recording: the records page opens one).
std::unique_ptr<ConsoleBackend> make_debrief_backend(DebriefOptions options, std::shared_ptr<DebriefReplay> replay);

}  // namespace cave::debrief
