#pragma once
// The operator station's live session (seed §3.1, §4.3-§4.10, §8): the operator works in the
// virtual copy of the remote site (virtual_site.h) through the kinesthetic loop, the command
// generator turns every cycle into symbolic command streams, the supervisor sends and tracks them,
// and on a remote error the session holds the operator, corrects the model from the workcell's
// sensed environment, rolls the virtual world back to the remote's state and lets the operator
// restart the failed task step.
//
// Recovery in one round trip (seed §4.9, Eq. 3). The workcell's error report (the failure's Alert,
// error_reports.h) carries the sensed contact and every object's pose at the failure: once both
// the failed status (or the failure inferred from a WorkcellState) and the report are in, the
// session rolls back, updates the model and releases the operator in the same call. When the
// report does not come (lost on the link) the session asks for the environment
// (OperatorControl kRequestEnvironment, answered by an EnvironmentUpdate "request"): at once for a
// failure inferred from a WorkcellState (its alert was most likely lost with the status), after
// report_timeout_s otherwise, and again every environment_timeout_s until the report or an
// answer arrives.
//
// Whoever the operator is — a scenario's scripted plan, a person at the browser, a test — she is a
// client of this one API: every cycle she reads output() and gives one SessionInput; the transport
// side is receive() for every downlink message and poll() for what to send.
//
//   session::StationSession s(model, config);
//   for each tick at mission time now:
//     for (const auto& m : endpoint.take()) s.receive(m, now);
//     publish(s.poll(now).uplink);
//     while (s.cycle_due(now)) publish(s.step(client.input(s.output(), now)).uplink);
//
// Frames. W is the scenario's world (the same W as the workcell's); B (the language's KB) is the
// robot base, X_WB from the scenario's robot section; E is the slave end effector the operator
// commands, DH frame 6 of the PUMA 560 (the language's T6, the workcell's reported X_WE). The
// command generator is fed samples expressed in B, because the language's LabelVector and
// CreateFrame values are read by the workcell in KB.
//
// Model updates. An EnvironmentUpdate's object poses are staged and applied before the next cycle
// in which the virtual tool touches nothing (moving a surface under an ongoing contact would break
// the operator's contact motion; the remote's compliance absorbs the difference there), and at once
// in a rollback (model_updates.h says which updates are stale).
//
// Joining a mission in progress (a restarted station). Every WorkcellState says where the
// workcell stands in the numbering (ack_seq). One that acknowledges a seq this station never gave
// means another station's mission: before this one submitted anything, it holds the operator
// (Phase::kJoining), asks to join (OperatorControl kResync, repeated every environment_timeout_s),
// and from the workcell's answer (an EnvironmentUpdate "resync" with every object, then a
// WorkcellState) takes E, the arm, the objects and what the hand holds, and resumes the workcell at
// transport::join_seq(ack_seq) (messages.h says why). After it submitted, it is too late: the
// session fails at once rather than have its seqs taken for the other station's. The station
// process and the rig hand the session what came through the link before its first cycle.
//
// A plain step object on injected time: no clock, thread or I/O (logging aside).

#include "common/robot/robot_model.h"
#include "operator_station/session/command_changes.h"
#include "operator_station/session/error_reports.h"
#include "operator_station/session/model_updates.h"
#include "operator_station/session/rollback_points.h"
#include "operator_station/session/session_io.h"
#include "operator_station/session/virtual_site.h"
#include "operator_station/supervisor/run_summary.h"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::scenario {
struct Scenario;
}

namespace teleprog::session {

/// The session's immutable start: the operator's model and where the arm starts.
struct SessionModel {
  world::Scene scene;      ///< the operator's model of the remote site (no object named kToolName)
  robot::RobotModel robot; ///< with its base X_WB
  robot::Joints q0 = robot::Joints::Zero();    ///< the arm at the start
  geometry::Pose X_WE0 = geometry::Pose::Identity();  ///< E at the start (the workcell's)
  double gripper_opening_m = robot::GripperParams{}.start_opening_m;  ///< the fingers' opening
};

/// The model of a scenario, as the workcell starts: its scene (`scene:`, as B-reps), robot,
/// initial configuration (else robot::default_start_configuration) and gripper opening.
/// @throws config::Error from the B-rep checks (FILE:LINE:COL: field: reason);
/// std::invalid_argument naming the file when an object is named kToolName.
SessionModel model_of(const scenario::Scenario& scenario);

/// Who resumes the session after a remote error, once the model is corrected and rolled back.
enum class ResumeBy : std::uint8_t {
  kAutomatic,  ///< the session resumes at once (a scripted client)
  kOperator,   ///< the session holds (Phase::kAwaitingOperator) until operator_resume/abort
};

struct SessionConfig {
  SiteParams site;                         ///< world, loop and gripper
  cmdgen::GeneratorConfig generator;
  supervisor::SupervisorConfig supervisor;
  int max_recoveries = 3;                  ///< remote errors recovered before giving up (abort)
  double environment_timeout_s = 10.0;     ///< resend the environment request after this long [s]
  ResumeBy resume = ResumeBy::kAutomatic;  ///< after a remote error's rollback
  /// Wait this long after the failed status for the workcell's error report before requesting
  /// the environment [s] (the report leaves with the status; it trails it by its own
  /// serialisation on a slow link).
  double report_timeout_s = 2.0;
  /// This station's incarnation, increasing across restarts of the station (the station process
  /// takes its start time in ms): a workcell joins a restarted station only from a higher one.
  std::uint64_t incarnation = 1;
};

class StationSession {
 public:
  /// @throws std::invalid_argument for a negative max_recoveries or a non-positive timeout, from
  /// VirtualSite (reserved tool name, the arm cannot start at q0) and from the generator's and
  /// supervisor's configurations.
  StationSession(SessionModel model, SessionConfig config);
  ~StationSession();
  StationSession(const StationSession&) = delete;
  StationSession& operator=(const StationSession&) = delete;

  /// A downlink message at mission time now_s: statuses and workcell states go to the
  /// supervisor, EnvironmentUpdates correct the model, Alerts are reported by the next poll().
  void receive(const transport::Message& message, double now_s);
  /// The link side at now_s: recovery progress (holding the operator, the environment request,
  /// the rollback) and what the supervisor sends (output's uplink). The first call starts the
  /// session's clock.
  const SessionOutput& poll(double now_s);
  /// A loop cycle is due at now_s (step() must then be called with the operator's input).
  bool cycle_due(double now_s) const;
  /// Mission time of the next cycle.
  double next_cycle_s() const;
  /// The earliest time >= now_s at which poll() or a cycle may do something without a new
  /// downlink message: a cycle, a recovery step (a wait for the error report or the environment
  /// running out, a recovery ready to finish), a send or a retransmission of the supervisor;
  /// nullopt when nothing happens until a message arrives. For executors that jump idle time.
  std::optional<double> next_event_s(double now_s) const;
  /// One Cartesian cycle at next_cycle_s(): the operator's events and handle reading, the loop,
  /// the generator, the supervisor. Precondition: cycle_due(input.now_s).
  /// @throws std::logic_error when no cycle is due.
  const SessionOutput& step(const SessionInput& input);
  /// The output of the last poll() or step().
  const SessionOutput& output() const { return out_; }

  // ---- the person at the station (station_session_operator.cpp) ----
  /// The operator resumes after a remote error (Phase::kAwaitingOperator): the workcell is told
  /// to resume and she restarts output().restart_step. Returns the output (its uplink to publish).
  /// @throws std::logic_error in any other phase.
  const SessionOutput& operator_resume(double now_s);
  /// The operator aborts the task: everything queued and in flight is dropped, the workcell halts
  /// for good and the session fails ("aborted by the operator"). Returns the output (uplink).
  /// @throws std::logic_error when the session has failed or finished already.
  const SessionOutput& operator_abort(double now_s);
  /// The on-line task dialogue (task_dialogue.h), applied to the virtual world in place.
  /// @throws std::invalid_argument naming the field (the model is then unchanged).
  const SessionOutput& edit_task(const TaskEdit& edit);

  /// The task is finished, the last stream flushed and every command after the last recovery
  /// confirmed; or the session failed for good.
  bool done() const;
  supervisor::RunSummary summary() const;
  SessionFigures figures() const;
  /// The model's objects now (the tool excluded).
  const world::Scene& model() const { return site_.model(); }
  /// Every command the supervisor tracks, in seq order.
  const std::vector<supervisor::TrackedCommand>& commands() const { return supervisor_.commands(); }
  /// What is left of the commands folded out of commands().
  const supervisor::FoldedHistory& folded() const { return supervisor_.folded(); }

 private:
  void begin_call();
  void run_cycle(const SessionInput& in);
  void apply_events(const SessionInput& in);
  void generate(const SessionInput& in, const VirtualSite::CycleResult& cycle);
  void note_refusal(const SessionInput& in, const VirtualSite::CycleResult& cycle);
  void trace_contacts(double t_s, int step_id) ;
  std::uint64_t next_seq() const;
  void submit(cmdgen::GeneratedStream stream, double now_s);
  void begin_recovery(const supervisor::RemoteError& error, double now_s);
  void finish_recovery(double now_s);
  /// Applies the error report of the error being recovered, when it is there (the recovery can
  /// then finish).
  void take_error_report();
  void roll_back_to(int step_id);
  transport::OperatorControl environment_request(double now_s) const;
  void refresh();
  void apply_staged_poses();
  void resume_after_recovery(double now_s, int step);
  /// A WorkcellState acknowledging a seq this station never gave: join the mission when nothing
  /// was submitted yet, else fail (too late to join safely).
  void check_numbering(const transport::WorkcellState& state, double now_s);
  /// Phase::kJoining at now_s: (re)sends the request, or joins once the answer is in.
  void step_join(double now_s);
  bool join_answered() const;
  void finish_join(double now_s);
  /// The display's part of the output (station_session_operator.cpp).
  void refresh_display();
  void note_display_message(const transport::Message& message, double now_s);

  SessionConfig config_;
  SessionModel model_;
  VirtualSite site_;
  cmdgen::CommandGenerator gen_;
  supervisor::Supervisor supervisor_;
  ModelUpdates updates_;
  SessionOutput out_;
  std::vector<transport::Alert> received_alerts_;  // since the last poll
  bool site_changed_ = true;  // the virtual world changed since out_.seen was filled

  Phase phase_ = Phase::kRunning;
  double start_s_ = -1;
  double t_loop_s_ = 0;       // mission time of the last loop cycle
  double task_done_s_ = -1;
  double last_sample_s_ = -1;
  int last_step_id_ = 0;
  RollbackPoints rollback_;
  std::optional<supervisor::RemoteError> error_;  // the error being recovered
  ErrorReports reports_;                          // the workcell's error reports not yet used
  double env_deadline_s_ = -1;                    // when to (re)request the environment (-1: answered)
  int recoveries_ = 0;
  double join_deadline_s_ = -1;                          // when to (re)send the join request
  bool joined_ = false;
  bool numbering_conflict_ = false;  // too late to join: this station sends nothing more
  std::optional<transport::EnvironmentUpdate> join_answer_;  // the workcell's "resync" answer
  std::optional<transport::WorkcellState> join_state_;   // the newest state while joining
  std::uint64_t recovered_below_seq_ = 0;  // commands with seq < this may be failed or dropped
  std::optional<std::string> failure_;
  SessionFigures figures_;
  bool refusing_ = false;
  std::string traced_contacts_;  // the last contacts trace_contacts logged
  CommandChanges changes_;
  // The display's part (station_session_operator.cpp).
  std::vector<geometry::Pose> model_poses_;  // the model's object poses at the last refresh
  std::string last_held_, last_pushed_;      // what rode on E then
};

}  // namespace teleprog::session
