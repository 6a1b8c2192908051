#pragma once
// `cave run`'s third step: what a session that ran says -- DIR/summary.json (its keys are
// fixed: other tools read them), the summary on stdout (text, or the same JSON with
// --json), a training scenario's report (DIR/report.json and report.html) and outcome
// line, and `state-hash: HEX` as the last line of the text output.
#include <chrono>
#include <iosfwd>

#include "cave/core/config.hpp"
#include "cave/run/run_plan.hpp"
#include "cave/session/session.hpp"

namespace cave {

// The summary as summary.json holds it.
Json run_summary(const RunPlan& plan, const Session& session, const SessionResult& result);

// Writes summary.json (and a scenario's report, attached to the session's recording, which
// is then closed, and adds its training record where the plan says -- with the recording's
// SHA-256 as closed: `started_at` is when the session began) and prints the summary to `out`; returns
// the exit status: 1 when a file cannot be written, the record cannot be added or Vulkan
// reported validation errors (said on stderr), else 0.
int report_run(const RunPlan& plan, Session& session, const SessionResult& result, bool json, std::ostream& out,
               std::chrono::system_clock::time_point started_at = std::chrono::system_clock::now());

}  // namespace cave
