#pragma once
// The workcell's command interpreter (seed §4.8, App. B): receives the commands of the streams in
// order, validates each with common/lang (rejecting it, robot unmoved, with a status naming the
// problem), queues the accepted ones and executes them in order. Non-motion constructs act at once
// (labels, frames, mode, preloads, guards, time, tolerances); motions become hybrid-controller
// primitives (control/hybrid_controller.h) in the current task frame. Insert (seed §8
// high-level procedure) is a state machine of several primitives (approach, press, spiral
// search, compliant insertion; docs/workcell.md "Autonomous insertion"): one `started`, one
// primitive per advance() after each finish(), then one done ("inserted") or failed status. On a failure everything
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

/// Parameters of the autonomous Insert procedure (seed §8 high-level procedure); see
/// docs/workcell.md "Autonomous insertion". Lengths in m, speeds in m/s, forces in N.
struct InsertParams {
  /// Upper bound of the lateral search radius; the radius used is
  /// min(max_search_radius_m, 2 * the maximum guarded displacement in effect (Tolerance)).
  double max_search_radius_m = 0.01;
  double approach_speed_m_per_s = 0.01;   ///< guarded approach and insertion along the axis
  double search_speed_m_per_s = 0.015;    ///< lateral speed of the spiral legs
  double search_step_factor = 0.8;        ///< spiral pitch = factor * clearance
  double min_drop_m = 0.001;              ///< drop that signals the hole: max(clearance, this)
  double press_time_s = 0.3;              ///< settle to the pushing force before the search
  double depth_tolerance_m = 0.002;       ///< bottoming this close to the depth counts as inserted
  /// Axial wrist compliance used to estimate where the peg tip is from the flange and the
  /// measured force (tip = flange - f_axis / k).
  double wrist_stiffness_N_per_m = scenario::WristParams{}.stiffness_N_per_m.z();
  std::size_t max_search_legs = 2000;     ///< bound on the spiral's primitives
};

struct InterpreterConfig {
  Pose X_WB = Pose::Identity();           ///< robot base (frame KB)
  scenario::SymbolicForces forces;        ///< App. B.5 values of the symbols
  double default_max_guard_m = scenario::MotionDefaults{}.max_guard_m;  ///< without a Tolerance statement
  double default_max_guard_rad = scenario::MotionDefaults{}.max_guard_rad;
  double gripper_max_opening_m = robot::GripperParams{}.max_opening_m;
  std::string source = "workcell";
  InsertParams insert;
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
  /// True while an Insert procedure runs (it hands out several primitives, one per advance()
  /// after the previous one finished); the phase name for messages ("" when none).
  bool inserting() const { return insert_.has_value(); }
  std::string insert_phase() const;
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

  // The Insert procedure: a state machine fed with the reports of its own primitives.
  struct InsertRun {
    enum class Phase { kApproach, kPress, kSearch, kInsert };
    Phase phase = Phase::kApproach;
    Pose X_WI = Pose::Identity();   ///< insertion frame: z along the axis, origin = start flange
    double depth_m = 0, clearance_m = 0, force_N = 0, contact_N = 0;
    double surface_m = 0;           ///< axial travel of the surface around the hole (tip)
    double commanded_m = 0;         ///< commanded axial travel of the flange since the start
    double radius_m = 0, step_m = 0, drop_m = 0;
    std::vector<Vector3> corners_I;  ///< spiral corners (lateral offsets in I, z = 0)
    std::size_t next_corner = 0;
    Vector3 at_I = Vector3::Zero();  ///< current lateral offset commanded
    Vector3 found_I = Vector3::Zero();  ///< flange (in I) when the peg dropped into the hole
    std::size_t legs_done = 0;
    std::optional<control::Primitive> pending;  ///< the next primitive to hand out
  };
  /// Starts the procedure for the Insert `c` (running_ already set); "" or an execution error.
  std::string insert_begin(const lang::Command& c, const Observation& obs);
  /// Feeds a report of the procedure's primitive: sets insert_->pending, or finishes the
  /// command (done or failed).
  Output insert_step(const control::Report& report, double now_s, const Observation& obs);
  control::Primitive insert_primitive(control::PrimitiveKind kind) const;
  double insert_travel(const control::Report& report) const;
  std::optional<InsertRun> insert_;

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
