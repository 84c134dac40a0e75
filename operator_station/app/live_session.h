#pragma once
// The station closing the loop (seed §4.3-§4.10, §8): a live session in which the scripted
// operator (scenario `plan:`) works in the virtual world through the kinesthetic loop, the
// command generator turns every world step into symbolic command streams, and the supervisor
// sends them and tracks them. On a remote error the session freezes the operator, asks the
// workcell for its sensed environment, rolls the virtual world back to the workcell's reported
// state, resets the generator, resumes the workcell and re-runs the failed plan step.
//
// Frames. W is the scenario's world (the same W as the workcell); B (= the language's KB) is
// the robot base, X_WB from the scenario's `robot:` section; E is the flange (DH frame 6), as
// the workcell's E. The generator is fed samples expressed in B, because the language's
// LabelVector/CreateFrame values are read by the workcell in KB.
//
// The tool. The World has no gripper geometry of its own: the parallel-jaw gripper's fingers are
// modelled as one box (the fingers' bounding box in frame 6 at the scenario's gripper opening,
// default 0.06 m) named "tool", held at E from the start, so the tool's contacts with the scene
// are the wanted contacts (MO = the tool). Grasping another object in a live plan is not
// supported (the World holds one object).
//
// Model updates. An EnvironmentUpdate's object poses are stored and applied at the next loop
// cycle where the virtual tool touches nothing (moving a surface under an ongoing contact would
// break the operator's contact motion; the remote's compliance absorbs the difference there),
// and at once during a rollback. Applying rebuilds the World (it has no API to move a fixed
// object) and the kinesthetic loop on it, E and the tool where they were.
//
// The arm. Every motion the World achieves is followed by the kinematic PUMA 560 (ArmGuard,
// arm_guard.h), started at the scenario's initial_configuration (else flange down at the
// workcell's default start) and rebuilt with the World: a motion beyond a joint limit or the
// workspace, or one that puts a link into a scene object (or the held object into the arm), is
// refused, the master freezes and the refusal is logged naming the joint, limit or both bodies.
//
// A plain step object on injected time: no clock, thread or I/O.

#include "common/scenario/scenario.h"
#include "operator_station/app/program_session.h"
#include "operator_station/cmdgen/command_generator.h"
#include "operator_station/master/station_loop.h"
#include "operator_station/operator/scripted_operator.h"
#include "operator_station/supervisor/supervisor.h"
#include "operator_station/world/world.h"

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::station {

class ArmGuard;

struct LiveSessionConfig {
  supervisor::SupervisorConfig supervisor;
  cmdgen::GeneratorConfig generator;
  world::WorldParams world;
  /// Kinesthetic loop rate [Hz] (seed §10.1: 30 Hz); raised to the plan's input rate if higher.
  double loop_rate_hz = 30.0;
  /// Remote errors recovered before the session gives up (aborts the workcell).
  int max_recoveries = 3;
  /// Resend the environment request after this long without an answer [s].
  double environment_timeout_s = 10.0;
};

/// The name of the tool box the session adds to the operator's model.
inline constexpr const char* kToolName = "tool";

class LiveSession {
 public:
  using StreamSink = ProgramSession::StreamSink;

  /// Builds the World from the scenario's model (`scene:`, read from scenario.source), the tool
  /// at the workcell's start pose of E (see initial_X_WE), the loop, the operator from `plan:`,
  /// the generator and the supervisor.
  /// @throws std::invalid_argument when the scenario has no plan or no source file, names an
  /// object "tool", or a parameter is invalid; config::Error from the plan (check_plan too).
  LiveSession(const scenario::Scenario& scenario, LiveSessionConfig config);
  ~LiveSession();
  LiveSession(const LiveSession&) = delete;
  LiveSession& operator=(const LiveSession&) = delete;

  void on_stream(StreamSink sink) { sink_ = std::move(sink); }

  /// Advances the operator and the loop to now_s (whole loop periods), feeds the generator,
  /// submits its streams, handles a remote error; returns the messages to publish at now_s.
  /// The first call is the operator's first input.
  std::vector<transport::Message> step(double now_s);
  /// Statuses and workcell states go to the supervisor; EnvironmentUpdates correct the model.
  void on_message(const transport::Message& message, double now_s);

  /// The plan finished, the last stream flushed and every command after the last recovery
  /// confirmed; or the session failed for good.
  bool done() const;
  /// A plan step failed in the virtual world, or the recoveries ran out.
  bool failed() const { return failure_.has_value(); }
  /// The newest remote error the session handled (once each).
  std::optional<supervisor::RemoteError> take_error();
  ProgramSummary summary() const;

  const supervisor::Supervisor& supervisor() const { return supervisor_; }
  /// Unwanted collisions the virtual world refused, the arm's included (counted once per
  /// episode of refusals).
  std::uint64_t unwanted_collisions() const { return unwanted_collisions_; }
  /// Motions the arm could not follow for its kinematics (joint limit, workspace, joint step),
  /// counted once per episode of refusals.
  std::uint64_t arm_refusals() const { return arm_refusals_; }
  /// The arm following E (nullptr while it cannot reach E, see rebuild_arm).
  const ArmGuard* arm() const { return arm_.get(); }
  /// Deepest penetration seen in the virtual world (0 when the world never interpenetrated).
  double max_penetration_m() const { return max_penetration_m_; }
  /// The virtual wrist E in W now (the workcell's flange when the task is done).
  geometry::Pose virtual_X_WE() const;
  const world::World& world() const { return *world_; }
  const scripted::ScriptedOperator& op() const { return op_; }
  int recoveries() const { return recoveries_; }
  /// Every stream the generator produced (submitted or not), in order.
  const std::vector<cmdgen::GeneratedStream>& streams() const { return streams_; }

  /// The workcell runner's start pose of E in W: X_WB * flange_pose(q0) when the robot section
  /// gives initial_configuration, else robot::default_start_X_W6 (the runner's default).
  static geometry::Pose initial_X_WE(const scenario::Scenario& scenario);
  /// The tool for a gripper opening [m]: its shape is the fingers' bounding box (contact
  /// features), its pieces the two fingers (distances), so an object fits between them.
  static world::Object tool_object(double opening_m, const geometry::Pose& X_WE);

 private:
  enum class State { kRunning, kAwaitingEnvironment, kFinished };
  void cycle(double t_s);
  /// Counts and logs the start of an episode of refused motions (once per episode, under the
  /// cause of its first cycle).
  void note_refusal(double t_s, const master::LoopStep& ls);
  /// Debug log of each change of the virtual contacts (or of a refusal).
  void trace_contacts(double t_s, const world::StepResult& w);
  /// Pushing in a live session: the World is rebuilt with the pushed object attached to E (the
  /// tool riding on E) when pushing starts, and without it when a decisive pull ends it.
  void begin_push();
  void end_push();
  /// A new station loop on the current World, carrying pushing over when an object is attached.
  void make_loop();
  /// The seq the next submitted command will get.
  std::uint64_t next_seq() const;
  void submit(cmdgen::GeneratedStream stream, double now_s);
  // X_WE by value: callers pass world_->X_WE(), which the rebuild destroys.
  void rebuild_world(geometry::Pose X_WE, bool at_start = false);
  /// The arm at the World's E, in the current model, holding what the session holds. At the start
  /// a failure throws; later (a rollback to a pose the arm cannot take) it is logged and the arm
  /// checks stay off until the next rebuild.
  void rebuild_arm(bool at_start);
  /// Grasp and release change what the World holds (the object instead of the tool), so they
  /// rebuild it; every other event goes to scripted::apply_events.
  void apply_events(const scripted::OperatorOutput& out);
  void begin_recovery(const supervisor::RemoteError& error, double now_s,
                      std::vector<transport::Message>& out);
  void finish_recovery(double now_s, std::vector<transport::Message>& out);
  int step_at(double t_s) const;

  LiveSessionConfig config_;
  geometry::Pose X_WB_;
  world::Scene scene_;  // the model without the tool (poses updated by the remote's sensing)
  std::string held_;    // the grasped scene object ("": the World holds the tool)
  geometry::Pose X_EO_held_ = geometry::Pose::Identity();  // its pose in E while held
  // Per object the first seq sent after the operator last grasped, released, or started or ended
  // pushing it: an environment update sensed before that command (related_seq below it) is
  // stale for the object.
  std::map<std::string, std::uint64_t> moved_from_seq_;
  std::string pushed_;  // the object attached to E while pushing (§6.4), "" otherwise
  geometry::Pose X_EO_pushed_ = geometry::Pose::Identity();
  filter::PushState push_state_;  // the push carried across World rebuilds
  // What was held at the start of each plan step: a rollback to step k restores it (the remote
  // never ran the grasp or release the operator made after the failed command).
  std::map<int, std::pair<std::string, geometry::Pose>> held_at_step_;
  double gripper_opening_m_;
  master::LoopParams loop_params_;
  robot::RobotModel model_;
  robot::Joints q_start_;  // the arm at the session's start
  robot::Joints q_arm_;    // the arm's last configuration while it followed E
  std::unique_ptr<world::World> world_;
  std::unique_ptr<ArmGuard> arm_;
  std::unique_ptr<master::KinestheticLoop> loop_;
  scripted::ScriptedOperator op_;
  cmdgen::CommandGenerator gen_;
  supervisor::Supervisor supervisor_;
  StreamSink sink_;

  State state_ = State::kRunning;
  double start_s_ = -1;
  double t_loop_s_ = 0;           // mission time of the last loop cycle
  double plan_done_s_ = -1;
  double last_sample_s_ = -1;
  std::map<std::string, geometry::Pose> pending_updates_;  // sensed X_WO not yet applied
  std::map<std::string, geometry::Pose> sensed_at_request_;  // the recovery's environment answer
  std::vector<std::pair<double, int>> sample_steps_;  // (t_s, plan step) per sample
  std::map<std::uint64_t, int> stream_step_;          // stream id -> plan step at its end
  std::vector<cmdgen::GeneratedStream> streams_;
  std::optional<supervisor::RemoteError> error_, error_out_;
  double env_request_s_ = -1;
  int recoveries_ = 0;
  std::uint64_t recovered_below_seq_ = 0;  // commands with seq < this may be failed/dropped
  std::optional<std::string> failure_;
  std::uint64_t unwanted_collisions_ = 0;
  std::uint64_t arm_refusals_ = 0;
  std::string refusal_;  // why the current episode of refusals refuses ("" none)
  std::string traced_contacts_;  // the last contacts trace_contacts logged
  bool refusing_ = false;
  double max_penetration_m_ = 0.0;
};

}  // namespace teleprog::station
