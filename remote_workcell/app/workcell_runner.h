#pragma once
// The remote workcell as one object: the Bullet world (true objects), the joint servo and hybrid
// controller, the interpreter and the reliable command receiver, stepped together on the
// simulation clock. The app drives it from DDS (distributed) or from a program file (offline);
// experiments drive it in-process. No DDS and no wall clock inside.

#include "common/robot/robot_model.h"
#include "common/scenario/scenario.h"
#include "common/transport/messages.h"
#include "common/transport/reliable.h"
#include "remote_workcell/app/execution_log.h"
#include "remote_workcell/control/hybrid_controller.h"
#include "remote_workcell/faults/fault_injector.h"
#include "remote_workcell/interpreter/interpreter.h"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::sim {
class WorkcellSim;
}

namespace teleprog::workcell {

struct RunnerOptions {
  double state_period_s = 0.5;   ///< WorkcellState rate (sparse downlink, §4.8)
  /// A failed status is sent again after this long [s] (doubling each time) until the station
  /// shows it knows: an environment request naming it, a resume past it or an abort. 0: never
  /// (a lossless link). About the first retransmit timeout of the link (the round trip plus the
  /// serialisation of the status and the station's answer).
  double failure_repeat_s = 0.0;
  /// Link-loss watchdog: after this long without any message from the station [s] the workcell
  /// stops what it is doing and holds position (the running command fails "link lost"; when
  /// idle, the next command to start does) until the operator's resume. 0: off. Pair with the
  /// station's heartbeat (SupervisorConfig::heartbeat_s) well below it.
  double watchdog_s = 0.0;
  /// The execution log (execution_log.h): written before every acknowledgement and result; when
  /// it already holds a run, the workcell restarts from it: the same next expected command, the
  /// arm and objects where the log left them, the command that was executing failed
  /// ("interrupted by a workcell restart") and those acknowledged but not started discarded, so
  /// none runs twice and the station learns the fate of each. "": no log.
  std::string execution_log;
  std::string source = "workcell";
  /// Keep a CommandResult row for every command (results(): --results, tests). Off, a row goes
  /// once its command is final, so that a workcell serving a long mission does not grow with it
  /// (the execution log is the record).
  bool keep_results = true;
  /// Initial joints; default: the flange pointing down above the first fixed object.
  std::optional<robot::Joints> q0;
};

/// The result of one executed (or refused) command, for --results.
struct CommandResult {
  std::uint64_t stream_id = 0;
  std::uint64_t seq = 0;
  std::uint32_t index = 0;
  std::string text;                 ///< canonical text
  std::string status;               ///< accepted, rejected, started, done, failed, discarded
  std::string termination;
  std::string reason;
  transport::PoseValue achieved_pose;
  std::array<double, 6> peak_wrench{};   ///< largest |component| in the task frame (signed)
  std::array<double, 6> final_wrench{};
  double started_s = -1, finished_s = -1;
};

/// One row of the control-rate trace (--trace).
struct TraceRow {
  double t_s;
  geometry::Pose X_WE;
  geometry::Vector6 wrench_S;
  std::uint64_t seq;
};

class WorkcellRunner {
 public:
  /// @throws std::invalid_argument (bad model, scenario or q0) naming the problem.
  WorkcellRunner(const scenario::Scenario& scenario, const robot::RobotModel& model,
                 RunnerOptions options = {});
  ~WorkcellRunner();
  WorkcellRunner(const WorkcellRunner&) = delete;
  WorkcellRunner& operator=(const WorkcellRunner&) = delete;

  /// Handles an uplink message (CommandStream, OperatorControl); returns what to send back.
  std::vector<transport::Message> on_message(const transport::Message& message);
  /// Feeds one command directly (program mode), as the reliable protocol would deliver it.
  std::vector<transport::Message> feed(std::uint64_t stream_id, std::uint32_t index,
                                       const lang::Command& command);
  /// Advances the simulation by at least dt_s (whole physics steps); returns the downlink
  /// messages produced (statuses, alerts, state, environment updates).
  std::vector<transport::Message> step(double dt_s);

  double time_s() const;
  double physics_dt_s() const;
  /// Nothing queued, nothing running.
  bool idle() const;

  // Idle jumps (tools/run/rig.h; workcell_runner_idle.cpp).
  /// Idle, and nothing moves: the arm's joints, the wrist's deflection, the fingers and every
  /// object are still (below kRestSpeed over the last physics step).
  bool at_rest() const;
  /// Mission time at which step() emits the next WorkcellState (once time_s() reaches it).
  double next_state_s() const { return next_state_s_; }
  /// The first time at which step() does something of its own while at rest: the next
  /// WorkcellState, the repeat of an unanswered failure, the watchdog's trip.
  double next_own_event_s() const;
  /// Advances the clock by `steps` physics steps without simulating them, for a workcell
  /// at_rest(): only the sensor noise is drawn as the steps would draw it, so the readings after
  /// the jump are those of a stepped run. Nothing is emitted (the caller stops before the next
  /// state is due). Precondition: at_rest().
  void skip_steps(long steps);
  /// Joint and object speeds, and wrist and finger rates, below which the workcell is at rest
  /// [rad/s, m/s]: over a 0.5 s jump such a drift stays below a micrometre.
  static constexpr double kRestSpeed = 1e-6;
  bool halted() const { return interpreter_.halted(); }
  /// One row per command (RunnerOptions::keep_results; else only the commands not yet final).
  const std::vector<CommandResult>& results() const { return results_; }
  /// Enables recording a TraceRow every physics step.
  void enable_trace(bool on) { trace_on_ = on; }
  std::vector<TraceRow> take_trace();
  const sim::WorkcellSim& simulation() const { return *sim_; }
  /// The scenario's injected errors (workcell.faults): how many motions drew and failed.
  const faults::FaultInjector& faults() const { return faults_; }
  interpreter::Observation observe() const;

 private:
  void record(const transport::CommandStatus& status, const lang::Command* command);
  /// Drops a final command's row (RunnerOptions::keep_results off).
  void forget_result(std::map<std::uint64_t, std::size_t>::iterator it);
  void on_stream(const transport::CommandStream& stream, std::vector<transport::Message>& messages);
  void deliver(const std::vector<transport::CommandReceiver::Delivered>& delivered,
               std::vector<transport::Message>& messages);
  /// The operator's resume at next_seq (stale copies of an earlier one are ignored).
  void resume(std::uint64_t next_seq, std::vector<transport::Message>& messages);
  /// A restarted station joins (OperatorControl kResync, messages.h): halt, discard, answer.
  void join(const transport::OperatorControl& control, std::vector<transport::Message>& messages);
  transport::WorkcellState workcell_state();
  void repeat_failure(std::vector<transport::Message>& messages);
  void watch_link(std::vector<transport::Message>& messages);
  void log_status(const transport::CommandStatus& status);
  /// Restores what a log of an earlier run says (constructor); the messages go with the first step.
  void restart_from(const ExecutionReplay& replay);
  transport::Alert alert(transport::Alert::Severity severity, const std::string& code, const std::string& text) const;
  /// The controller compensates the weight of what the gripper holds (checked after every
  /// primitive).
  void update_payload();
  /// Debug log of a finished primitive: its message, the flange and the held object.
  void log_finish(std::uint64_t seq, const control::Report& report) const;
  void emit(const interpreter::Output& out, std::vector<transport::Message>& messages);
  transport::EnvironmentUpdate environment_update(const std::string& reason, std::uint64_t seq,
                                                  bool touched_only) const;
  control::ControllerInput controller_input() const;

  scenario::Scenario scenario_;
  robot::RobotModel model_;
  RunnerOptions options_;
  std::unique_ptr<sim::WorkcellSim> sim_;
  std::unique_ptr<control::HybridController> controller_;
  interpreter::Interpreter interpreter_;
  faults::FaultInjector faults_;
  transport::CommandReceiver receiver_;
  std::map<std::uint64_t, std::size_t> result_index_;  // seq -> results_
  std::map<std::uint64_t, lang::Command> commands_;     // seq -> command, until its first result row
  std::vector<CommandResult> results_;
  std::vector<TraceRow> trace_;
  bool trace_on_ = false;
  std::string payload_object_;  // what the controller's payload compensation is for
  bool running_primitive_ = false;
  double next_state_s_ = 0.0;
  void note_motion(const geometry::Vector6& deflection_before, double opening_before_m);
  double last_rate_ = 1.0;  // the wrist's and the fingers' fastest rate over the last step (at_rest)
  double last_uplink_s_ = 0.0;      // when the last uplink message arrived
  std::uint64_t resumed_to_seq_ = 0;  // the last resume acted on: copies at or below it are ignored
  std::uint64_t halted_at_seq_ = 0;  // the highest failed seq: resumes at or below it are stale
  std::uint64_t joined_incarnation_ = 0;  // the last station that joined (kResync's stream_id)
  bool join_pending_ = false;             // it joined and has not resumed yet
  std::uint64_t join_stopped_seq_ = 0;    // the command a join stopped (its failure is no error)
  struct Failure {
    transport::CommandStatus status;
    double next_s;    // when it goes again
    double period_s;  // doubles after each repeat
  };
  std::optional<Failure> failure_;  // the failure the station has not yet shown it knows
  bool link_lost_ = false;           // the watchdog tripped; cleared by the next uplink message
  bool hold_armed_ = false;          // the next command to start is held; cleared by a resume
  std::unique_ptr<ExecutionLog> log_;
  std::vector<transport::Message> startup_;  // what a restart says, sent with the first step
  std::uint64_t state_seq_ = 1, status_seq_ = 1, env_seq_ = 1, alert_seq_ = 1;
};


}  // namespace teleprog::workcell
