#pragma once
// The debrief's replay process: it plans the recording's replay exactly as `cave run
// --replay FILE` does (single-threaded, the renderer deferred), runs it through once, and
// keeps a snapshot of the simulation every few seconds of session time -- each a process
// forked at that frame and parked there. It then answers the server's requests on `fd`:
// a state or a frame at presentation frame N goes to the last snapshot at or before N,
// which forks again; the fork replays from the snapshot to N (at most the snapshots'
// spacing), opens the renderer if it is a frame, answers, and ends. The snapshot itself
// never moves on, so any seek costs at most one spacing of replay.
//
// Why processes: a fork is an exact copy of the simulation -- its entities, the game, the
// replay's cursor, the random generators -- with no serialiser to keep in step with them.
// It is only safe while one thread runs, so the replay runs with one thread and opens no
// renderer (lavapipe starts threads) until a fork that will answer a frame has been made.
#include "cave/debrief/debrief_options.hpp"

namespace cave::debrief {

// Runs until the server closes `fd`; the exit status. Sends `ready` (the debrief's info:
// {"duration_s", "fps", "frames", "events", "walls", "viewports", "plan", "scenario",
// "trainee", "recording", "snapshots"}) once the recording has run through, or `failed`
// with the reason (a file that is not a recording, a recording of nothing to show).
int run_replay_worker(const DebriefOptions& options, int fd);

}  // namespace cave::debrief
