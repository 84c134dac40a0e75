#include "operator_station/operator/scripted_client.h"

#include <algorithm>
#include <stdexcept>

namespace teleprog::scripted {
namespace {

Plan non_empty(Plan plan) {
  if (plan.steps.empty()) throw std::invalid_argument(plan.where.str() + ": the plan has no steps");
  return plan;
}

}  // namespace

ScriptedClient::ScriptedClient(Plan plan, const master::LoopParams& loop) : op_(non_empty(std::move(plan)), loop) {}

session::SessionInput ScriptedClient::input(const session::SessionOutput& seen, double now_s) {
  if (seen.joins != joins_seen_) {
    // The station joined a mission in progress: E is where the workcell holds it. The step
    // under way starts again from there.
    joins_seen_ = seen.joins;
    op_.restart_step(static_cast<std::size_t>(op_.current_step()));
  }
  if (seen.recoveries != recoveries_seen_) {
    // The session corrected its model after a remote error: re-run the step it rolled back to.
    recoveries_seen_ = seen.recoveries;
    if (seen.restart_step) op_.restart_step(static_cast<std::size_t>(*seen.restart_step));
  }
  const OperatorOutput& out = op_.step(seen.seen);
  session::SessionInput in;
  in.now_s = now_s;
  in.op = out.input;
  const Plan& plan = op_.plan();
  const int last = static_cast<int>(plan.steps.size()) - 1;
  in.step.id = std::min(op_.current_step(), last);
  in.step.needs_contact = needs_contact(plan.steps[static_cast<std::size_t>(in.step.id)].action);
  in.step.fallback = restart_fallback(plan, in.step.id);
  if (op_.failed()) in.task_failed = op_.failure();
  in.task_done = op_.done();
  return in;
}

}  // namespace teleprog::scripted
