#include "operator_station/cmdgen/detail/stream_commands.h"

#include "common/geometry/displacement.h"
#include "operator_station/cmdgen/commands.h"
#include "operator_station/cmdgen/detail/rounding.h"

#include <algorithm>

namespace teleprog::cmdgen::detail {
namespace {

using lang::Command;
using lang::Op;
using Six = std::array<double, 6>;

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

lang::Arg vec_of(const Six& v, int first) { return build::vector(v[first], v[first + 1], v[first + 2]); }

// The set-up the motion's kind needs before its first motion; returns the task frame as the
// remote builds it (free space: the exact frame, unused).
TaskFrame set_up(const StreamPlan& plan, const ComposeContext& ctx, RemoteState& remote,
                 std::vector<Command>& cmds) {
  if (plan.guard != EndGuard::kNone) {
    const GeneratorConfig& c = ctx.config;
    remote.ensure_tolerance(cmds, lang::tolerances_from_uncertainty(c.eps_p_m, c.eps_o_rad, c.guard_factor));
  }
  const std::array<bool, 6>& force = plan.force();
  TaskFrame remote_frame = plan.frame;
  switch (plan.kind) {
    case MotionKind::kFreeMove:
      remote.ensure_wrist_frame(cmds);
      remote.ensure_mode(cmds, {}, {});
      break;
    case MotionKind::kContactMove:
      remote_frame = remote.ensure_frame(cmds, plan.frame);
      remote.ensure_mode(cmds, {}, {});
      break;
    case MotionKind::kSlide:
    case MotionKind::kPivot: {
      const Contact& prim = *plan.primary_contact();
      remote.ensure_contact(cmds, world::to_string(prim.f1.type), world::to_string(prim.f2.type));
      // A translation does not depend on T's origin, but the hybrid controller takes torques
      // about it: a slide with zero-torque (F) rotational axes needs the origin at the contact.
      const bool origin_matters = plan.kind == MotionKind::kPivot || force[3] || force[4] || force[5];
      remote_frame = remote.ensure_frame(cmds, plan.frame, origin_matters);
      remote.ensure_mode(cmds, force, plan.preload);
      break;
    }
    case MotionKind::kPush:
      remote.ensure_contact(cmds, "face", "face");  // §6.4.1: a planar pushing contact
      remote_frame = remote.ensure_frame(cmds, plan.frame, false);
      remote.ensure_mode(cmds, {}, plan.preload);
      break;
    case MotionKind::kNone: break;
  }
  return remote_frame;
}

// A guard vector of `symbol` on three axes of T: components on F axes (force[first + i]) are 0;
// `any` tells whether a component is left.
std::array<lang::Scalar, 3> guard_vector(const Vector3& v_T, double inverse_quantum,
                                         const std::array<bool, 6>& force, std::size_t first,
                                         const char* symbol, bool& any) {
  std::array<lang::Scalar, 3> out{};
  any = false;
  for (std::size_t i = 0; i < 3; ++i) {
    const double c = force[first + i] ? 0.0 : round_to(v_T(static_cast<int>(i)), inverse_quantum);
    out[i] = build::scalar(c, symbol);
    any = any || c != 0.0;
  }
  return out;
}

// §4 approach: the last Move runs in the new contact's task frame (made the remote's frame
// here, before the guard), guarded by the contact force along its normal; the overtravel limit
// is the stated Tolerance. Returns the guard; `X_BT_motion` becomes the approach frame.
Command approach_guard(const StreamPlan& plan, const Sample& last, const ComposeContext& ctx,
                       RemoteState& remote, std::vector<Command>& cmds, Pose& X_BT_motion) {
  const TaskFrame approach =
      remote.ensure_frame(cmds, task_frame(last.contacts, false, ctx.R_BW, std::nullopt, ctx.last_primary));
  X_BT_motion = approach.X_BT();
  const Vector3 n_T = approach.R_BT.transpose() * plan.landing->n_B.normalized();
  return build::guard(Op::kGuardForce,
                      build::vector({build::scalar(round_to(n_T.x(), 1e3), kFContact),
                                     build::scalar(round_to(n_T.y(), 1e3), kFContact),
                                     build::scalar(round_to(n_T.z(), 1e3), kFContact)}),
                      build::number(0));
}

// §8.4.1 (Figure 17-b): the supporting feature ends: acceleration on its F axis.
std::optional<Command> slide_off_guard(const StreamPlan& plan, const Sample& last,
                                       const GeneratorConfig& config) {
  Six acc{};
  bool any = false;
  for (std::size_t i = 0; i < plan.contacts.size(); ++i) {
    const bool kept_contact =
        std::any_of(last.contacts.begin(), last.contacts.end(),
                    [&](const Contact& c) { return key_of(c) == key_of(plan.contacts[i]); });
    const int axis = plan.compliance.contact_axis[i];
    if (kept_contact || axis < 0) continue;
    acc[static_cast<std::size_t>(axis)] = config.slide_off_accel_m_per_s2;
    any = true;
  }
  if (!any) return std::nullopt;
  return build::guard(Op::kGuardAcceleration, vec_of(acc, 0), build::number(0));
}

// The target features and <dim> of a Pivot (§8.4.2).
struct PivotTarget {
  std::string f1, f2;
  double dim_m = 0.0;
};

// One segment a -> b of the motion: the guard (last motion only), Time and the motion command.
class SegmentWriter {
 public:
  SegmentWriter(const StreamPlan& plan, const TaskFrame& remote_frame, const Sample& last,
                const ComposeContext& ctx, RemoteState& remote)
      : plan_(plan), remote_frame_(remote_frame), last_(last), ctx_(ctx), remote_(remote) {}

  /// Returns false when the motion rounds to zero on every carried axis (then only the frame
  /// of an approach may have been emitted).
  bool write(const Sample& a, const Sample& b, bool final_motion, std::vector<Command>& cmds);

 private:
  PivotTarget default_pivot_target(const Sample& a) const;
  std::vector<Command> end_guards(std::vector<Command>& cmds, Pose& X_BT_motion, PivotTarget& target);
  Command motion(const Six& sent, const PivotTarget& target) const;

  const StreamPlan& plan_;
  const TaskFrame& remote_frame_;
  const Sample& last_;
  const ComposeContext& ctx_;
  RemoteState& remote_;
};

PivotTarget SegmentWriter::default_pivot_target(const Sample& a) const {
  PivotTarget t;
  const Contact* prim = plan_.primary_contact();
  if (plan_.kind != MotionKind::kPivot || !prim) return t;
  t.f1 = world::to_string(prim->f1.type);
  t.f2 = world::to_string(prim->f2.type);
  // Informative size when no target contact is reached: the lever arm wrist -> contact.
  const double inv_len = ctx_.quanta.length;
  t.dim_m = std::max(round_to((prim->p_B - a.X_BE.translation()).norm(), inv_len), 1.0 / inv_len);
  return t;
}

std::vector<Command> SegmentWriter::end_guards(std::vector<Command>& cmds, Pose& X_BT_motion,
                                               PivotTarget& target) {
  const std::array<bool, 6>& force = plan_.force();
  bool any = false;
  switch (plan_.guard) {
    case EndGuard::kApproach:
      return {approach_guard(plan_, last_, ctx_, remote_, cmds, X_BT_motion)};
    case EndGuard::kSlideInto: {
      // §8.4.1 (Figure 17-a): stop on the force discontinuity along the sliding direction.
      const Vector3 n_T = remote_frame_.R_BT.transpose() * plan_.landing->n_B.normalized();
      const auto f = guard_vector(n_T * ctx_.config.slide_into_contact_guard, 1e3, force, 0, kFSlide, any);
      if (any) return {build::guard(Op::kGuardForce, build::vector(f), build::number(0))};
      return {};
    }
    case EndGuard::kPivotInto: {
      // §8.4.2 / App. C: the torque about the pivot point jumps by lever x (F_stick n).
      const Vector3 tau_T =
          remote_frame_.R_BT.transpose() * plan_.lever_B.cross(plan_.landing->n_B.normalized());
      const auto tau = guard_vector(tau_T, ctx_.quanta.length, force, 3, kFStick, any);
      target.f1 = world::to_string(plan_.landing->f1.type);
      target.f2 = world::to_string(plan_.landing->f2.type);
      target.dim_m = std::max(round_to(plan_.lever_B.norm(), ctx_.quanta.length), 1.0 / ctx_.quanta.length);
      if (any) return {build::guard(Op::kGuardForce, build::number(0), build::vector(tau))};
      return {};
    }
    case EndGuard::kSlideOff:
      if (auto g = slide_off_guard(plan_, last_, ctx_.config)) return {*g};
      return {};
    case EndGuard::kNone: break;
  }
  return {};
}

Command SegmentWriter::motion(const Six& sent, const PivotTarget& target) const {
  switch (plan_.kind) {
    case MotionKind::kSlide: return build::slide(vec_of(sent, 0));
    case MotionKind::kPivot: return build::pivot(target.f1, target.f2, target.dim_m, vec_of(sent, 3));
    default: return build::move(vec_of(sent, 0), vec_of(sent, 3));
  }
}

bool SegmentWriter::write(const Sample& a, const Sample& b, bool final_motion,
                          std::vector<Command>& cmds) {
  const Pose& nominal = remote_.nominal_X_BE;
  Pose X_BT_motion = plan_.kind == MotionKind::kFreeMove ? nominal : remote_frame_.X_BT();
  PivotTarget target = default_pivot_target(a);
  std::vector<Command> guards;
  if (final_motion) guards = end_guards(cmds, X_BT_motion, target);
  // Move: T6 turns about its own origin, in the task frame's axes (remote_workcell
  // interpreter); Slide and Pivot: about T's origin (the contact point).
  if (turns_about_wrist(plan_.kind)) X_BT_motion.translation() = nominal.translation();
  // The increment from the nominal pose to the kept sample, rounded on the carried axes.
  const std::array<bool, 6> carried = carried_axes(plan_.kind, plan_.force());
  const Six full = increment(X_BT_motion, nominal, b.X_BE);
  Six sent{};
  Six reached = full;
  bool nonzero = false;
  for (std::size_t i = 0; i < 6; ++i) {
    if (!carried[i]) continue;
    sent[i] = round_to(full[i], i < 3 ? ctx_.quanta.length : ctx_.quanta.angle);
    reached[i] = sent[i];
    nonzero = nonzero || sent[i] != 0.0;
  }
  if (!nonzero) return false;  // below the resolution of the stream
  for (auto& g : guards) remote_.emit(cmds, std::move(g));
  if (timed(plan_.kind, ctx_.config.time_in_contact)) {
    const double inv_time = ctx_.quanta.time;
    remote_.emit(cmds, build::time(std::max(round_to(b.t_s - a.t_s, inv_time), 1.0 / inv_time)));
  }
  remote_.emit(cmds, motion(sent, target));
  remote_.nominal_X_BE = apply_increment(X_BT_motion, nominal, reached);
  return true;
}

}  // namespace

bool compose_motion(const StreamPlan& plan, const std::vector<Sample>& samples,
                    const std::vector<std::size_t>& kept, const ComposeContext& ctx,
                    RemoteState& remote, std::vector<lang::Command>& out) {
  // Work on a copy of what the remote knows: a stream whose motions all round to zero emits
  // nothing.
  const RemoteState earlier = remote;
  std::vector<Command> cmds;
  const TaskFrame remote_frame = set_up(plan, ctx, remote, cmds);
  SegmentWriter writer(plan, remote_frame, samples.back(), ctx, remote);
  std::size_t motions = 0;
  for (std::size_t k = 1; k < kept.size(); ++k) {
    if (writer.write(samples[kept[k - 1]], samples[kept[k]], k + 1 == kept.size(), cmds)) ++motions;
  }
  if (motions == 0) {
    remote.roll_back(earlier);
    return false;
  }
  out.insert(out.end(), cmds.begin(), cmds.end());
  return true;
}

}  // namespace teleprog::cmdgen::detail
