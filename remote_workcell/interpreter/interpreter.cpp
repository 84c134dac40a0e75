#include "remote_workcell/interpreter/interpreter.h"

#include "common/geometry/displacement.h"
#include "common/geometry/rpy.h"
#include "common/lang/printer.h"

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>

namespace teleprog::interpreter {

using transport::CommandStatus;
using State = transport::CommandStatus::State;

namespace {

bool is_motion(lang::Op op) {
  switch (op) {
    case lang::Op::kMove:
    case lang::Op::kSlide:
    case lang::Op::kPivot:
    case lang::Op::kGrasp:
    case lang::Op::kRelease:
    case lang::Op::kInsert: return true;
    default: return false;
  }
}

transport::PoseValue pose_value(const Pose& X) {
  transport::PoseValue v;
  const Vector3 p = X.translation();
  const Eigen::Quaterniond q(X.linear());
  v.p_m = {p.x(), p.y(), p.z()};
  v.q_wxyz = {q.w(), q.x(), q.y(), q.z()};
  return v;
}

std::array<double, 6> to_array(const geometry::Vector6& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

// Move/Pivot rotations arrive as Paul RPY (App. A.3); the controller takes rotation vectors.
// An RPY angle the command leaves at 0 on a force-controlled axis stays 0: the conversion's
// cross terms (about 1e-5 rad from 0.13 and 2e-4 rad on the other axes) are not a rotation the
// command asked for, and the controller rejects any displacement on an F axis.
Vector3 rotation_vector_of_rpy(const Vector3& rpy, const control::Selection& S) {
  Vector3 r = geometry::rotation_vector(geometry::rpy_to_matrix(rpy));
  for (int i = 0; i < 3; ++i) {
    if (S.force[3 + i] && rpy(i) == 0.0) r(i) = 0.0;
  }
  return r;
}

std::string join(const std::vector<lang::Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) out += (out.empty() ? "" : "; ") + d.message;
  return out;
}

}  // namespace

Interpreter::Interpreter(InterpreterConfig config)
    : config_(std::move(config)),
      max_guard_m_(config_.default_max_guard_m),
      max_guard_rad_(config_.default_max_guard_rad) {}

double Interpreter::resolve(const lang::Scalar& s) const {
  if (s.symbol.empty()) return s.coef;
  try {
    return s.coef * config_.forces.value(s.symbol);
  } catch (const std::out_of_range&) {
    return 0.0;
  }
}

CommandStatus Interpreter::status(const Queued& q, State state, double now_s,
                                  const Observation& obs) const {
  CommandStatus s;
  s.header = {config_.source, 0, now_s};
  s.stream_id = q.stream_id;
  s.seq = q.seq;
  s.index_in_stream = q.index;
  s.state = state;
  s.achieved_pose = pose_value(obs.X_WE);
  s.wrench_E = to_array(obs.wrench_E);
  return s;
}

Output Interpreter::receive(std::uint64_t stream_id, std::uint32_t index_in_stream,
                            const lang::Command& command, double now_s, const Observation& obs) {
  Output out;
  const Queued q{stream_id, index_in_stream, command.seq, command};
  if (halted_) {
    auto s = status(q, State::kDiscarded, now_s, obs);
    s.reason = "discarded: the workcell is halted after an earlier failure, waiting for resume";
    out.statuses.push_back(s);
    return out;
  }
  std::vector<lang::Diagnostic> diagnostics;
  if (stream_id != last_stream_id_) {
    lang::Stream stream;
    stream.id = stream_id;
    stream.first_seq = command.seq - index_in_stream;
    std::vector<lang::Diagnostic> ignored;  // ordering is the reliable protocol's job
    validator_.begin_stream(stream, ignored);
    last_stream_id_ = stream_id;
  }
  const lang::Validator before = validator_;
  validator_.check(command, diagnostics);
  if (!diagnostics.empty()) {
    validator_ = before;  // a rejected command changes nothing
    auto s = status(q, State::kRejected, now_s, obs);
    s.reason = lang::print(command) + ": " + join(diagnostics);
    out.statuses.push_back(s);
    return out;
  }
  queue_.push_back(q);
  out.statuses.push_back(status(q, State::kAccepted, now_s, obs));
  return out;
}

std::optional<Vector3> Interpreter::vector_value(const lang::Arg& a) const {
  switch (a.form) {
    case lang::Arg::Form::kVector:
      if (a.scalars.size() != 3) return std::nullopt;
      return Vector3(resolve(a.scalars[0]), resolve(a.scalars[1]), resolve(a.scalars[2]));
    case lang::Arg::Form::kScalar: return Vector3::Zero();  // the zero-vector shorthand
    case lang::Arg::Form::kLabel: {
      const auto it = vectors_B_.find(a.text);
      if (it == vectors_B_.end()) return std::nullopt;
      return it->second;
    }
    default: return std::nullopt;
  }
}

geometry::Vector6 Interpreter::six(const lang::Command& c) const {
  geometry::Vector6 v = geometry::Vector6::Zero();
  for (std::size_t i = 0; i < 2 && i < c.args.size(); ++i) {
    if (const auto value = vector_value(c.args[i])) v.segment<3>(3 * i) = *value;
  }
  return v;
}

std::optional<Pose> Interpreter::frame_in_world(const std::string& name, const Observation& obs) const {
  if (name == "KB") return config_.X_WB;
  if (name == "WST") return obs.X_WE;
  const auto it = frames_.find(name);
  if (it == frames_.end() || it->second.ref == name) return std::nullopt;
  const auto X_WR = frame_in_world(it->second.ref, obs);
  if (!X_WR) return std::nullopt;
  return *X_WR * it->second.X_RF;
}

void Interpreter::track_contact(const Observation& obs) {
  if (!obs.in_contact) return;
  const Vector3 p_B = config_.X_WB.inverse() * obs.contact_p_W;
  for (const auto& label : tracked_points_) vectors_B_[label] = p_B;
}

std::string Interpreter::apply(const lang::Command& c, const Observation& obs) {
  using lang::Op;
  const auto label = [&](std::size_t i) { return c.args.at(i).text; };
  switch (c.op) {
    case Op::kLabelVector: {
      const auto v = vector_value(c.args.at(1));
      if (!v) return "vector label '" + c.args.at(1).text + "' is not defined";
      vectors_B_[label(0)] = *v;
      return "";
    }
    case Op::kLabelNormal:
      if (!obs.in_contact) return "no contact is sensed, so there is no normal to label";
      vectors_B_[label(0)] = config_.X_WB.linear().transpose() * obs.contact_n_W;
      return "";
    case Op::kLabelContactPt:
    case Op::kTrackContactPt:
      if (!obs.in_contact) return "no contact is sensed, so there is no contact point to label";
      vectors_B_[label(0)] = config_.X_WB.inverse() * obs.contact_p_W;
      if (c.op == Op::kTrackContactPt) tracked_points_.push_back(label(0));
      return "";
    case Op::kCreateFrame: {
      // CreateFrame (name:ref; origin:ref; x:ref; y:ref, z:ref)
      std::array<Vector3, 4> w{};  // origin point, x, y, z in W
      for (std::size_t i = 1; i < 5; ++i) {
        const auto& a = c.args.at(i);
        const auto X_WR = frame_in_world(a.frame.empty() ? "KB" : a.frame, obs);
        if (!X_WR) return "frame '" + a.frame + "' is not defined";
        const auto it = vectors_B_.find(a.text);
        if (it == vectors_B_.end()) return "vector label '" + a.text + "' is not defined";
        w[i - 1] = i == 1 ? Vector3(*X_WR * it->second) : Vector3(X_WR->linear() * it->second);
      }
      geometry::Matrix3 R_WF;
      try {
        // Keep z (the constraint normal is the best known axis), make y orthogonal to it.
        if (w[3].norm() < 1e-12) return "the z axis is a zero vector";
        const Vector3 z = w[3].normalized();
        R_WF = geometry::frame_from_y_z(w[2] - w[2].dot(z) * z, z);
      } catch (const std::invalid_argument& e) {
        return std::string("cannot build the frame: ") + e.what();
      }
      if (w[1].norm() > 0 && R_WF.col(0).dot(w[1]) < 0) {
        return "the x axis given points against y x z: the frame would be left-handed";
      }
      const std::string ref = c.args.at(0).frame.empty() ? "KB" : c.args.at(0).frame;
      const auto X_WR = frame_in_world(ref, obs);
      if (!X_WR) return "frame '" + ref + "' is not defined";
      frames_[label(0)] = Frame{ref, X_WR->inverse() * geometry::make_pose(R_WF, w[0])};
      return "";
    }
    case Op::kAssignFrame:
      if (!frame_in_world(label(0), obs)) return "frame '" + label(0) + "' is not defined";
      task_frame_ = label(0);
      return "";
    case Op::kAssignMode: {
      std::string pf;
      for (const auto& word : c.args.at(0).words) pf += word;
      selection_ = control::Selection::from_string(pf);
      preload_.setZero();
      return "";
    }
    case Op::kForce: preload_ = six(c); return "";
    case Op::kVelocity: velocity_ = six(c); return "";
    case Op::kTime: time_s_ = resolve(c.args.at(0).scalars.at(0)); return "";
    case Op::kGuardPosition: guards_.position = six(c); return "";
    case Op::kGuardForce: guards_.force = six(c); return "";
    case Op::kGuardAcceleration: guards_.acceleration = six(c); return "";
    case Op::kTolerance:
      max_guard_m_ = resolve(c.args.at(2).scalars.at(0));
      max_guard_rad_ = resolve(c.args.at(3).scalars.at(0));
      return "";
    case Op::kContact:
    case Op::kFreeSpace: return "";  // the station's declaration; the guards verify contact
    default: return "not a non-motion construct";
  }
}

std::optional<control::Primitive> Interpreter::primitive_for(const lang::Command& c,
                                                             const Observation& obs,
                                                             std::string* error) {
  using lang::Op;
  control::Primitive p;
  const auto X_WT = frame_in_world(task_frame_, obs);
  if (!X_WT) {
    *error = "task frame '" + task_frame_ + "' is not defined";
    return std::nullopt;
  }
  p.X_WT = *X_WT;
  p.selection = selection_;
  p.preload_T = preload_;
  p.velocity_T = velocity_;
  p.guards = guards_;
  p.duration_s = time_s_;
  p.max_guard_m = max_guard_m_;
  p.max_guard_rad = max_guard_rad_;
  switch (c.op) {
    case Op::kMove: {
      const geometry::Vector6 d = six(c);
      p.kind = control::PrimitiveKind::kMove;
      // T6 turns about its own origin; the axes are the task frame's.
      p.X_WT.translation() = obs.X_WE.translation();
      p.displacement_T << d.head<3>(), rotation_vector_of_rpy(d.tail<3>(), selection_);
      break;
    }
    case Op::kSlide: {
      const auto t = vector_value(c.args.at(0));
      if (!t) {
        *error = "vector label '" + c.args.at(0).text + "' is not defined";
        return std::nullopt;
      }
      p.kind = control::PrimitiveKind::kSlide;
      p.displacement_T << *t, Vector3::Zero();
      break;
    }
    case Op::kPivot: {
      const auto o = vector_value(c.args.at(3));
      if (!o) {
        *error = "vector label '" + c.args.at(3).text + "' is not defined";
        return std::nullopt;
      }
      p.kind = control::PrimitiveKind::kPivot;
      p.pivot_dim_m = resolve(c.args.at(2).scalars.at(0));
      p.displacement_T << Vector3::Zero(), rotation_vector_of_rpy(*o, selection_);
      break;
    }
    case Op::kGrasp:
      p.kind = control::PrimitiveKind::kGrasp;
      p.gripper_opening_m = 0.0;
      break;
    case Op::kRelease:
      p.kind = control::PrimitiveKind::kRelease;
      p.gripper_opening_m = config_.gripper_max_opening_m;
      break;
    case Op::kInsert:
      *error = "Insert is a procedure of several primitives (insert_begin), not one primitive";
      return std::nullopt;
    default:
      *error = "not a motion construct";
      return std::nullopt;
  }
  // Guards and Time belong to this motion only (App. B.2).
  guards_ = control::Guards{};
  time_s_ = 0.0;
  return p;
}

Output Interpreter::fail(const Queued& q, const std::string& code, const std::string& reason,
                         double now_s, const Observation& obs, const geometry::Vector6& wrench) {
  Output out;
  auto s = status(q, State::kFailed, now_s, obs);
  s.reason = reason;
  s.termination = code;
  s.wrench_E = to_array(wrench);
  out.statuses.push_back(s);
  transport::Alert alert;
  alert.header = {config_.source, alert_seq_++, now_s};
  alert.severity = transport::Alert::Severity::kError;
  alert.code = code;
  std::ostringstream message;
  message << "stream " << q.stream_id << " command " << q.index << " (seq " << q.seq << ") "
          << lang::print(q.command) << " failed: " << reason << "; " << queue_.size()
          << " queued command(s) discarded; halted until resume";
  alert.message = message.str();
  alert.stream_id = q.stream_id;
  alert.seq = q.seq;
  alert.X_WE = pose_value(obs.X_WE);
  alert.wrench_E = to_array(wrench);
  out.alerts.push_back(alert);
  for (const auto& later : queue_) {
    auto d = status(later, State::kDiscarded, now_s, obs);
    d.reason = "discarded after the failure of seq " + std::to_string(q.seq);
    out.statuses.push_back(d);
  }
  queue_.clear();
  running_.reset();
  insert_.reset();
  halted_ = true;
  return out;
}

Output Interpreter::advance(double now_s, const Observation& obs, bool controller_busy) {
  Output out;
  track_contact(obs);
  if (!halted_ && !controller_busy && running_ && insert_ && insert_->pending) {
    out.primitive = std::move(insert_->pending);  // the Insert procedure's next primitive
    insert_->pending.reset();
    return out;
  }
  if (halted_ || controller_busy || running_) return out;
  while (!queue_.empty()) {
    Queued q = std::move(queue_.front());
    queue_.pop_front();
    if (!is_motion(q.command.op)) {
      const std::string error = apply(q.command, obs);
      if (!error.empty()) {
        auto failed = fail(q, "execution_error", lang::print(q.command) + ": " + error, now_s, obs,
                           obs.wrench_E);
        out.statuses.insert(out.statuses.end(), failed.statuses.begin(), failed.statuses.end());
        out.alerts = std::move(failed.alerts);
        return out;
      }
      auto done = status(q, State::kDone, now_s, obs);
      done.termination = "applied";
      out.statuses.push_back(done);
      last_done_seq_ = q.seq;
      continue;
    }
    if (q.command.op == lang::Op::kInsert) {
      running_ = q;
      const std::string error = insert_begin(q.command, obs);
      if (!error.empty()) {
        auto failed = fail(q, "execution_error", lang::print(q.command) + ": " + error, now_s, obs,
                           obs.wrench_E);
        out.statuses.insert(out.statuses.end(), failed.statuses.begin(), failed.statuses.end());
        out.alerts = std::move(failed.alerts);
        return out;
      }
      out.statuses.push_back(status(q, State::kStarted, now_s, obs));
      out.primitive = std::move(insert_->pending);
      insert_->pending.reset();
      return out;
    }
    std::string error;
    auto primitive = primitive_for(q.command, obs, &error);
    if (!primitive) {
      auto failed = fail(q, "execution_error", error, now_s, obs, obs.wrench_E);
      out.statuses.insert(out.statuses.end(), failed.statuses.begin(), failed.statuses.end());
      out.alerts = std::move(failed.alerts);
      return out;
    }
    out.statuses.push_back(status(q, State::kStarted, now_s, obs));
    running_ = std::move(q);
    out.primitive = std::move(primitive);
    return out;
  }
  return out;
}

Output Interpreter::finish(const control::Report& report, double now_s, const Observation& obs) {
  Output out;
  if (!running_) return out;
  if (insert_) return insert_step(report, now_s, obs);
  Queued q = std::move(*running_);
  running_.reset();
  if (control::succeeded(report.termination)) {
    auto s = status(q, State::kDone, now_s, obs);
    s.termination = control::to_string(report.termination);
    s.reason = report.message;
    s.achieved_pose = pose_value(report.X_WE);
    out.statuses.push_back(s);
    last_done_seq_ = q.seq;
    if (q.command.op == lang::Op::kGrasp) grasping_ = true;
    if (q.command.op == lang::Op::kRelease) grasping_ = false;
    return out;
  }
  return fail(q, control::to_string(report.termination),
              report.message.empty() ? control::to_string(report.termination) : report.message,
              now_s, obs, report.final_F_T);
}

void Interpreter::resume() {
  halted_ = false;
  // Commands were dropped: the next stream does not continue the last accepted one.
  lang::ValidatorState state = validator_.state();
  state.any_stream = false;
  state.in_stream = false;
  state.guards.clear();
  state.time_pending = false;
  validator_ = lang::Validator(state);
  last_stream_id_ = 0;
  guards_ = control::Guards{};
  time_s_ = 0.0;
}

Output Interpreter::abort(double now_s, const Observation& obs) {
  Output out;
  for (const auto& q : queue_) {
    auto d = status(q, State::kDiscarded, now_s, obs);
    d.reason = "discarded by the operator's abort";
    out.statuses.push_back(d);
  }
  queue_.clear();
  halted_ = true;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Insert (<peg>, <hole>; axis; depth, clearance; force): the autonomous tight-tolerance
// insertion (seed §8 high-level procedure). Phases, each one or more controller primitives in the
// insertion frame I (z_I = axis in W, origin at the flange where the Insert starts):
//   approach  Move along z_I by `depth`, force guard F_contact on z.  No contact: inserted.
//             Contact with the tip within max_guard of the start: on the surface -> press.
//             Contact deeper: inside the hole (caught or bottomed) -> insertion.
//   press     Slide with no displacement for press_time_s, z force-controlled at `force`, so the
//             search starts at the pushing force (the position guard then measures only a drop).
//   search    Slides along the legs of a square spiral (pitch ~ clearance) out to the search
//             radius, z force-controlled at `force` with a position guard of the drop on z.
//             The guard fires: the peg dropped into the hole -> insertion. All legs done: failed.
//   insertion Move along z_I to the surface + depth, x_I and y_I force-controlled at zero force
//             (compliance to the hole's centre), force guard `force` on z: reaching the depth or
//             bottoming within depth_tolerance_m of it is success, stopping earlier is a jam.
// Depth is measured from the surface around the hole (found by the approach's contact), or from
// the start pose when the approach met nothing.

namespace {
const char* phase_name(int phase) {
  switch (phase) {
    case 0: return "approach";
    case 1: return "press";
    case 2: return "search";
    case 3: return "insertion";
  }
  return "?";
}

std::string mm(double m) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << m * 1e3 << " mm";
  return o.str();
}

std::string newtons(double f) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(1);
  o << f << " N";
  return o.str();
}

// Corners of a square spiral around 0 with pitch `step`, clipped at the Chebyshev radius `r`:
// legs of step, step, 2 step, 2 step, ... along +x, +y, -x, -y.
std::vector<Vector3> spiral_corners(double step, double r, std::size_t max_legs) {
  std::vector<Vector3> corners;
  const Vector3 dirs[4] = {Vector3::UnitX(), Vector3::UnitY(), -Vector3::UnitX(), -Vector3::UnitY()};
  Vector3 p = Vector3::Zero();
  for (std::size_t leg = 0; leg < max_legs; ++leg) {
    const double length = step * static_cast<double>(leg / 2 + 1);
    const Vector3& d = dirs[leg % 4];
    Vector3 q = p + length * d;
    const int axis = (leg % 2 == 0) ? 0 : 1;
    if (std::abs(q[axis]) > r + 1e-12) {
      q[axis] = std::copysign(r, q[axis]);  // the last leg ends on the boundary
      if ((q - p).norm() > 1e-9) corners.push_back(q);
      break;
    }
    corners.push_back(q);
    p = q;
  }
  return corners;
}
}  // namespace

std::string Interpreter::insert_phase() const {
  return insert_ ? phase_name(static_cast<int>(insert_->phase)) : "";
}

control::Primitive Interpreter::insert_primitive(control::PrimitiveKind kind) const {
  control::Primitive p;
  p.kind = kind;
  p.X_WT = insert_->X_WI;
  p.max_guard_m = 0.0;  // a leg ends exactly at its displacement: kGuardNotMet there
  p.max_guard_rad = 0.0;
  return p;
}

double Interpreter::insert_travel(const control::Report& report) const {
  // Commanded travel along z_I since the start, less the wrist's axial compression: where the
  // peg tip is (the arm's servo is far stiffer than the wrist; the measured flange lags the
  // command while moving, so the command is the better reference).
  return insert_->commanded_m -
         std::max(0.0, report.final_F_T[2]) / config_.insert.wrist_stiffness_N_per_m;
}

std::string Interpreter::insert_begin(const lang::Command& c, const Observation& obs) {
  const auto X_WT = frame_in_world(task_frame_, obs);
  if (!X_WT) return "task frame '" + task_frame_ + "' is not defined";
  const lang::Arg& axis_arg = c.args.at(2);
  const auto axis = vector_value(axis_arg);
  if (!axis) return "vector label '" + axis_arg.text + "' is not defined";
  geometry::Matrix3 R_W = X_WT->linear();
  if (axis_arg.form == lang::Arg::Form::kLabel && !axis_arg.frame.empty()) {
    const auto X_WR = frame_in_world(axis_arg.frame, obs);
    if (!X_WR) return "frame '" + axis_arg.frame + "' is not defined";
    R_W = X_WR->linear();
  }
  const Vector3 a_W = R_W * *axis;
  if (!(a_W.norm() > 1e-9) || !a_W.allFinite()) return "the insertion axis is a zero vector";
  InsertRun run;
  const Vector3 z = a_W.normalized();
  // x_I: the task frame's x made orthogonal to z (its y when x is along the axis).
  Vector3 x = X_WT->linear().col(0) - X_WT->linear().col(0).dot(z) * z;
  if (x.norm() < 1e-6) x = X_WT->linear().col(1) - X_WT->linear().col(1).dot(z) * z;
  x.normalize();
  geometry::Matrix3 R_WI;
  R_WI << x, z.cross(x), z;
  run.X_WI = geometry::make_pose(R_WI, obs.X_WE.translation());
  run.depth_m = c.args.at(3).scalars.at(0).coef;
  run.clearance_m = c.args.at(4).scalars.at(0).coef;
  run.force_N = std::abs(resolve(c.args.at(5).scalars.at(0)));
  run.contact_N = config_.forces.F_contact_N;
  const InsertParams& ip = config_.insert;
  if (!(run.depth_m > 0) || !(run.clearance_m > 0) || !(run.force_N > 0)) {
    return "depth, clearance and force must be positive";
  }
  run.radius_m = std::min(ip.max_search_radius_m, 2.0 * max_guard_m_);
  run.step_m = ip.search_step_factor * run.clearance_m;
  run.drop_m = std::min(std::max(run.clearance_m, ip.min_drop_m), 0.5 * run.depth_m);
  run.corners_I = spiral_corners(run.step_m, run.radius_m, ip.max_search_legs);
  insert_ = std::move(run);
  // Phase 1: guarded approach along the axis (all axes position-controlled).
  control::Primitive p = insert_primitive(control::PrimitiveKind::kMove);
  p.displacement_T << 0, 0, insert_->depth_m, 0, 0, 0;
  p.guards.force[2] = insert_->contact_N;
  p.duration_s = insert_->depth_m / ip.approach_speed_m_per_s;
  insert_->pending = p;
  guards_ = control::Guards{};
  time_s_ = 0.0;
  return "";
}

Output Interpreter::insert_step(const control::Report& report, double now_s, const Observation& obs) {
  using control::Termination;
  InsertRun& run = *insert_;
  const InsertParams& ip = config_.insert;
  const std::string phase = phase_name(static_cast<int>(run.phase));
  const Queued q = *running_;
  auto failed = [&](const std::string& code, const std::string& why) {
    return fail(q, code, "Insert " + phase + " failed: " + why, now_s, obs, report.final_F_T);
  };
  auto done = [&](double depth_reached, const std::string& how) {
    Output out;
    auto s = status(q, State::kDone, now_s, obs);
    s.termination = "inserted";
    std::ostringstream reason;
    reason << "inserted to " << mm(depth_reached) << " (depth " << mm(run.depth_m) << ") " << how;
    if (run.legs_done > 0) {
      reason << "; hole found by the search after " << run.legs_done << " leg(s), "
             << mm(run.found_I.head<2>().norm()) << " from the start";
    }
    s.reason = reason.str();
    s.achieved_pose = pose_value(report.X_WE);
    s.wrench_E = to_array(report.final_F_T);
    out.statuses.push_back(s);
    last_done_seq_ = q.seq;
    running_.reset();
    insert_.reset();
    return out;
  };
  // The insertion phase: lateral axes complying at zero force, the axis position-controlled to
  // the surface + depth with a force guard (bottoming or jamming).
  auto start_insertion = [&]() -> Output {
    // Unloaded at the end, the tip is where the command is.
    const double remaining = run.surface_m + run.depth_m - run.commanded_m;
    run.phase = InsertRun::Phase::kInsert;
    if (remaining <= 1e-4) return done(insert_travel(report) - run.surface_m, "(already at the depth)");
    control::Primitive p = insert_primitive(control::PrimitiveKind::kMove);
    p.selection = control::Selection::from_string("FFPPPP");
    p.displacement_T << 0, 0, remaining, 0, 0, 0;
    p.guards.force[2] = run.force_N;
    p.duration_s = remaining / ip.approach_speed_m_per_s;
    run.pending = p;
    return Output{};
  };
  auto next_leg = [&]() -> Output {
    if (run.next_corner >= run.corners_I.size()) {
      return fail(q, "insert_search",
                  "Insert search failed: hole not found within the search radius " + mm(run.radius_m) + " (" +
                        std::to_string(run.legs_done) + " spiral legs of pitch " + mm(run.step_m) +
                        ", pushing " + newtons(run.force_N) + ")",
                  now_s, obs, report.final_F_T);
    }
    const Vector3 target = run.corners_I[run.next_corner++];
    const Vector3 d = target - run.at_I;
    run.at_I = target;
    run.phase = InsertRun::Phase::kSearch;
    control::Primitive p = insert_primitive(control::PrimitiveKind::kSlide);
    p.selection = control::Selection::from_string("PPFPPP");
    p.preload_T[2] = run.force_N;
    p.displacement_T << d.x(), d.y(), 0, 0, 0, 0;
    p.guards.position[2] = run.drop_m;
    p.duration_s = d.norm() / ip.search_speed_m_per_s;
    run.pending = p;
    return Output{};
  };

  if (halted_) return failed("aborted", "aborted by the operator");
  // Every primitive of the procedure starts from the previous one's commanded pose in frame I,
  // and achieved_T is its commanded task displacement: the sum is the commanded travel.
  run.commanded_m += report.achieved_T[2];
  const Termination t = report.termination;
  const bool reached = t == Termination::kGuardNotMet || t == Termination::kCompleted;
  if (!reached && t != Termination::kGuard) {
    return failed(control::to_string(t), report.message.empty() ? control::to_string(t) : report.message);
  }
  switch (run.phase) {
    case InsertRun::Phase::kApproach: {
      if (reached) return done(insert_travel(report), "without contact on the approach (aligned)");
      const double tip = insert_travel(report);
      if (tip <= max_guard_m_) {
        // On the surface around the hole: settle at the pushing force, then search.
        run.surface_m = tip;
        run.phase = InsertRun::Phase::kPress;
        control::Primitive p = insert_primitive(control::PrimitiveKind::kSlide);
        p.selection = control::Selection::from_string("PPFPPP");
        p.preload_T[2] = run.force_N;
        p.duration_s = ip.press_time_s;
        run.pending = p;
        return Output{};
      }
      // Past where the surface can be: the peg is in the hole and stopped (caught or bottomed).
      run.surface_m = 0.0;
      return start_insertion();
    }
    case InsertRun::Phase::kPress: return next_leg();
    case InsertRun::Phase::kSearch:
      ++run.legs_done;
      if (t == Termination::kGuard) {  // dropped into the hole: where the flange was then
        run.found_I = run.X_WI.inverse() * report.X_WE.translation();
        return start_insertion();
      }
      return next_leg();
    case InsertRun::Phase::kInsert: {
      const double reached_depth = insert_travel(report) - run.surface_m;
      if (reached) return done(reached_depth, "at the commanded depth");
      if (reached_depth >= run.depth_m - ip.depth_tolerance_m) {
        return done(reached_depth, "bottomed (" + report.message + ")");
      }
      return failed("insert_jammed", "jammed at " + mm(reached_depth) + " of the depth " +
                                         mm(run.depth_m) + " (" + report.message + ")");
    }
  }
  return failed("execution_error", "unknown phase");
}

}  // namespace teleprog::interpreter
