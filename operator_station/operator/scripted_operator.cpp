#include "operator_station/operator/scripted_operator.h"

#include "common/geometry/rpy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace teleprog::scripted {

namespace {

using geometry::Matrix3;

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

using geometry::rotation_vector;

/// The wrench whose deadband + gain give the raw rate `rate` (exact inverse, for gain > 0).
Vector3 inverse_gain(const Vector3& rate, double gain, double band) {
  const double n = rate.norm();
  if (n == 0.0) return Vector3::Zero();
  return rate * ((n / gain + band) / n);
}

std::uint64_t mix(std::uint64_t seed) { return seed ^ 0xA5A5A5A55A5A5A5Aull; }

}  // namespace

ScriptedOperator::ScriptedOperator(Plan plan, const master::LoopParams& loop)
    : plan_(std::move(plan)),
      loop_(loop),
      dt_loop_(loop.period_s),
      tremor_p_(plan_.op.tremor_amplitude_m, plan_.op.tremor_low_hz, plan_.op.tremor_high_hz, plan_.op.seed),
      tremor_r_(plan_.op.tremor_amplitude_rad, plan_.op.tremor_low_hz, plan_.op.tremor_high_hz,
                mix(plan_.op.seed)) {
  const OperatorParams& op = plan_.op;
  if (!(dt_loop_ > 0) || !std::isfinite(dt_loop_)) {
    throw std::invalid_argument("ScriptedOperator: loop period_s must be finite and > 0, got " + num(dt_loop_));
  }
  if (op.input_rate_hz * dt_loop_ > 1.0 + 1e-9) {
    throw std::invalid_argument("ScriptedOperator: plan input_rate_hz " + num(op.input_rate_hz) +
                                " exceeds the loop rate " + num(1.0 / dt_loop_) + " Hz");
  }
  loop_.input.validate();
  if (!(loop_.input.translation_gain_m_per_s_per_N > 0) || !(loop_.input.rotation_gain_rad_per_s_per_Nm > 0)) {
    throw std::invalid_argument("ScriptedOperator: the input pipeline's gains must be > 0 (got " +
                                num(loop_.input.translation_gain_m_per_s_per_N) + " m/s/N, " +
                                num(loop_.input.rotation_gain_rad_per_s_per_Nm) + " rad/s/Nm)");
  }
  const double s = loop_.scaling.translation_scale;
  if (!(s > 0)) throw std::invalid_argument("ScriptedOperator: translation_scale must be > 0, got " + num(s));
  auto check_speed = [&](double v, double w, const std::string& where) {
    if (v / s > loop_.input.max_speed_m_per_s * (1 + 1e-12)) {
      throw std::invalid_argument(where + " speed_m_per_s " + num(v) + " exceeds what the input pipeline passes: max_speed_m_per_s " +
                                  num(loop_.input.max_speed_m_per_s) + " x translation_scale " + num(s));
    }
    if (w > loop_.input.max_angular_speed_rad_per_s * (1 + 1e-12)) {
      throw std::invalid_argument(where + " speed_rad_per_s " + num(w) +
                                  " exceeds the input pipeline's max_angular_speed_rad_per_s " +
                                  num(loop_.input.max_angular_speed_rad_per_s));
    }
  };
  check_speed(op.speed_m_per_s, op.speed_rad_per_s, plan_.where.str() + ": operator");
  for (const Step& st : plan_.steps) {
    check_speed(st.speed_m_per_s.value_or(op.speed_m_per_s), st.speed_rad_per_s.value_or(op.speed_rad_per_s),
                st.where.str());
  }
}

int ScriptedOperator::reading_index(long long cycle) const {
  return static_cast<int>(std::floor(static_cast<double>(cycle) * dt_loop_ * plan_.op.input_rate_hz + 1e-9));
}

void ScriptedOperator::restart_step(std::size_t index) {
  if (index >= plan_.steps.size()) {
    throw std::out_of_range("restart_step: index " + std::to_string(index) + " >= " +
                            std::to_string(plan_.steps.size()) + " steps");
  }
  current_ = static_cast<int>(index);
  failed_ = false;
  holding_ = false;
  failure_.clear();
  st_ = StepState{};
}

void ScriptedOperator::fail(const std::string& why) {
  const Step& s = plan_.steps[static_cast<std::size_t>(current_)];
  std::string where = s.where.file;
  if (s.where.line > 0) where += ":" + std::to_string(s.where.line);
  failed_ = true;
  failure_ = "plan step " + std::to_string(current_) + " (" + to_string(s.action) +
             (s.label.empty() ? "" : " '" + s.label + "'") + " at " + where + "): " + why;
  out_.failed_step = current_;
}

const OperatorOutput& ScriptedOperator::step(const master::Observation& seen) {
  out_.input.events.clear();
  out_.events_step = -1;
  out_.new_reading = false;
  out_.completed_step = -1;
  out_.failed_step = -1;
  const long long k = cycle_++;
  if (k > 0 && reading_index(k) == reading_index(k - 1)) return out_;  // hold the reading
  int n = 1;
  while (reading_index(k + n) == reading_index(k)) ++n;
  out_.new_reading = true;
  const double t = static_cast<double>(k) * dt_loop_;
  v_W_.setZero();
  w_W_.setZero();
  if (!holding_ && !failed_ && !done()) {
    if (!st_.started) {
      start_step(seen);
    } else {
      const int r = evaluate_step(seen);
      if (r > 0) {
        out_.completed_step = current_;
        ++current_;
        st_ = StepState{};
        if (!done()) start_step(seen);
      } else if (r == 0) {
        // A slide or pivot frozen by a new contact (or a contact mode lost and regained), or a
        // step with an in_mode frozen by a contact that appeared during it (e.g. the finger
        // left touching a block that pushing released): the operator presses the mode button
        // again.
        const Step& s = plan_.steps[static_cast<std::size_t>(current_)];
        const bool contact_step = s.action == Action::slide || s.action == Action::pivot;
        const bool frozen_in_mode = s.mode && s.action != Action::mode && seen.mode == filter::Mode::freeze;
        if ((contact_step || frozen_in_mode) && seen.mode != *s.mode && !seen.constraints.empty()) {
          emit(master::OperatorEventKind::select_mode).mode = *s.mode;
        }
      }
    }
    if (!failed_ && !done()) intend(seen, n * dt_loop_);
  }
  make_reading(seen.X_WE, t, n);
  return out_;
}

master::OperatorEvent& ScriptedOperator::emit(master::OperatorEventKind kind) {
  out_.input.events.push_back({});
  out_.input.events.back().kind = kind;
  out_.events_step = current_;
  return out_.input.events.back();
}

void ScriptedOperator::start_step(const master::Observation& seen) {
  const Step& s = plan_.steps[static_cast<std::size_t>(current_)];
  st_ = StepState{};
  st_.started = true;
  st_.t_start_s = time_s() - dt_loop_;  // the cycle being served
  st_.X_WE_start = seen.X_WE;
  st_.X_WE_goal = st_.X_WE_start;
  st_.held_at_start = seen.held;
  for (const world::Contact& c : seen.contacts) st_.contacts_at_start.push_back({{c.f1.object, c.f2.object}, c.type});

  using Kind = master::OperatorEventKind;
  if (s.mode && (s.action == Action::mode || *s.mode != seen.mode)) emit(Kind::select_mode).mode = *s.mode;

  switch (s.action) {
    case Action::move_to: {
      Pose X_WF_now = seen.X_WE;  // the frame that goes to the target, now
      if (s.target.frame == TargetFrame::held) {
        if (seen.held.empty()) return fail("move_to with frame held: nothing is held");
        X_WF_now = seen.pose_of(seen.held);
      }
      Pose X_WF_goal = s.target.X_W_target;
      if (s.target.relative_to) {
        const int b = seen.find_body(*s.target.relative_to);
        if (b < 0) return fail("move_to relative_to: unknown object '" + *s.target.relative_to + "'");
        X_WF_goal = Pose::Identity();
        X_WF_goal.linear() = s.target.rpy_rad ? geometry::rpy_to_matrix(*s.target.rpy_rad) : X_WF_now.linear();
        X_WF_goal.translation() = seen.X_WO[static_cast<std::size_t>(b)].translation() + s.target.offset_m_W;
      }
      // X_WE_goal = X_WF_goal * X_FE with the current (rigid) X_FE.
      st_.X_WE_goal = X_WF_goal * (X_WF_now.inverse() * seen.X_WE);
      break;
    }
    case Action::slide:
    case Action::pivot:
      if (seen.constraints.empty()) {
        return fail(std::string(to_string(s.action)) + " needs a contact: there is none at the step's start");
      }
      break;
    case Action::grasp:
      emit(Kind::grasp).object = s.object;
      break;
    case Action::release:
      emit(Kind::release);
      break;
    case Action::insert:
      emit(Kind::insert).insert = s.insert;
      break;
    case Action::approach:
    case Action::push:
    case Action::mode:
      break;
  }
}

bool ScriptedOperator::contact_condition(const Until& u, const master::Observation& seen) const {
  if (!u.has_contact_condition()) return false;
  const auto name = [&](int body) -> const std::string& { return seen.body_names.at(static_cast<std::size_t>(body)); };
  for (const world::Contact& c : seen.contacts) {
    if (u.contact_with && name(c.f1.object) != *u.contact_with && name(c.f2.object) != *u.contact_with) {
      continue;
    }
    if (u.contact_type && c.type != *u.contact_type) continue;
    if (!u.contact_with) {  // contact_type alone: only contacts new since the step's start count
      const auto key = std::make_pair(std::make_pair(c.f1.object, c.f2.object), c.type);
      if (std::find(st_.contacts_at_start.begin(), st_.contacts_at_start.end(), key) != st_.contacts_at_start.end()) {
        continue;
      }
    }
    return true;
  }
  return false;
}

namespace {
std::string describe_contact(const Until& u) {
  std::string s = "no ";
  if (u.contact_type) s += std::string(world::to_string(*u.contact_type)) + " ";
  s += "contact";
  if (u.contact_with) s += " with '" + *u.contact_with + "'";
  return s;
}
}  // namespace

int ScriptedOperator::evaluate_step(const master::Observation& seen) {
  const Step& s = plan_.steps[static_cast<std::size_t>(current_)];
  const Until& u = s.until;
  const double elapsed = time_s() - dt_loop_ - st_.t_start_s;
  const Pose& X = seen.X_WE;
  const filter::Mode mode = seen.mode;
  const double travelled = (X.translation() - st_.X_WE_start.translation()).dot(s.direction_W);
  const double turned = rotation_vector(X.linear() * st_.X_WE_start.linear().transpose()).dot(s.axis_W);
  std::string missing;
  if (contact_condition(u, seen)) return 1;
  switch (s.action) {
    case Action::move_to: {
      const double dp = (st_.X_WE_goal.translation() - X.translation()).norm();
      const double dr = geometry::rotation_angle(st_.X_WE_goal, X);
      if (dp <= u.position_tolerance_m && dr <= u.orientation_tolerance_rad) return 1;
      missing = "goal not reached (" + num(dp) + " m, " + num(dr) + " rad away)";
      break;
    }
    case Action::approach:
    case Action::slide:
    case Action::push:
      if (s.distance_m && travelled >= *s.distance_m - u.position_tolerance_m) return 1;
      if (s.max_distance_m && travelled > *s.max_distance_m) {
        fail(describe_contact(u) + " within max_distance_m " + num(*s.max_distance_m) + " (travelled " +
             num(travelled) + " m)");
        return -1;
      }
      missing = u.has_contact_condition() ? describe_contact(u) : "travelled " + num(travelled) + " m";
      if (s.distance_m) missing += " of " + num(*s.distance_m) + " m";
      break;
    case Action::pivot:
      if (s.angle_rad && turned >= *s.angle_rad - u.orientation_tolerance_rad) return 1;
      if (s.max_angle_rad && turned > *s.max_angle_rad) {
        fail(describe_contact(u) + " within max_angle_rad " + num(*s.max_angle_rad) + " (turned " +
             num(turned) + " rad)");
        return -1;
      }
      missing = u.has_contact_condition() ? describe_contact(u) : "turned " + num(turned) + " rad";
      if (s.angle_rad) missing += " of " + num(*s.angle_rad) + " rad";
      break;
    case Action::mode:
      // Free sub-modes are remembered by the controller until every contact is broken.
      if (mode == *s.mode || filter::is_free(*s.mode)) return 1;
      missing = std::string("mode is ") + filter::to_string(mode) + ", wanted " + filter::to_string(*s.mode);
      break;
    case Action::grasp:
      if (seen.held == s.object) return 1;
      missing = "'" + s.object + "' is not held";
      break;
    case Action::release:
      // Released: nothing held, or no longer what was held (a station may hold its tool again).
      if (seen.held.empty() || seen.held != st_.held_at_start) return 1;
      missing = "'" + seen.held + "' is still held";
      break;
    case Action::insert:
      return 1;
  }
  if (elapsed >= u.timeout_s - 1e-9) {
    fail("timeout after " + num(u.timeout_s) + " s: " + missing);
    return -1;
  }
  return 0;
}

void ScriptedOperator::intend(const master::Observation& seen, double dt_r) {
  const Step& s = plan_.steps[static_cast<std::size_t>(current_)];
  const double v_max = s.speed_m_per_s.value_or(plan_.op.speed_m_per_s);
  const double w_max = s.speed_rad_per_s.value_or(plan_.op.speed_rad_per_s);
  const Pose& X = seen.X_WE;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Remaining motion in "seconds at full speed" and the unit-speed direction of the motion.
  double rho = 0;
  Vector3 v_dir = Vector3::Zero(), w_dir = Vector3::Zero();  // rates at u = 1
  switch (s.action) {
    case Action::move_to: {
      const Vector3 e_t = st_.X_WE_goal.translation() - X.translation();
      const Vector3 e_r = rotation_vector(st_.X_WE_goal.linear() * X.linear().transpose());
      rho = std::max(e_t.norm() / v_max, e_r.norm() / w_max);
      if (rho > 0) {
        v_dir = e_t / rho;
        w_dir = e_r / rho;
      }
      break;
    }
    case Action::approach:
    case Action::slide:
    case Action::push: {
      const double travelled = (X.translation() - st_.X_WE_start.translation()).dot(s.direction_W);
      rho = s.distance_m ? std::max(0.0, *s.distance_m - travelled) / v_max : kInf;
      v_dir = v_max * s.direction_W;
      break;
    }
    case Action::pivot: {
      const double turned = rotation_vector(X.linear() * st_.X_WE_start.linear().transpose()).dot(s.axis_W);
      rho = s.angle_rad ? std::max(0.0, *s.angle_rad - turned) / w_max : kInf;
      w_dir = w_max * s.axis_W;
      break;
    }
    default:
      break;
  }
  // Trapezoid on the normalised speed u: ramp up, cruise, ramp down to stop exactly at the goal.
  double u = rho > 0 ? 1.0 : 0.0;
  const double T = plan_.op.ramp_time_s;
  if (T > 0 && rho > 0) u = std::min({u, st_.u + dt_r / T, std::sqrt(2.0 * rho / T)});
  if (rho < kInf) u = std::min(u, rho / dt_r);
  st_.u = u;
  v_W_ = u * v_dir;
  w_W_ = u * w_dir;
  // Pivoting: the hand turns the held object about the contact, so the wrist moves rigidly
  // about the contact point (mean of the constraint points): v = ω × (p_wrist - p_contact).
  if (s.action == Action::pivot && !seen.constraints.empty()) {
    Vector3 p_EoC_W = Vector3::Zero();
    for (const world::Constraint& c : seen.constraints) p_EoC_W += c.p_EoC_W;
    p_EoC_W /= static_cast<double>(seen.constraints.size());
    v_W_ += p_EoC_W.cross(w_W_);
  }
  // While sliding (or idle in slide mode) the hand presses into the contact normals it is not
  // moving along, so that tremor does not break the contact (the slide filter drops the press).
  const bool moving_freely = s.action == Action::move_to || s.action == Action::approach || s.action == Action::push ||
                             s.action == Action::pivot;
  if (!moving_freely && plan_.op.press_speed_m_per_s > 0 && !seen.constraints.empty()) {
    const Vector3 d = s.action == Action::slide ? s.direction_W : Vector3::Zero();
    Vector3 n_sum = Vector3::Zero();
    for (const world::Constraint& c : seen.constraints) {
      if (std::abs(c.n_W.dot(d)) < 0.7) n_sum += c.n_W;
    }
    if (n_sum.norm() > 1e-9) v_W_ -= plan_.op.press_speed_m_per_s * n_sum.normalized();
  }
}

void ScriptedOperator::make_reading(const Pose& X_WE, double t_s, int hold_cycles) {
  const master::InputParams& in = loop_.input;
  const double dt_r = hold_cycles * dt_loop_;
  const double tc = in.smoothing_time_constant_s;
  const double a_eff = tc > 0 ? 1.0 - std::exp(-dt_r / tc) : 1.0;  // smoother gain over the hold
  const bool active = !holding_ && !failed_ && !done();
  out_.intended_v_W = v_W_;
  out_.intended_w_W = w_W_;
  // Intended wrist rates W -> E -> H (workspace scaling inverted; rotations are not scaled).
  const Matrix3 R_EW = X_WE.linear().transpose();
  const Matrix3 R_HE = loop_.scaling.R_EH.transpose();
  const Vector3 v_H = R_HE * (R_EW * v_W_) / loop_.scaling.translation_scale;
  const Vector3 w_H = R_HE * (R_EW * w_W_);
  // Raw rates that bring the pipeline's smoother exactly to (v_H, w_H) by the end of the hold.
  Vector3 raw_v = Vector3::Zero(), raw_w = Vector3::Zero();
  if (active) {
    raw_v = mirror_v_H_ + (v_H - mirror_v_H_) / a_eff;
    raw_w = mirror_w_H_ + (w_H - mirror_w_H_) / a_eff;
    mirror_v_H_ = v_H;
    mirror_w_H_ = w_H;
    // Tremor: the hand's offset moves from p(t) to p(t + hold) during this reading.
    out_.tremor_p_H = tremor_p_.at(t_s);
    out_.tremor_r_H = tremor_r_.at(t_s);
    raw_v += (tremor_p_.at(t_s + dt_r) - out_.tremor_p_H) / dt_r;
    raw_w += (tremor_r_.at(t_s + dt_r) - out_.tremor_r_H) / dt_r;
  } else {  // hands off the handle: zero reading, the smoother decays
    mirror_v_H_ *= 1.0 - a_eff;
    mirror_w_H_ *= 1.0 - a_eff;
    out_.tremor_p_H.setZero();
    out_.tremor_r_H.setZero();
  }
  out_.input.handle.wrench_H.f = inverse_gain(raw_v, in.translation_gain_m_per_s_per_N, in.force_deadband_N);
  out_.input.handle.wrench_H.tau = inverse_gain(raw_w, in.rotation_gain_rad_per_s_per_Nm, in.torque_deadband_Nm);
  out_.input.handle.buttons = 0;
}

}  // namespace teleprog::scripted
