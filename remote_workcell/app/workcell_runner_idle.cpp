// WorkcellRunner's idle jumps (workcell_runner.h, tools/run/rig.h): when is nothing moving, and how
// a jump advances the clock as stepping would have.
#include "remote_workcell/app/workcell_runner.h"

#include "remote_workcell/app/error_report.h"
#include "remote_workcell/sim/workcell_sim.h"

#include <algorithm>
#include <cmath>

namespace teleprog::workcell {

void WorkcellRunner::note_motion(const geometry::Vector6& deflection_before, double opening_before_m) {
  const double dt = sim_->dt_s();
  const double wrist = (sim_->wrist_deflection() - deflection_before).cwiseAbs().maxCoeff() / dt;
  const double fingers = std::abs(sim_->gripper().opening_m - opening_before_m) / dt;
  last_rate_ = std::max(wrist, fingers);
}

bool WorkcellRunner::at_rest() const {
  if (!idle() || controller_->running() || last_rate_ >= kRestSpeed) return false;
  if (sim_->qd().cwiseAbs().maxCoeff() >= kRestSpeed) return false;
  // A contact of the tool (or of what it holds) is where the physics amplifies the smallest
  // difference: a resting contact keeps being solved, so no jump while one exists.
  if (!touched_objects(*sim_).empty()) return false;
  const std::string held = sim_->gripper().grasped;
  for (const auto& o : sim_->objects()) {
    // An object left alone must be asleep (the physics then does not integrate it at all); the
    // held one rides on the still tool.
    if (o.fixed || o.name == held) continue;
    if (!o.sleeping || o.v_W.norm() >= kRestSpeed || o.w_W.norm() >= kRestSpeed) return false;
  }
  return true;
}

double WorkcellRunner::next_own_event_s() const {
  double next = next_state_s_;
  if (failure_ && options_.failure_repeat_s > 0) next = std::min(next, failure_->next_s);
  if (options_.watchdog_s > 0 && !link_lost_) next = std::min(next, last_uplink_s_ + options_.watchdog_s);
  return next;
}

void WorkcellRunner::skip_steps(long steps) {
  for (long i = 0; i < steps; ++i) {
    // What an idle step() reads from the noisy sensor: observe() and the controller's input.
    (void)sim_->wrench_S();
    (void)sim_->wrench_S();
  }
  sim_->skip_steps(steps);
}

}  // namespace teleprog::workcell
