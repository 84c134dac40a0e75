#pragma once
// The workcell's command interpreter (seed §4.8, App. B): receives the commands of the streams in
// order, validates each with common/lang (rejecting it, robot unmoved, with a status naming the
// problem), queues the accepted ones and executes them in order. Non-motion constructs act at once
// (labels, frames, mode, preloads, guards, time, tolerances); motions become hybrid-controller
// primitives (control/hybrid_controller.h) in the current task frame. On a failure everything
// queued after it (the rest of that stream and any later stream) is discarded and nothing more is
// executed until the operator's resume.
//
// A plain step object: the app loop feeds it delivered commands and controller reports, and
// starts the primitives it hands out. It never throws on bad input.
//
// Frames: KB is the robot base X_WB; WST the current flange pose (moves with the wrist). Vector
// labels hold coordinates; the frame they are read in is given where they are used
// (`cp1:KB`). Sensed vectors (LabelNormal, LabelContactPt, TrackContactPt) are stored in KB
// coordinates. CreateFrame orthonormalises (App. B.1): z is kept, y is made orthogonal to it and
// x = y × z (App. A.2); the x axis given only fixes the handedness check.
// Move rotates T6 about its own origin with the rotation given in the task frame's axes (RPY,
// App. A.3); Pivot rotates about the task frame's origin (the contact point).

#include "common/geometry/pose.h"
#include "common/lang/ast.h"
#include "common/lang/validator.h"
#include "common/scenario/scenario.h"
#include "common/transport/messages.h"
#include "remote_workcell/control/hybrid_controller.h"

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::interpreter {

using geometry::Pose;
using geometry::Vector3;

/// What the workcell senses that the interpreter needs (from the F/T sensor and the sim).
struct Observation {
  Pose X_WE = Pose::Identity();          ///< flange pose
  geometry::Vector6 wrench_E = geometry::Vector6::Zero();  ///< (f, tau) at the sensor, in E
  bool in_contact = false;               ///< the tool or held object touches the environment
  Vector3 contact_p_W = Vector3::Zero();
  Vector3 contact_n_W = Vector3::UnitZ();  ///< constraint normal, environment towards the robot
};

struct InterpreterConfig {
  Pose X_WB = Pose::Identity();           ///< robot base (frame KB)
  scenario::SymbolicForces forces;        ///< App. B.5 values of the symbols
  double default_max_guard_m = 0.02;      ///< without a Tolerance statement
  double default_max_guard_rad = 0.1;
  double gripper_max_opening_m = 0.08;
  std::string source = "workcell";
};

/// One step of the interpreter's output: statuses to send and, possibly, a primitive to start.
struct Output {
  std::vector<transport::CommandStatus> statuses;
  std::optional<control::Primitive> primitive;
  std::vector<transport::Alert> alerts;
};

class Interpreter {
 public:
  explicit Interpreter(InterpreterConfig config);

  /// A command delivered in order by the reliable protocol. Validated against the state the
  /// accepted commands before it imply; accepted -> queued (status accepted), rejected -> status
  /// rejected with the validator's message. While halted after a failure: discarded.
  Output receive(std::uint64_t stream_id, std::uint32_t index_in_stream, const lang::Command& command,
                 double now_s, const Observation& obs);

  /// Executes queued non-motion commands and returns the next motion primitive to start, if
  /// the controller is idle (`controller_busy` false) and nothing is halted.
  Output advance(double now_s, const Observation& obs, bool controller_busy);

  /// The running primitive ended (controller report): done or failed status; on failure
  /// discards the queue, halts and raises an alert.
  Output finish(const control::Report& report, double now_s, const Observation& obs);

  /// The operator's resume: executes again from the next command received.
  void resume();
  /// The operator's abort: discards everything and stays halted.
  Output abort(double now_s, const Observation& obs);

  bool halted() const { return halted_; }
  bool executing() const { return running_.has_value(); }
  std::size_t queued() const { return queue_.size(); }
  std::uint64_t last_done_seq() const { return last_done_seq_; }
  std::uint64_t executing_seq() const { return running_ ? running_->seq : 0; }

  /// Resolves a scalar (App. B.5): coef * value(symbol). Unknown symbols count as 0 (the
  /// validator already rejected them).
  double resolve(const lang::Scalar& s) const;
  /// The pose in W of a defined frame (KB, WST or CreateFrame'd); nullopt when undefined.
  std::optional<Pose> frame_in_world(const std::string& name, const Observation& obs) const;

 private:
  struct Queued {
    std::uint64_t stream_id;
    std::uint32_t index;
    std::uint64_t seq;
    lang::Command command;
  };
  struct Frame {
    std::string ref;     ///< frame it is defined relative to
    Pose X_RF;           ///< pose in that frame
  };

  transport::CommandStatus status(const Queued& q, transport::CommandStatus::State state,
                                  double now_s, const Observation& obs) const;
  /// Applies a non-motion command; returns "" or an execution error.
  std::string apply(const lang::Command& c, const Observation& obs);
  std::optional<control::Primitive> primitive_for(const lang::Command& c, const Observation& obs,
                                                  std::string* error);
  geometry::Vector6 six(const lang::Command& c) const;
  std::optional<Vector3> vector_value(const lang::Arg& a) const;
  Output fail(const Queued& q, const std::string& code, const std::string& reason, double now_s,
              const Observation& obs, const geometry::Vector6& wrench);
  void track_contact(const Observation& obs);

  InterpreterConfig config_;
  lang::Validator validator_;
  std::deque<Queued> queue_;
  std::optional<Queued> running_;
  bool halted_ = false;
  std::uint64_t last_stream_id_ = 0;
  std::uint64_t last_done_seq_ = 0;
  std::uint64_t status_seq_ = 1;
  std::uint64_t alert_seq_ = 1;
  // Execution state (App. B).
  control::Selection selection_;
  geometry::Vector6 preload_ = geometry::Vector6::Zero();
  geometry::Vector6 velocity_ = geometry::Vector6::Zero();
  control::Guards guards_;
  double time_s_ = 0.0;
  double max_guard_m_;
  double max_guard_rad_;
  std::string task_frame_ = "KB";
  std::map<std::string, Vector3> vectors_B_;      ///< vector labels (coordinates)
  std::map<std::string, Frame> frames_;           ///< CreateFrame'd frames
  std::vector<std::string> tracked_points_;       ///< TrackContactPt labels
  bool grasping_ = false;
};

}  // namespace teleprog::interpreter
