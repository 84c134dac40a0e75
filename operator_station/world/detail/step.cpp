// One world step (seed §5.4-§5.7): the commanded motion of every frame as a screw, the broad
// phase for it, the start state, the search for the contact coefficient t over the near pairs
// (bisection.h, with time_of_contact.h's predictions), then t applied, the far pairs parked, the
// contacts, and the §5.5 realignment of the held object.
#include "operator_station/world/detail/step.h"

#include "operator_station/world/detail/bisection.h"
#include "operator_station/world/detail/evaluation.h"
#include "operator_station/world/detail/time_of_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleprog::world::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Start and commanded poses of every frame and the chord bounds of their motions; false when a
// commanded pose is not finite (nothing has moved).
bool set_up_motion(WorldData& d, const Pose& X_WE_cmd, const std::vector<Pose>& X_WF_cmd) {
  const std::size_t nf = d.X_WF.size();
  StepScratch& s = d.scratch;
  s.X0.resize(nf);
  s.X1.resize(nf);
  s.Xs.resize(nf);
  s.twists.resize(nf);
  s.motions.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    s.X0[k] = d.X_WF[k];
    s.X1[k] = k == 0 ? X_WE_cmd : (k - 1 < X_WF_cmd.size() ? X_WF_cmd[k - 1] : s.X0[k]);
    // One pass over the rotation finds both drift and non-finite entries: a NaN or an infinity
    // (or entries so large that R^T R overflows) makes the error's sum NaN or infinite.
    const geometry::Matrix3 E = s.X1[k].linear().transpose() * s.X1[k].linear() - geometry::Matrix3::Identity();
    if (!std::isfinite(E.sum()) || !s.X1[k].translation().allFinite()) return false;
    // Re-orthonormalise only a rotation that drifted (the SVD costs ~1 us per frame).
    if (E.lpNorm<Eigen::Infinity>() > 1e-12) s.X1[k].linear() = geometry::orthonormalize(s.X1[k].linear());
    // The motion bounds need no log; the twists (screw interpolation) are taken only for the
    // frames that near pairs ride on, and for the others only when the step stops short.
    s.motions[k] = chord_bound(s.X0[k].inverse() * s.X1[k]);
  }
  return true;
}

// The broad phase for this step's motion: the parked pairs it could bring within reach woken
// (all pairs active when the state is not valid), and every active pair's motion bound: how far
// its distance can shrink over the step (its moving piece's bound, plus the other piece's when
// that moves too; once per moving piece, not once per pair).
void start_broad_phase(WorldData& d) {
  BroadPhase& bp = d.broad_phase;
  bp.compute_piece_bounds(d.scratch.motions);
  if (!d.state_now_valid) {
    bp.activate_all();
  } else {
    bp.wake([&](std::size_t i, double lb) {
      d.state_now[i].exact = false;
      d.state_now[i].lb = lb;
    });
  }
  for (const std::size_t i : bp.active()) d.scratch.bounds[i] = bp.pair_bound(i);
}

// The start state: the previous step's end state (warm start), with only the pairs evaluated
// whose certified lower bound no longer rules out contact within this step's motion; then each
// active pair's near flag (within reach), threshold and bracket start. Returns whether a pair
// overlaps at the start.
bool start_state(const WorldModel& m, WorldData& d) {
  const WorldParams& params = m.params();
  StepScratch& s = d.scratch;
  const std::vector<std::size_t>& active = d.broad_phase.active();
  if (!d.state_now_valid) {
    evaluate_pairs(m, d, s.X0, d.state_now, true, true);
  } else {
    bool missing = false;
    for (const std::size_t i : active) {
      PairState& st = d.state_now[i];
      const MonitoredPair& u = d.pairs[i];
      s.near[i] = !st.exact && st.lb <= reach_m(params, u, s.bounds[i]);
      if (s.near[i]) {
        // The decayed bound no longer rules the pair out: refresh it from the bounding spheres
        // before paying for a narrow-phase query.
        const Polyhedron& A = m.engine().shape(u.moving_shape);
        const Polyhedron& B = m.engine().shape(u.env_shape);
        st.lb = std::max(st.lb, (piece_pose(d, u.moving_body, s.X0) * A.sphere_center_O() -
                                 piece_pose(d, u.env_body, s.X0) * B.sphere_center_O())
                                        .norm() -
                                    A.sphere_radius_m() - B.sphere_radius_m());
        s.near[i] = st.lb <= reach_m(params, u, s.bounds[i]);
      }
      missing = missing || s.near[i];
    }
    if (missing) evaluate_pairs(m, d, s.X0, d.state_now, false, true);
  }
  bool penetration_at_start = false;
  for (const std::size_t i : active) {
    const PairState& st = d.state_now[i];
    const double eps = envelope_m(params, d.pairs[i]);
    s.near[i] = st.exact && !st.overlapping && st.d <= reach_m(params, d.pairs[i], s.bounds[i]);
    s.thresholds[i] = st.exact ? std::min(eps, st.d) : eps;
    s.s_lo[i] = st;
    if (st.exact && st.overlapping) penetration_at_start = true;
  }
  return penetration_at_start;
}

// The frames that near pairs ride on, with the logs of their motions: only those are placed at
// intermediate s (evaluate_pairs looks at near pairs only).
void plan_screws(WorldData& d) {
  StepScratch& s = d.scratch;
  const std::size_t nf = d.X_WF.size();
  s.frame_needed.assign(nf, 0);
  for (const std::size_t i : d.broad_phase.active()) {
    if (!s.near[i]) continue;
    for (const int body : {d.pairs[i].moving_body, d.pairs[i].env_body}) {
      const FrameId f = d.placement[static_cast<std::size_t>(body)].frame;
      if (f != kEnvironment) s.frame_needed[static_cast<std::size_t>(f)] = 1;
    }
  }
  for (std::size_t k = 0; k < nf; ++k) {
    if (s.frame_needed[k]) s.twists[k] = log_se3(s.motions[k].X_F0F1);
  }
}

// No near pair of `state` below its threshold by more than the penetration tolerance; else
// *worst is the deepest.
bool feasible(const WorldModel& m, const WorldData& d, const std::vector<PairState>& state, int* worst) {
  const double tol_pen = m.params().penetration_tolerance_m;
  bool ok = true;
  double worst_gap = kInf;
  for (const std::size_t i : d.broad_phase.active()) {
    if (!d.scratch.near[i]) continue;
    const double gap = state[i].overlapping ? -kInf : state[i].d - d.scratch.thresholds[i];
    if (gap < -tol_pen) {
      ok = false;
      if (gap < worst_gap) worst_gap = gap, *worst = static_cast<int>(i);
    }
  }
  return ok;
}

// The step's near pairs as the problem of search_contact_fraction (bisection.h).
class StepSearch {
 public:
  StepSearch(const WorldModel& m, WorldData& d) : m_(m), d_(d), s_(d.scratch) {}

  double propose(double s_lo, double s_hi, bool hi_known, int* limiting) const {
    const double tol_pen = m_.params().penetration_tolerance_m;
    double prop = s_hi;
    for (const std::size_t i : d_.broad_phase.active()) {
      if (!s_.near[i]) continue;
      const TimeOfContact r = time_of_contact_of(i, s_.s_lo[i], s_lo, s_lo, s_hi);
      if (r.valid && r.s < prop) prop = r.s, *limiting = static_cast<int>(i);
      const PairState& hi = s_.s_hi[i];
      if (hi_known && hi.exact && !hi.overlapping && hi.d - s_.thresholds[i] < -tol_pen) {
        // §5.7: the nearest point jumped; re-check from s_lo with the new nearest point.
        const TimeOfContact r2 = time_of_contact_of(i, hi, s_hi, s_lo, s_hi);
        if (r2.valid && r2.s < prop) prop = r2.s, *limiting = static_cast<int>(i);
      }
    }
    return prop;
  }
  bool try_at(double s, int* worst) {
    for (std::size_t k = 0; k < s_.X0.size(); ++k) {
      // s = 1 is the commanded pose itself (the pose the frame gets when the step completes).
      if (s_.frame_needed[k]) {
        s_.Xs[k] = s == 0 ? s_.X0[k] : s == 1 ? s_.X1[k] : Pose(s_.X0[k] * exp_se3(s_.twists[k], s));
      }
    }
    evaluate_pairs(m_, d_, s_.Xs, s_.s_try, false);
    return feasible(m_, d_, s_.s_try, worst);
  }
  void keep_lo() { keep(s_.s_lo); }
  void keep_hi() { keep(s_.s_hi); }
  bool at_contact(int i) const {
    const auto k = static_cast<std::size_t>(i);
    return s_.s_lo[k].d - s_.thresholds[k] <= m_.params().contact_tolerance_m;
  }
  int closest() const {
    double best = kInf;
    int closest = -1;
    for (const std::size_t i : d_.broad_phase.active()) {
      if (s_.near[i] && s_.s_lo[i].exact && s_.s_lo[i].d - s_.thresholds[i] < best) {
        best = s_.s_lo[i].d - s_.thresholds[i];
        closest = static_cast<int>(i);
      }
    }
    return closest;
  }

 private:
  // Pair i's time of contact in [a, b] from its state st evaluated at s_ref, on its frames'
  // screws (the environment's piece stays put).
  TimeOfContact time_of_contact_of(std::size_t i, const PairState& st, double s_ref, double a, double b) const {
    if (!st.exact || st.overlapping) return {b, false};
    const auto path = [&](int body) {
      const auto f = static_cast<std::size_t>(d_.placement[static_cast<std::size_t>(body)].frame);
      return ScrewPath{&s_.X0[f], &s_.X1[f], &s_.twists[f]};
    };
    const MonitoredPair& u = d_.pairs[i];
    const ScrewPath A = path(u.moving_body);
    const bool b_moves = d_.placement[static_cast<std::size_t>(u.env_body)].frame != kEnvironment;
    const ScrewPath B = b_moves ? path(u.env_body) : ScrewPath{};
    const WorldParams& p = m_.params();
    return time_of_contact(A, b_moves ? &B : nullptr, {st.pA, st.pB, st.d}, s_ref, s_.thresholds[i], a, b,
                           {p.penetration_tolerance_m, p.contact_tolerance_m});
  }
  void keep(std::vector<PairState>& end) {
    for (const std::size_t i : d_.broad_phase.active()) {
      if (s_.near[i]) end[i] = s_.s_try[i];
    }
  }

  const WorldModel& m_;
  WorldData& d_;
  StepScratch& s_;
};

// Nothing moves: the step is refused because of unwanted pair i (§5.6).
const StepResult& refuse(const WorldModel& m, WorldData& d, int i) {
  const MonitoredPair& u = d.pairs[static_cast<std::size_t>(i)];
  d.result.status = StepStatus::refused_unwanted_collision;
  d.result.blocking_1 = m.body(u.moving_body).name;
  d.result.blocking_2 = m.body(u.env_body).name;
  collect_contacts(m, d, d.scratch.X0, d.state_now);
  return finish(m, d, 0.0);
}

// Every frame moved to fraction t of its motion; the broad phase's travel; the near pairs'
// states at t kept, the far ones (not evaluated) parked with a certified lower bound.
void apply_fraction(WorldData& d, double t) {
  StepScratch& s = d.scratch;
  for (std::size_t k = 0; k < d.X_WF.size(); ++k) {
    if (t >= 1.0) {
      d.X_WF[k] = s.X1[k];
      continue;
    }
    if (!s.frame_needed[k]) s.twists[k] = log_se3(s.motions[k].X_F0F1);
    d.X_WF[k] = s.X0[k] * exp_se3(s.twists[k], t);
  }
  d.broad_phase.add_travel(t);
  d.broad_phase.retain_active([&](std::size_t i, double* lb) {
    if (s.near[i]) {
      d.state_now[i] = s.s_lo[i];
      return true;
    }
    PairState& st = d.state_now[i];
    st.lb = (st.exact ? st.d : st.lb) - s.bounds[i] * t;
    st.exact = false;
    *lb = st.lb;
    return false;
  });
  d.state_now_valid = true;
}

// §5.5: turns E so that the held object's upgraded contacts lose their misalignment, when the
// realigned pose is feasible.
void realign_held(const WorldModel& m, WorldData& d) {
  const BodyPlacement& held = d.placement[static_cast<std::size_t>(d.held_body)];
  const auto f = static_cast<std::size_t>(held.frame);
  const Polyhedron& shape = m.body(d.held_body).shape;
  Pose X_WE_new = d.X_WF[f];
  bool any = false;
  for (const Contact& c : d.result.contacts) {
    if (c.f1.object != d.held_body || c.misalignment_rad <= 1e-12) continue;
    const Pose correction_prev = X_WE_new * d.X_WF[f].inverse();
    Contact moved = c;
    moved.pivot_W = correction_prev * c.pivot_W;
    const Pose X_WM = X_WE_new * held.X_FB;
    const Pose corr = realignment(shape, X_WM, m.body(c.f2.object).shape, piece_pose(d, c.f2.object, d.X_WF), moved);
    X_WE_new = corr * X_WE_new;
    any = true;
  }
  if (!any) return;
  StepScratch& s = d.scratch;
  s.Xs = d.X_WF;
  s.Xs[f] = X_WE_new;
  evaluate_pairs(m, d, s.Xs, s.s_try, false);
  int worst = -1;
  if (!feasible(m, d, s.s_try, &worst)) return;
  d.X_WF[f] = X_WE_new;
  for (const std::size_t i : d.broad_phase.active()) {
    if (s.near[i]) d.state_now[i] = s.s_try[i];
  }
  collect_contacts(m, d, s.Xs, d.state_now);
  d.result.realigned = true;
}

}  // namespace

const StepResult& step(const WorldModel& m, WorldData& d, const Pose& X_WE_cmd, const std::vector<Pose>& X_WF_cmd) {
  if (d.pairs_dirty) rebuild_pairs(m, d);
  begin_call(d);
  reset_result(d.result);
  if (X_WF_cmd.size() >= d.X_WF.size() || !set_up_motion(d, X_WE_cmd, X_WF_cmd)) {
    evaluate(m, d);  // nothing has moved
    d.result.status = StepStatus::invalid_command;
    return d.result;
  }
  start_broad_phase(d);
  const bool penetration_at_start = start_state(m, d);
  plan_screws(d);
  StepSearch search(m, d);
  const ContactFraction t = search_contact_fraction(search, m.params().max_iterations);
  // Unwanted collisions refuse the whole motion (§5.6).
  if (t.s < 1.0 && t.blocking >= 0 && !d.pairs[static_cast<std::size_t>(t.blocking)].wanted) {
    return refuse(m, d, t.blocking);
  }
  apply_fraction(d, t.s);
  StepScratch& s = d.scratch;
  if (t.s < 1.0) {
    d.result.status = StepStatus::stopped_at_contact;
    if (t.blocking >= 0) {
      const MonitoredPair& u = d.pairs[static_cast<std::size_t>(t.blocking)];
      d.result.blocking_1 = m.body(u.moving_body).name;
      d.result.blocking_2 = m.body(u.env_body).name;
    }
    s.Xs = d.X_WF;
  }
  collect_contacts(m, d, t.s >= 1.0 ? s.X1 : s.Xs, d.state_now);  // the frames' poses now
  if (d.realign && d.held_body >= 0) realign_held(m, d);
  if (penetration_at_start) d.result.penetration = true;
  return finish(m, d, t.s);
}

}  // namespace teleprog::world::detail
