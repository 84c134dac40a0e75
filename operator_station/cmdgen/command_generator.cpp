#include "operator_station/cmdgen/command_generator.h"

#include "common/geometry/displacement.h"
#include "common/geometry/rpy.h"
#include "operator_station/cmdgen/commands.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace teleprog::cmdgen {
namespace {

using lang::Command;
using lang::Op;
using Six = std::array<double, 6>;

constexpr const char* kFContact = "F_contact";
constexpr const char* kFSlide = "F_slide";
constexpr const char* kFStick = "F_stick";
constexpr const char* kFPush = "F_push";
constexpr const char* kWrist = "WST";

double pow10(int decimals) {
  double q = 1.0;
  for (int i = 0; i < decimals; ++i) q *= 10.0;
  return q;
}

double round_to(double value, double inverse_quantum) {
  const double r = std::round(value * inverse_quantum) / inverse_quantum;
  return r == 0.0 ? 0.0 : r;
}

std::vector<ContactKey> keys_of(const std::vector<Contact>& contacts) {
  std::vector<ContactKey> keys;
  keys.reserve(contacts.size());
  for (const auto& c : contacts) keys.push_back(key_of(c));
  std::sort(keys.begin(), keys.end());
  return keys;
}

bool contains(const std::vector<ContactKey>& sorted, const ContactKey& k) {
  return std::binary_search(sorted.begin(), sorted.end(), k);
}

// The stream tilts a face/face contact onto an edge or vertex of the same pair (the face is
// no longer in contact at the end).
bool is_tilt_off(const std::vector<Contact>& start, const Contact& landing,
                 const std::vector<Contact>& end) {
  if (landing.type == world::ContactType::face_face) return false;
  const auto same_pair = [&](const Contact& c) {
    return c.f1.object == landing.f1.object && c.f2.object == landing.f2.object;
  };
  const bool was_face = std::any_of(start.begin(), start.end(), [&](const Contact& c) {
    return same_pair(c) && c.type == world::ContactType::face_face;
  });
  const bool still_face = std::any_of(end.begin(), end.end(), [&](const Contact& c) {
    return same_pair(c) && c.type == world::ContactType::face_face;
  });
  return was_face && !still_face;
}

// First contact of `contacts` whose key is not in `old_keys` (by key order: deterministic).
const Contact* first_added(const std::vector<Contact>& contacts,
                           const std::vector<ContactKey>& old_keys) {
  const Contact* best = nullptr;
  for (const auto& c : contacts) {
    if (contains(old_keys, key_of(c))) continue;
    if (!best || key_of(c) < key_of(*best)) best = &c;
  }
  return best;
}

// D = X_BT^-1 * X_BE1 * X_BE0^-1 * X_BT as (p, RPY o): the hybrid controller's increment.
Six increment(const Pose& X_BT, const Pose& X_BE0, const Pose& X_BE1) {
  const Pose D = X_BT.inverse() * X_BE1 * X_BE0.inverse() * X_BT;
  const geometry::Displacement d = geometry::from_pose(D);
  return {d.t.x(), d.t.y(), d.t.z(), d.r.x(), d.r.y(), d.r.z()};
}

Pose apply_increment(const Pose& X_BT, const Pose& X_BE0, const Six& v) {
  geometry::Displacement d;
  d.t = Vector3(v[0], v[1], v[2]);
  d.r = Vector3(v[3], v[4], v[5]);
  Pose X = X_BT * geometry::to_pose(d) * X_BT.inverse() * X_BE0;
  X.linear() = geometry::orthonormalize(X.linear());
  return X;
}

bool same(const lang::Scalar& a, const lang::Scalar& b) {
  return a.coef == b.coef && (a.coef == 0.0 || a.symbol == b.symbol);
}

std::array<lang::Scalar, 3> part(const std::array<lang::Scalar, 6>& six, int first) {
  return {six[first], six[first + 1], six[first + 2]};
}

lang::Arg vec_of(const Six& v, int first) { return build::vector(v[first], v[first + 1], v[first + 2]); }

enum class Kind { kNone, kFreeMove, kContactMove, kSlide, kPivot, kPush };

void positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << "GeneratorConfig." << name << " must be a finite number > 0, got " << v;
    throw std::invalid_argument(os.str());
  }
}

void decimals(int v, const char* name) {
  if (v < 0 || v > 9) {
    throw std::invalid_argument(std::string("GeneratorConfig.") + name +
                                " must be in 0..9, got " + std::to_string(v));
  }
}

}  // namespace

const char* to_string(MotionMode mode) {
  switch (mode) {
    case MotionMode::kFree: return "free";
    case MotionMode::kFreeFrozenOrientation: return "free-frozen-orientation";
    case MotionMode::kFreeFrozenPosition: return "free-frozen-position";
    case MotionMode::kFreeze: return "freeze";
    case MotionMode::kSlide: return "slide";
    case MotionMode::kPivot: return "pivot";
    case MotionMode::kPush: return "push";
  }
  return "?";
}

const char* to_string(StreamEnd end) {
  switch (end) {
    case StreamEnd::kContactAdded: return "contact-added";
    case StreamEnd::kContactRemoved: return "contact-removed";
    case StreamEnd::kModeChanged: return "mode-changed";
    case StreamEnd::kMaxTime: return "max-time";
    case StreamEnd::kGripper: return "gripper";
    case StreamEnd::kProcedure: return "procedure";
    case StreamEnd::kFlush: return "flush";
  }
  return "?";
}

void validate(const GeneratorConfig& c) {
  positive(c.max_stream_s, "max_stream_s");
  positive(c.tunnel_eps_t_m, "tunnel_eps_t_m");
  positive(c.tunnel_eps_r_rad, "tunnel_eps_r_rad");
  positive(c.eps_p_m, "eps_p_m");
  positive(c.eps_o_rad, "eps_o_rad");
  if (!(c.guard_factor >= 1.0) || !std::isfinite(c.guard_factor)) {
    throw std::invalid_argument("GeneratorConfig.guard_factor must be a finite number >= 1, got " +
                                std::to_string(c.guard_factor));
  }
  positive(c.slide_off_accel_m_per_s2, "slide_off_accel_m_per_s2");
  positive(c.slide_into_contact_guard, "slide_into_contact_guard");
  positive(c.departure_m, "departure_m");
  positive(c.secondary_min, "secondary_min");
  decimals(c.length_decimals, "length_decimals");
  decimals(c.angle_decimals, "angle_decimals");
  decimals(c.time_decimals, "time_decimals");
  decimals(c.axis_decimals, "axis_decimals");
}

namespace {

const Matrix3& checked_rotation(const Matrix3& R_BW) {
  const bool rotation = R_BW.allFinite() &&
                        (R_BW.transpose() * R_BW - Matrix3::Identity()).norm() < 1e-9 &&
                        std::abs(R_BW.determinant() - 1.0) < 1e-9;
  if (!rotation) {
    std::ostringstream os;
    os << "CommandGenerator: R_BW is not a rotation matrix:\n" << R_BW;
    throw std::invalid_argument(os.str());
  }
  return R_BW;
}

}  // namespace

CommandGenerator::CommandGenerator(GeneratorConfig config, const Matrix3& R_BW)
    : config_(config), R_BW_(checked_rotation(R_BW)) {
  validate(config_);
  inv_len_ = pow10(config_.length_decimals);
  inv_ang_ = pow10(config_.angle_decimals);
  inv_time_ = pow10(config_.time_decimals);
  inv_axis_ = pow10(config_.axis_decimals);
}

void CommandGenerator::check_sample(const Sample& s) const {
  std::ostringstream os;
  if (!std::isfinite(s.t_s)) {
    os << "Sample: t_s is not finite (" << s.t_s << ")";
  } else if (!buffer_.empty() && !(s.t_s > buffer_.back().t_s)) {
    os << "Sample at t_s = " << s.t_s << ": time must increase (previous sample at "
       << buffer_.back().t_s << ")";
  } else if (!geometry::is_finite(s.X_BE)) {
    os << "Sample at t_s = " << s.t_s << ": X_BE is not finite";
  } else if (s.mode == MotionMode::kPush && !s.push) {
    os << "Sample at t_s = " << s.t_s << ": push mode needs the pushing contact (Sample::push)";
  } else if (s.insert && !(s.insert->depth_m > 0 && s.insert->clearance_m > 0 &&
                           s.insert->axis_B.norm() > 0)) {
    os << "Sample at t_s = " << s.t_s << ": insert request needs depth > 0 (" << s.insert->depth_m
       << "), clearance > 0 (" << s.insert->clearance_m << ") and a non-zero axis_B";
  } else {
    for (const auto& c : s.contacts) {
      if (!(c.n_B.norm() > 0) || !c.n_B.allFinite() || !c.p_B.allFinite()) {
        os << "Sample at t_s = " << s.t_s << ": contact " << world::describe(c.f1, c.f2)
           << " has no valid normal or contact point";
        break;
      }
    }
  }
  if (!os.str().empty()) throw std::invalid_argument(os.str());
}

void CommandGenerator::open(std::vector<Sample> samples) {
  buffer_ = std::move(samples);
  state_index_ = buffer_.empty() ? 0 : buffer_.size() - 1;
  if (!buffer_.empty()) {
    open_keys_ = keys_of(buffer_[state_index_].contacts);
    open_mode_ = buffer_[state_index_].mode;
  }
}

std::vector<GeneratedStream> CommandGenerator::step(const Sample& s) {
  check_sample(s);
  std::vector<GeneratedStream> out;
  auto emit = [&out](std::optional<GeneratedStream> g) {
    if (g) out.push_back(std::move(*g));
  };
  if (!has_nominal_) {
    m_.nominal_X_BE = s.X_BE;
    has_nominal_ = true;
  }
  if (buffer_.empty()) {
    open({s});
  } else {
    const Sample last = buffer_.back();
    const std::vector<ContactKey> keys = keys_of(s.contacts);
    if (keys != open_keys_) {
      const bool added = std::any_of(keys.begin(), keys.end(),
                                     [&](const ContactKey& k) { return !contains(open_keys_, k); });
      bool departure = true;
      if (!added) {
        // Removed only: a decisive pull along a removed contact's normal leaves it (§6.3.6);
        // otherwise, while sliding, MO slid off the feature (§8.4.1, Figure 17-b).
        const Pose motion = s.X_BE * last.X_BE.inverse();
        departure = false;
        for (const auto& c : last.contacts) {
          if (contains(keys, key_of(c))) continue;
          const Vector3 moved = motion * c.p_B - c.p_B;
          if (moved.dot(c.n_B.normalized()) >= config_.departure_m) departure = true;
        }
        if (open_mode_ != MotionMode::kSlide) departure = true;
        // A grasp or release changes what is held, and with it the contacts: nothing slid off.
        if (s.gripper) departure = true;
      }
      if (added || !departure) {
        buffer_.push_back(s);
        emit(close(added ? StreamEnd::kContactAdded : StreamEnd::kContactRemoved,
                   added ? Transition::kInto : Transition::kSlideOff, nullptr));
        open({s});
      } else {
        emit(close(StreamEnd::kContactRemoved, Transition::kNone, nullptr));
        open({last, s});
      }
    } else if (s.mode != open_mode_) {
      emit(close(StreamEnd::kModeChanged, Transition::kNone, nullptr));
      open({last, s});
    } else {
      buffer_.push_back(s);
      if (s.t_s - buffer_.front().t_s >= config_.max_stream_s - 1e-9) {
        emit(close(StreamEnd::kMaxTime, Transition::kNone, nullptr));
        open({s});
      }
    }
  }
  if (s.gripper || s.insert) {
    emit(close(s.insert ? StreamEnd::kProcedure : StreamEnd::kGripper, Transition::kNone, &s));
    if (s.insert) {
      buffer_.clear();       // the procedure's outcome is the remote's: restart from the
      has_nominal_ = false;  // next sample's pose
    } else {
      open({s});
    }
  }
  return out;
}

std::optional<GeneratedStream> CommandGenerator::flush() {
  auto g = close(StreamEnd::kFlush, Transition::kNone, nullptr);
  buffer_.clear();
  return g;
}

void CommandGenerator::reset() {
  buffer_.clear();
  m_ = Mirror{};
  has_nominal_ = false;
  last_primary_.reset();
}

std::optional<GeneratedStream> CommandGenerator::close(StreamEnd end, Transition transition,
                                                       const Sample* event) {
  if (buffer_.empty()) return std::nullopt;
  GeneratedStream g;
  g.end = end;
  g.t_begin_s = buffer_.front().t_s;
  g.t_end_s = buffer_.back().t_s;
  g.samples = buffer_.size();
  generate_motion(g.commands, transition);
  if (event && event->gripper) {
    if (event->gripper->kind == GripperEvent::Kind::kGrasp) {
      g.commands.push_back(build::grasp(event->gripper->feature1, event->gripper->feature2));
    } else {
      g.commands.push_back(build::release());
    }
  }
  if (event && event->insert) {
    const InsertRequest& r = *event->insert;
    Matrix3 R_BT = Matrix3::Identity();
    if (m_.current_frame == kWrist) {
      R_BT = m_.nominal_X_BE.linear();
    } else {
      for (const auto& f : m_.frames)
        if (f.name == m_.current_frame) R_BT = f.frame.R_BT;
    }
    const Vector3 a = R_BT.transpose() * r.axis_B.normalized();
    g.commands.push_back(build::insert(r.peg, r.hole, round_to(a.x(), inv_axis_),
                                       round_to(a.y(), inv_axis_), round_to(a.z(), inv_axis_),
                                       round_to(r.depth_m, inv_len_),
                                       round_to(r.clearance_m, inv_len_ * 10)));
    m_.contact = lang::ContactState::kEstablished;
    m_.contact_type.clear();
  }
  if (g.commands.empty()) return std::nullopt;
  return g;
}

void CommandGenerator::generate_motion(std::vector<Command>& out, Transition transition) {
  if (buffer_.size() < 2) return;
  const Sample& st = buffer_[state_index_];
  // The contact geometry at the start of the stream: the shared first sample when it is in the
  // same contact state (the frame is where the motion starts), else the state sample.
  const std::vector<Contact>& start_contacts =
      keys_of(buffer_.front().contacts) == open_keys_ ? buffer_.front().contacts : st.contacts;
  const Sample& last = buffer_.back();

  Kind kind = Kind::kNone;
  std::array<bool, 6> dof{true, true, true, true, true, true};  // tunnel-filter DOF in T
  if (st.mode == MotionMode::kFreeze) {
    kind = Kind::kNone;
  } else if (start_contacts.empty()) {
    kind = Kind::kFreeMove;
    if (st.mode == MotionMode::kFreeFrozenOrientation) dof = {true, true, true, false, false, false};
    if (st.mode == MotionMode::kFreeFrozenPosition) dof = {false, false, false, true, true, true};
  } else {
    switch (st.mode) {
      case MotionMode::kSlide: kind = Kind::kSlide; break;
      case MotionMode::kPivot: kind = Kind::kPivot; break;
      case MotionMode::kPush: kind = Kind::kPush; break;
      default: kind = Kind::kContactMove; break;
    }
  }
  if (kind == Kind::kNone) return;
  const bool pivoting = kind == Kind::kPivot;

  // The contact the stream ends in (kInto): the landing contact, and for the pivot the hint that
  // aligns n_y with it (§8.4.2: the x axis of the task frame is the torque axis).
  const Contact* landing =
      transition == Transition::kInto ? first_added(last.contacts, open_keys_) : nullptr;
  // Tilting out of a face/face contact onto one of its edges or corners (§5.7, Figure 5-d/e):
  // the new contact lies in the old face, so the stream is the start of a pivot about it. Its
  // frame, compliance and carried rotation are the new contact's (about the old face's centroid
  // the remote would press half the face into the surface), and nothing lands: no guard.
  std::vector<Contact> tilt_contacts;
  if (pivoting && landing && is_tilt_off(start_contacts, *landing, last.contacts)) {
    // The pair's face contact becomes the new edge (or vertex) contact; other contacts stay.
    for (const Contact& c : start_contacts) {
      const bool same_pair = c.f1.object == landing->f1.object && c.f2.object == landing->f2.object;
      if (!(same_pair && c.type == world::ContactType::face_face)) tilt_contacts.push_back(c);
    }
    tilt_contacts.push_back(*landing);
    landing = nullptr;
    transition = Transition::kNone;
  }
  const std::vector<Contact>& contacts = tilt_contacts.empty() ? start_contacts : tilt_contacts;
  const int primary = primary_contact(contacts, pivoting, R_BW_, last_primary_);
  const Contact* prim =
      primary >= 0 ? &contacts[static_cast<std::size_t>(primary)] : nullptr;
  const bool primary_kept =
      prim && std::any_of(last.contacts.begin(), last.contacts.end(),
                          [&](const Contact& c) { return key_of(c) == key_of(*prim); });
  Vector3 lever_B = Vector3::Zero();  // from the pivot point to where the reaction jumps
  if (pivoting && landing && prim) {
    const Vector3 n = landing->n_B.normalized();
    const Vector3 d = landing->p_B - prim->p_B;
    // Type change (vertex/face -> edge/face, edge/face -> face/face): the landing feature
    // contains the pivot point and its far end is twice as far as its centroid (App. C: the
    // torque jumps by f * l). A separate new contact: its own contact point.
    lever_B = primary_kept ? d : Vector3(2.0 * (d - d.dot(n) * n));
  }

  // Task frame of the stream (computed on the state sample, as the remote will build it).
  TaskFrame frame;
  Compliance comp;
  std::array<lang::Scalar, 6> preload{};
  std::array<bool, 6> force{};
  if (kind == Kind::kSlide || kind == Kind::kPivot || kind == Kind::kContactMove) {
    std::optional<Vector3> hint;
    if (pivoting && lever_B.norm() > 1e-9) hint = lever_B;
    frame = task_frame(contacts, pivoting, R_BW_, hint, last_primary_);
    if (kind != Kind::kContactMove) {
      comp = compliance(contacts, primary, frame, pivoting, config_.secondary_min);
      force = comp.force;
      for (int i = 0; i < 6; ++i) {
        if (comp.preload_coef[static_cast<std::size_t>(i)] != 0.0)
          preload[static_cast<std::size_t>(i)] = build::scalar(
              comp.preload_coef[static_cast<std::size_t>(i)], pivoting ? kFStick : kFSlide);
      }
    }
  } else if (kind == Kind::kPush) {
    try {
      frame = pushing_frame(st.push->p_B, st.push->n_p_B, prim->n_B);
    } catch (const std::invalid_argument&) {
      frame = contact_task_frame(*prim, R_BW_);  // degenerate pushing geometry: the support's frame
    }
    preload[0] = build::scalar(1.0, kFPush);  // B.2: preload on a P axis pushes
  }

  // §7: compress the samples over the free DOF of the contact state, in the task frame.
  const Pose X_BT_filter = kind == Kind::kFreeMove ? buffer_.front().X_BE : frame.X_BT();
  if (kind == Kind::kSlide) dof = {!force[0], !force[1], !force[2], false, false, false};
  if (kind == Kind::kPivot) dof = {false, false, false, !force[3], !force[4], !force[5]};
  if (kind == Kind::kPush) dof = {true, true, true, false, false, false};
  if (std::none_of(dof.begin(), dof.end(), [](bool b) { return b; })) return;
  trajectory::TunnelParams tunnel;
  tunnel.eps_t_m = config_.tunnel_eps_t_m;
  tunnel.eps_r_rad = config_.tunnel_eps_r_rad;
  tunnel.free_dof = dof;
  tunnel.subdivision = config_.subdivision;
  std::vector<trajectory::GeneralizedPosition> gp(buffer_.size());
  const Pose X_TB = X_BT_filter.inverse();
  const Matrix3 R_TE0 = (X_TB * buffer_.front().X_BE).linear();
  for (std::size_t i = 0; i < buffer_.size(); ++i) {
    const Pose X_TE = X_TB * buffer_[i].X_BE;
    gp[i].t = X_TE.translation();
    gp[i].r = trajectory::rotation_vector(X_TE.linear() * R_TE0.transpose());
  }
  const std::vector<std::size_t> kept = trajectory::filter(gp, tunnel);

  // Which components each motion command carries.
  std::array<bool, 6> carried{true, true, true, true, true, true};
  if (kind == Kind::kSlide) carried = {!force[0], !force[1], !force[2], false, false, false};
  if (kind == Kind::kPivot) carried = {false, false, false, !force[3], !force[4], !force[5]};
  if (kind == Kind::kPush) carried = {true, true, true, false, false, false};
  const bool timed = kind == Kind::kFreeMove || config_.time_in_contact;
  const bool guarded = (transition == Transition::kInto && kind != Kind::kPush) ||
                       (transition == Transition::kSlideOff && kind == Kind::kSlide);

  // Work on a copy of the mirror: a stream whose motions all round to zero emits nothing.
  const Mirror saved = m_;
  std::vector<Command> cmds;
  if (guarded) ensure_tolerance(cmds);
  TaskFrame remote_frame = frame;
  switch (kind) {
    case Kind::kFreeMove:
      ensure_wrist_frame(cmds);
      ensure_mode(cmds, {}, {});
      break;
    case Kind::kContactMove:
      remote_frame = ensure_frame(cmds, frame);
      ensure_mode(cmds, {}, {});
      break;
    case Kind::kSlide:
    case Kind::kPivot: {
      ensure_contact(cmds, world::to_string(prim->f1.type), world::to_string(prim->f2.type));
      // A translation does not depend on T's origin, but the hybrid controller takes torques
      // about it: a slide with zero-torque (F) rotational axes needs the origin at the contact.
      const bool origin_matters = pivoting || force[3] || force[4] || force[5];
      remote_frame = ensure_frame(cmds, frame, origin_matters);
      ensure_mode(cmds, force, preload);
      break;
    }
    case Kind::kPush:
      ensure_contact(cmds, "face", "face");  // §6.4.1: a planar pushing contact
      remote_frame = ensure_frame(cmds, frame, false);
      ensure_mode(cmds, {}, preload);
      break;
    case Kind::kNone: break;
  }

  std::size_t motions = 0;
  for (std::size_t k = 1; k < kept.size(); ++k) {
    const Sample& a = buffer_[kept[k - 1]];
    const Sample& b = buffer_[kept[k]];
    const bool final_motion = k + 1 == kept.size();
    std::vector<Command> guards;
    Pose X_BT_motion = kind == Kind::kFreeMove ? m_.nominal_X_BE : remote_frame.X_BT();
    std::string target_f1, target_f2;
    double dim_m = 0.0;
    if (pivoting && prim) {
      target_f1 = world::to_string(prim->f1.type);
      target_f2 = world::to_string(prim->f2.type);
      // Informative size when no target contact is reached: the lever arm wrist -> contact.
      dim_m = std::max(round_to((prim->p_B - a.X_BE.translation()).norm(), inv_len_),
                       1.0 / inv_len_);
    }
    if (final_motion && transition == Transition::kInto && landing &&
        (kind == Kind::kFreeMove || kind == Kind::kContactMove)) {
      // Guarded approach: the last motion runs in the new contact's task frame, guarded by the
      // contact force along its normal; the overtravel limit is the stated Tolerance.
      std::vector<Command> frame_cmds;
      const TaskFrame approach =
          ensure_frame(frame_cmds, task_frame(last.contacts, false, R_BW_, std::nullopt, last_primary_));
      cmds.insert(cmds.end(), frame_cmds.begin(), frame_cmds.end());
      X_BT_motion = approach.X_BT();
      const Vector3 n_T = approach.R_BT.transpose() * landing->n_B.normalized();
      const Six g{round_to(n_T.x(), 1e3), round_to(n_T.y(), 1e3), round_to(n_T.z(), 1e3), 0, 0, 0};
      guards.push_back(build::guard(Op::kGuardForce,
                                    build::vector({build::scalar(g[0], kFContact),
                                                   build::scalar(g[1], kFContact),
                                                   build::scalar(g[2], kFContact)}),
                                    build::number(0)));
    } else if (final_motion && transition == Transition::kInto && landing && kind == Kind::kSlide) {
      // §8.4.1 (Figure 17-a): stop on the force discontinuity along the sliding direction.
      const Vector3 n_T = remote_frame.R_BT.transpose() * landing->n_B.normalized();
      std::array<lang::Scalar, 3> f{};
      bool any = false;
      for (int i = 0; i < 3; ++i) {
        const double c = force[static_cast<std::size_t>(i)]
                             ? 0.0
                             : round_to(n_T(i) * config_.slide_into_contact_guard, 1e3);
        f[static_cast<std::size_t>(i)] = build::scalar(c, kFSlide);
        any = any || c != 0.0;
      }
      if (any) guards.push_back(build::guard(Op::kGuardForce, build::vector(f), build::number(0)));
    } else if (final_motion && transition == Transition::kInto && landing && pivoting) {
      // §8.4.2 / App. C: the torque about the pivot point jumps by lever x (F_stick n).
      const Vector3 tau_T =
          remote_frame.R_BT.transpose() * lever_B.cross(landing->n_B.normalized());
      std::array<lang::Scalar, 3> tau{};
      bool any = false;
      for (int i = 0; i < 3; ++i) {
        const double c = force[static_cast<std::size_t>(3 + i)] ? 0.0 : round_to(tau_T(i), inv_len_);
        tau[static_cast<std::size_t>(i)] = build::scalar(c, kFStick);
        any = any || c != 0.0;
      }
      if (any) guards.push_back(build::guard(Op::kGuardForce, build::number(0), build::vector(tau)));
      target_f1 = world::to_string(landing->f1.type);
      target_f2 = world::to_string(landing->f2.type);
      dim_m = std::max(round_to(lever_B.norm(), inv_len_), 1.0 / inv_len_);
    } else if (final_motion && transition == Transition::kSlideOff && kind == Kind::kSlide) {
      // §8.4.1 (Figure 17-b): the supporting feature ends: acceleration on its F axis.
      Six acc{};
      bool any = false;
      for (std::size_t i = 0; i < contacts.size(); ++i) {
        const bool kept_contact =
            std::any_of(last.contacts.begin(), last.contacts.end(),
                        [&](const Contact& c) { return key_of(c) == key_of(contacts[i]); });
        const int axis = comp.contact_axis[i];
        if (kept_contact || axis < 0) continue;
        acc[static_cast<std::size_t>(axis)] = config_.slide_off_accel_m_per_s2;
        any = true;
      }
      if (any) guards.push_back(build::guard(Op::kGuardAcceleration, vec_of(acc, 0), build::number(0)));
    }

    // Move: T6 turns about its own origin, in the task frame's axes (remote_workcell
    // interpreter); Slide and Pivot: about T's origin (the contact point).
    if (kind == Kind::kFreeMove || kind == Kind::kContactMove || kind == Kind::kPush)
      X_BT_motion.translation() = m_.nominal_X_BE.translation();
    // The increment from the nominal pose to the kept sample, rounded on the carried axes.
    const Six full = increment(X_BT_motion, m_.nominal_X_BE, b.X_BE);
    Six sent{};
    Six nominal = full;
    bool nonzero = false;
    for (std::size_t i = 0; i < 6; ++i) {
      if (!carried[i]) continue;
      sent[i] = round_to(full[i], i < 3 ? inv_len_ : inv_ang_);
      nominal[i] = sent[i];
      nonzero = nonzero || sent[i] != 0.0;
    }
    if (!nonzero) continue;  // below the resolution of the stream
    cmds.insert(cmds.end(), guards.begin(), guards.end());
    if (timed) cmds.push_back(build::time(std::max(round_to(b.t_s - a.t_s, inv_time_), 1.0 / inv_time_)));
    switch (kind) {
      case Kind::kFreeMove:
      case Kind::kContactMove:
      case Kind::kPush: cmds.push_back(build::move(vec_of(sent, 0), vec_of(sent, 3))); break;
      case Kind::kSlide: cmds.push_back(build::slide(vec_of(sent, 0))); break;
      case Kind::kPivot: cmds.push_back(build::pivot(target_f1, target_f2, dim_m, vec_of(sent, 3))); break;
      case Kind::kNone: break;
    }
    m_.nominal_X_BE = apply_increment(X_BT_motion, m_.nominal_X_BE, nominal);
    // The validator's contact state after the motion (docs/command_language.md §4).
    const bool force_guard = !guards.empty() && guards.front().op == Op::kGuardForce;
    if (kind == Kind::kPivot) {
      m_.contact = lang::ContactState::kDeclared;
      m_.contact_type = target_f1 + "/" + target_f2;
    } else if (kind == Kind::kFreeMove || kind == Kind::kContactMove || kind == Kind::kPush) {
      if (force_guard) {
        m_.contact = lang::ContactState::kEstablished;
        m_.contact_type.clear();
      } else {
        m_.contact = lang::ContactState::kNone;
        m_.contact_type.clear();
      }
    }
    ++motions;
  }
  if (motions == 0) {
    m_ = saved;
    return;
  }
  if (prim) last_primary_ = key_of(*prim);
  out.insert(out.end(), cmds.begin(), cmds.end());
}

TaskFrame CommandGenerator::ensure_frame(std::vector<Command>& out, const TaskFrame& exact,
                                         bool origin_matters) {
  // The frame as it is sent: origin and axes rounded; the remote orthonormalises (App. B.1).
  const Vector3 o(round_to(exact.p_BoTo_B.x(), inv_len_), round_to(exact.p_BoTo_B.y(), inv_len_),
                  round_to(exact.p_BoTo_B.z(), inv_len_));
  std::array<Vector3, 3> axes;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) axes[static_cast<std::size_t>(j)](i) = round_to(exact.R_BT(i, j), inv_axis_);
  }
  Matrix3 R;
  R << axes[0], axes[1], axes[2];
  for (const auto& f : m_.frames) {
    if (!origin_matters && f.name == m_.current_frame && f.axes_sent == R) return f.frame;
  }
  for (const auto& f : m_.frames) {
    if (f.frame.p_BoTo_B == o && f.axes_sent == R) {
      if (m_.current_frame != f.name) {
        out.push_back(build::assign_frame(f.name));
        m_.current_frame = f.name;
      }
      return f.frame;
    }
  }
  Frame f;
  f.name = "tf" + std::to_string(next_frame_label_++);
  const std::string lo = intern_vector(out, o);
  const std::string lx = intern_vector(out, axes[0]);
  const std::string ly = intern_vector(out, axes[1]);
  const std::string lz = intern_vector(out, axes[2]);
  out.push_back(build::create_frame(f.name, lo, lx, ly, lz));
  out.push_back(build::assign_frame(f.name));
  f.frame.p_BoTo_B = o;
  f.frame.R_BT = geometry::orthonormalize(R);
  f.axes_sent = R;
  m_.frames.push_back(f);
  m_.current_frame = f.name;
  return f.frame;
}

void CommandGenerator::ensure_wrist_frame(std::vector<Command>& out) {
  if (m_.current_frame == kWrist) return;
  out.push_back(build::assign_frame(kWrist));
  m_.current_frame = kWrist;
}

void CommandGenerator::ensure_mode(std::vector<Command>& out, const std::array<bool, 6>& force,
                                   const std::array<lang::Scalar, 6>& preload) {
  if (!m_.mode_known || m_.selection != force) {
    out.push_back(build::assign_mode(force));
    m_.selection = force;
    m_.preload = {};  // AssignMode resets the preload (docs/command_language.md §3)
    m_.mode_known = true;
  }
  bool differs = false;
  for (std::size_t i = 0; i < 6; ++i) differs = differs || !same(m_.preload[i], preload[i]);
  if (differs) {
    out.push_back(build::force(build::vector(part(preload, 0)), build::vector(part(preload, 3))));
    m_.preload = preload;
  }
}

void CommandGenerator::ensure_contact(std::vector<Command>& out, const std::string& f1,
                                      const std::string& f2) {
  const std::string type = f1 + "/" + f2;
  if (m_.contact == lang::ContactState::kDeclared && m_.contact_type == type) return;
  out.push_back(build::contact(f1, f2));
  m_.contact = lang::ContactState::kDeclared;
  m_.contact_type = type;
}

void CommandGenerator::ensure_tolerance(std::vector<Command>& out) {
  if (m_.tolerance_stated) return;
  const lang::Tolerances t =
      lang::tolerances_from_uncertainty(config_.eps_p_m, config_.eps_o_rad, config_.guard_factor);
  out.push_back(build::tolerance(t.eps_p_m, t.eps_o_rad, t.max_guard_p_m, t.max_guard_o_rad));
  m_.tolerance_stated = true;
}

std::string CommandGenerator::intern_vector(std::vector<Command>& out, const Vector3& v) {
  for (const auto& [value, name] : m_.vector_labels)
    if (value == v) return name;
  const std::string name = "v" + std::to_string(next_vector_label_++);
  out.push_back(build::label_vector(name, v.x(), v.y(), v.z()));
  m_.vector_labels.emplace_back(v, name);
  return name;
}

lang::Program to_program(const std::vector<GeneratedStream>& streams, std::uint64_t first_id,
                         std::uint64_t first_seq) {
  lang::Program p;
  std::uint64_t seq = first_seq;
  for (std::size_t i = 0; i < streams.size(); ++i) {
    lang::Stream s;
    s.id = first_id + i;
    s.first_seq = seq;
    s.commands = streams[i].commands;
    for (auto& c : s.commands) c.seq = seq++;
    p.streams.push_back(std::move(s));
  }
  return p;
}

}  // namespace teleprog::cmdgen
