#pragma once
// What goes into and comes out of the station session (station_session.h), as plain structs: every
// client — the scripted operator of a scenario's plan, a person at the browser, the tests — drives
// the session with the same input and sees the same output.
//
// Frames: W world (the scenario's, shared with the workcell), E the slave end effector the operator
// commands (DH frame 6 of the PUMA 560, the language's T6), O an object. Units SI.

#include "common/robot/kinematics.h"
#include "common/transport/messages.h"
#include "operator_station/cmdgen/command_generator.h"
#include "operator_station/master/operator_io.h"
#include "operator_station/master/station_loop.h"
#include "operator_station/supervisor/supervisor.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::session {

/// The task step the operator is in (the client's own label, e.g. a plan step index). A remote
/// error rolls the virtual world back to the start of the step that was under way when the
/// failed stream closed (seed §4.9), with what the hand held then; the client restarts it.
struct StepMark {
  int id = 0;                  ///< >= 0; the same id over consecutive cycles is the same step
  bool needs_contact = false;  ///< it continues a contact (slide, pivot, push)
  /// The step to restart from instead when the rollback leaves no contact (-1: none, restart
  /// this one). Must be a step marked earlier.
  int fallback = -1;
};

/// One cycle's input.
struct SessionInput {
  double now_s = 0.0;          ///< mission time of the call (stamps what the cycle sends), >= the cycle's time
  master::OperatorInput op;    ///< the handle reading and the operator's events
  StepMark step;               ///< the task step the operator is in
  bool task_done = false;      ///< the operator finished the task: the open stream is flushed
  std::string task_failed;     ///< non-empty: the operator's task failed in the virtual world (why)
};

/// A stream the session closed and handed to the supervisor.
struct SubmittedStream {
  std::uint64_t id = 0;         ///< stream id (0: not taken, the supervisor was halted)
  std::uint64_t first_seq = 0;  ///< seq of its first command
  cmdgen::GeneratedStream stream;
};

enum class Phase : std::uint8_t {
  kRunning,              ///< the operator works, commands flow
  /// The workcell is mid-mission (a restarted station): the operator is held until the model is
  /// the workcell's (OperatorControl kResync and its answer, station_session.h).
  kJoining,
  kAwaitingEnvironment,  ///< a remote error: the operator is held until the model is corrected
  /// A remote error, the model corrected and rolled back: the operator is held until she resumes
  /// or aborts (SessionConfig::resume = kByOperator; StationSession::operator_resume/abort).
  kAwaitingOperator,
  kFinished,             ///< the task is done; waiting for the remote's confirmations
  kFailed,               ///< for good (see SessionOutput::failure)
};
const char* to_string(Phase phase);

/// The remote's task frame in W (CommandGenerator::current_frame).
struct TaskFrameView {
  std::string name = "KB";       ///< the language's label (WST, KB or a created frame)
  geometry::Pose X_WT = geometry::Pose::Identity();
};

/// A sensed pose of a model object (an EnvironmentUpdate's X_WO in W).
struct SensedPose {
  std::string object;
  geometry::Pose X_WO = geometry::Pose::Identity();
};

/// A model object moved to its sensed pose: from where the model had it to where it was sensed.
struct SensedMove {
  std::string object;
  geometry::Pose X_WO_from = geometry::Pose::Identity();
  geometry::Pose X_WO_to = geometry::Pose::Identity();
};

/// Everything a consumer needs after a call (display, logs, tests, the scripted operator). The
/// event lists (streams, alerts, command_changes, remote_error, uplink) hold what the call that
/// returned this output did (poll() also reports what receive() took since the last call); the
/// other fields are the state after it.
struct SessionOutput {
  double t_s = 0.0;            ///< mission time of the last cycle
  Phase phase = Phase::kRunning;
  master::Observation seen;    ///< the virtual world now: E, bodies, contacts, constraints, mode
  master::LoopStep loop;       ///< the last cycle's loop step: Δd commanded/achieved, rendered force
  robot::Joints q_arm = robot::Joints::Zero();  ///< the kinematic arm behind E
  bool arm_following = true;   ///< false while the arm's checks are off (it cannot reach E)
  std::string refusal;         ///< why the current episode of refused motions refuses ("" none)
  std::vector<SubmittedStream> streams;             ///< closed and submitted
  std::vector<transport::Alert> alerts;             ///< from the remote and the station itself
  std::vector<supervisor::TrackedCommand> command_changes;  ///< commands whose state changed
  supervisor::SupervisorStats stats;
  std::optional<supervisor::RemoteError> remote_error;  ///< a remote error taken
  std::vector<transport::Message> uplink;  ///< to publish now
  int recoveries = 0;          ///< recoveries so far; each one asks the operator to restart_step
  /// 1 once the station joined a mission in progress (Phase::kJoining): E jumped to where the
  /// workcell holds it, so the operator goes on from there (a new step).
  int joins = 0;
  std::optional<int> restart_step;  ///< the step (StepMark::id) the last recovery restarts
  std::string failure;         ///< kFailed: why

  // What a person at the predictive display needs besides (state after the call, unless noted).
  TaskFrameView task_frame;             ///< the remote's task frame as the generated commands leave it
  std::vector<SensedPose> staged;       ///< sensed poses waiting to be applied (no contact to break)
  std::vector<SensedMove> sensed_moves; ///< event: model objects the call moved to their sensed pose
  /// The workcell's last reported state (it arrives a one-way delay late) and the mission time it
  /// was received (-1: none yet).
  std::optional<transport::WorkcellState> remote_state;
  double remote_state_received_s = -1;
  /// The latest LinkStatistics received per direction: [0] uplink, [1] downlink.
  std::array<std::optional<transport::LinkStatistics>, 2> link;
};

/// Virtual-world figures of the whole session (for the report).
struct SessionFigures {
  std::uint64_t unwanted_collisions = 0;  ///< episodes of motions refused for an unwanted collision
  std::uint64_t arm_refusals = 0;         ///< episodes refused for the arm's kinematics
  double max_penetration_m = 0.0;         ///< deepest penetration seen (0: never)
  int recoveries = 0;
};

}  // namespace teleprog::session
