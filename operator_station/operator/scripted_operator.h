#pragma once
// The scripted operator (seed §4.3; used by scenarios and experiments): follows a plan
// (plan.h, docs/plan_schema.md) by producing handle readings (f, τ) for master::KinestheticLoop
// at a human-like speed and input rate, with seeded hand tremor.
//
// Model. The operator is a trained user who knows its device: it wants the slave wrist E to move
// along a straight line (and rotate about a fixed axis) towards the step's goal with a trapezoid
// speed profile (normalised progress speed, ramp time `ramp_time_s`), re-aimed every reading from
// the achieved pose (closed loop, as a human watching the display). The wanted wrist velocity in
// W is mapped to the handle frame H through R_WE, WorkspaceScaling (R_EH, translation scale) and
// inverted through the input pipeline exactly: the operator mirrors the pipeline's first-order
// smoother for its intended motion and inverts gain and deadband, so in free space the achieved
// wrist rate equals the intended one. Tremor (a band-limited hand-position offset, tremor.h) is
// added on top as a raw hand rate, so the pipeline's smoother filters it as it would a hand's.
//
// Step boundaries carry the discrete actions as events (master::OperatorEvent) in the reading
// for the station to apply before the loop step: mode selections, grasp/release, insert
// requests. Steps complete by
// their goal (pose reached, distance travelled, angle turned) or until-condition (contact with X,
// contact type Y) and fail on timeout, when exceeding max_distance_m / max_angle_rad, or when a
// slide/pivot starts without a contact. Each step lasts at least one reading. A slide or pivot
// frozen by a renewed contact selects its mode again; a pivot moves the wrist rigidly about the
// contact point (the pivot filter maps wrist translations to rotations, seed Eq. 16-18); a
// slide presses into the contact normals so that tremor does not lift it off.
//
// A plain object: no clock (time is counted in loop periods), no thread, no I/O.

#include "operator_station/master/operator_io.h"
#include "operator_station/master/station_loop.h"
#include "operator_station/operator/plan.h"
#include "operator_station/operator/tremor.h"

#include <string>
#include <vector>

namespace teleprog::scripted {

struct OperatorOutput {
  /// The handle reading for this loop cycle and the step boundary's events.
  master::OperatorInput input;
  int events_step = -1;         ///< the plan step the events belong to (-1: no events)
  bool new_reading = false;     ///< an input-rate tick: a new reading was made this cycle
  int completed_step = -1;      ///< step completed at this cycle's observation (-1: none)
  int failed_step = -1;         ///< step that failed at this cycle's observation (-1: none)
  Vector3 intended_v_W = Vector3::Zero();  ///< intended wrist velocity (no tremor) [m/s], W
  Vector3 intended_w_W = Vector3::Zero();  ///< intended wrist angular velocity [rad/s], W
  Vector3 tremor_p_H = Vector3::Zero();    ///< hand tremor offset at this reading [m], H
  Vector3 tremor_r_H = Vector3::Zero();    ///< hand tremor rotation offset [rad], H
};

class ScriptedOperator {
 public:
  /// `loop` gives the loop period, input pipeline and master-slave scaling the readings are for.
  /// @throws std::invalid_argument when the input rate exceeds the loop rate, a gain is zero,
  /// or the configured speeds exceed what the input pipeline passes (its max speeds).
  ScriptedOperator(Plan plan, const master::LoopParams& loop);

  /// One loop cycle (call once per station cycle, before it): observes the virtual world after
  /// the last cycle (E's pose, held object, body poses, contacts, constraints, mode) and returns
  /// the handle reading and events. New readings are made at the input rate; between them the
  /// last reading is held and no events are emitted.
  const OperatorOutput& step(const master::Observation& seen);

  /// Index of the step being executed (== plan().steps.size() when done).
  int current_step() const { return current_; }
  bool done() const { return current_ >= static_cast<int>(plan_.steps.size()); }
  bool failed() const { return failed_; }
  /// Why the last failure happened: "plan step 2 (approach at FILE:LINE:COL): ..." ("" if none).
  const std::string& failure() const { return failure_; }
  /// Stops moving (zero readings) until restart_step, e.g. on an alert from the remote site.
  void hold() { holding_ = true; }
  bool holding() const { return holding_; }
  /// Re-runs step `index` from its start (goals recomputed from the world at its next reading,
  /// e.g. after the model was updated), clearing a failure or hold. Later steps follow as usual.
  /// @throws std::out_of_range when index >= number of steps.
  void restart_step(std::size_t index);

  const Plan& plan() const { return plan_; }
  /// Time since construction, counted in loop periods [s].
  double time_s() const { return static_cast<double>(cycle_) * dt_loop_; }

 private:
  struct StepState {
    bool started = false;
    double t_start_s = 0;
    Pose X_WE_start = Pose::Identity();
    Pose X_WE_goal = Pose::Identity();
    double u = 0;  // normalised speed in [0, 1]
    std::vector<std::pair<std::pair<int, int>, world::ContactType>> contacts_at_start;
    std::string held_at_start;  // what the world held when the step started
  };
  void start_step(const master::Observation& seen);
  /// 1 complete, -1 failed (failure_ set), 0 running.
  int evaluate_step(const master::Observation& seen);
  void intend(const master::Observation& seen, double dt_reading_s);
  void make_reading(const Pose& X_WE, double t_s, int hold_cycles);
  void fail(const std::string& why);
  /// Appends an event of this cycle's reading, for the current step.
  master::OperatorEvent& emit(master::OperatorEventKind kind);
  bool contact_condition(const Until& u, const master::Observation& seen) const;
  int reading_index(long long cycle) const;

  Plan plan_;
  master::LoopParams loop_;
  double dt_loop_;
  Tremor tremor_p_, tremor_r_;
  long long cycle_ = 0;
  int current_ = 0;
  bool failed_ = false, holding_ = false;
  std::string failure_;
  StepState st_;
  Vector3 v_W_ = Vector3::Zero(), w_W_ = Vector3::Zero();  // intended rates for this reading
  Vector3 mirror_v_H_ = Vector3::Zero(), mirror_w_H_ = Vector3::Zero();  // pipeline smoother (intent)
  Vector3 tremor_p_prev_ = Vector3::Zero(), tremor_r_prev_ = Vector3::Zero();
  bool first_reading_ = true;
  OperatorOutput out_;
};

}  // namespace teleprog::scripted
