#pragma once
// The scripted operator (scripted_operator.h) as a client of the station session
// (operator_station/session/station_session.h): every cycle it observes the session's output and
// gives the session its input — the handle reading and events, the plan step it is in (with the
// plan's restart rule for rollbacks), and whether the plan is done or failed — and it restarts the
// plan step a recovery asks for.
//
//   scripted::ScriptedClient client(plan, loop_params);
//   while (session.cycle_due(now)) session.step(client.input(session.output(), now));

#include "operator_station/operator/scripted_operator.h"
#include "operator_station/session/session_io.h"

namespace teleprog::scripted {

class ScriptedClient {
 public:
  /// @throws std::invalid_argument from ScriptedOperator; when the plan has no steps.
  ScriptedClient(Plan plan, const master::LoopParams& loop);

  /// The input for the cycle due at now_s, from what the session shows now.
  session::SessionInput input(const session::SessionOutput& seen, double now_s);

  const ScriptedOperator& op() const { return op_; }

 private:
  ScriptedOperator op_;
  int recoveries_seen_ = 0;
  int joins_seen_ = 0;
};

}  // namespace teleprog::scripted
