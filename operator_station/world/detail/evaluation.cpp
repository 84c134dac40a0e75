#include "operator_station/world/detail/evaluation.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace teleprog::world::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

void evaluate_pairs(const WorldModel& m, WorldData& d, const std::vector<Pose>& X_WF,
                    std::vector<PairState>& out, bool all, bool far_as_bound) {
  const DistanceEngine& engine = m.engine();
  const WorldParams& params = m.params();
  for (const std::size_t i : d.broad_phase.active()) {
    if (!all && !d.scratch.near[i]) continue;
    MonitoredPair& u = d.pairs[i];
    const Pose XA = piece_pose(d, u.moving_body, X_WF);
    const Pose XB = piece_pose(d, u.env_body, X_WF);
    const Polyhedron& A = engine.shape(u.moving_shape);
    const Polyhedron& B = engine.shape(u.env_shape);
    PairState& st = out[i];
    const double reach = reach_m(params, u, d.scratch.bounds[i]);
    if (all) {
      const double lb = (XA * A.sphere_center_O() - XB * B.sphere_center_O()).norm() -
                        A.sphere_radius_m() - B.sphere_radius_m();
      if (lb > reach) {
        st.exact = false;
        st.lb = lb;
        st.overlapping = false;
        continue;
      }
    }
    const PairDistance pd = engine.distance(u.moving_shape, XA, u.env_shape, XB, &u.warm,
                                            far_as_bound ? reach : kInf);
    ++d.queries;
    if (d.recorder != nullptr) d.recorder->record(u.moving_shape, XA, u.env_shape, XB);
    if (pd.bound_only) {  // as if culled, with FCL's certified bound
      st.exact = false;
      st.lb = pd.lower_bound_m;
      st.overlapping = false;
      continue;
    }
    st.exact = true;
    st.d = pd.distance_m;
    st.lb = pd.lower_bound_m;
    st.overlapping = pd.overlapping;
    st.pA = pd.p_A_W;
    st.pB = pd.p_B_W;
  }
}

namespace {

// The contact of wanted pair i at contact in st (§5.5): the features of both B-reps found by
// support (convex) or location (concave) along the nearest points' direction.
Contact pair_contact(const WorldModel& m, WorldData& d, std::size_t i, const std::vector<Pose>& X_WF,
                     const PairState& st) {
  const MonitoredPair& u = d.pairs[i];
  const ContactTolerances& tol = m.params().contact;
  const Polyhedron& M = m.body(u.moving_body).shape;
  const Polyhedron& O = m.body(u.env_body).shape;
  const Pose X_WM = piece_pose(d, u.moving_body, X_WF);
  const Pose X_WO = piece_pose(d, u.env_body, X_WF);
  const Vector3 toward_M = (st.pA - st.pB) / st.d;
  // The contact's misalignment is make_contact's (between the two features); the features' own
  // tilts are not asked for (each costs an acos).
  int* starts = &d.scratch.feature_start[2 * i];
  Feature f1 = M.is_convex() ? support_feature(M, X_WM, -toward_M, tol, nullptr, &starts[0])
                             : located_feature(M, X_WM, st.pA, -toward_M, tol, nullptr);
  Feature f2 = O.is_convex() ? support_feature(O, X_WO, toward_M, tol, nullptr, &starts[1])
                             : located_feature(O, X_WO, st.pB, toward_M, tol, nullptr);
  f1.object = u.moving_body;
  f2.object = u.env_body;
  return make_contact(M, X_WM, f1, O, X_WO, f2, toward_M, st.d, st.pA, tol);
}

}  // namespace

void collect_contacts(const WorldModel& m, WorldData& d, const std::vector<Pose>& X_WF,
                      const std::vector<PairState>& state) {
  std::vector<Contact>& contacts = d.result.contacts;
  contacts.clear();
  const WorldParams& params = m.params();
  const double limit = params.epsilon_m + params.contact_tolerance_m;
  const std::vector<std::size_t>& active = d.broad_phase.active();
  std::size_t begin = 0;
  for (std::size_t k = 0; k < active.size(); ++k) {
    const std::size_t i = active[k];
    const MonitoredPair& u = d.pairs[i];
    const PairState& st = state[i];
    if (u.wanted && st.exact && !st.overlapping && st.d <= limit && st.d > 0) {
      contacts.push_back(pair_contact(m, d, i, X_WF, st));
    }
    const bool last_of_pair = k + 1 == active.size() || d.pairs[active[k + 1]].moving_body != u.moving_body ||
                              d.pairs[active[k + 1]].env_body != u.env_body;
    if (!last_of_pair) continue;
    if (contacts.size() - begin > 1) {
      std::vector<Contact>& merged = d.scratch.contacts;
      merged.assign(contacts.begin() + static_cast<long>(begin), contacts.end());
      merge_concave_contacts(m.body(u.moving_body).shape, piece_pose(d, u.moving_body, X_WF),
                             m.body(u.env_body).shape, piece_pose(d, u.env_body, X_WF), params.contact,
                             merged);
      contacts.resize(begin);
      contacts.insert(contacts.end(), merged.begin(), merged.end());
    }
    begin = contacts.size();
  }
}

void reset_result(StepResult& r) {
  r.status = StepStatus::ok;
  r.blocking_1.clear();
  r.blocking_2.clear();
  r.realigned = false;
  r.penetration = false;
}

const StepResult& finish(const WorldModel& m, WorldData& d, double fraction) {
  StepResult& r = d.result;
  r.fraction = fraction;
  r.X_WE = d.X_WF[kEndEffector];
  r.constraints.clear();
  for (const auto& c : r.contacts) r.constraints.push_back(make_constraint(c, r.X_WE.translation()));
  r.min_distance_m = kInf;
  bool penetration = r.penetration;
  for (const std::size_t i : d.broad_phase.active()) {  // parked pairs are not exact
    const PairState& st = d.state_now[i];
    if (!st.exact) continue;
    // Over the pairs within the step's reach: a refused step ends before its far pairs are
    // parked, and whether one of those is exact depends on FCL's certificate (exact_below_m).
    if (d.scratch.near[i] || st.overlapping) r.min_distance_m = std::min(r.min_distance_m, st.overlapping ? 0.0 : st.d);
    if (st.overlapping || st.d < d.scratch.thresholds[i] - m.params().penetration_tolerance_m) penetration = true;
  }
  r.penetration = penetration;
  r.distance_queries = d.queries;
  return r;
}

namespace {

// Contacts and finish(0) at the frames' poses X0 (every active pair evaluated, at its envelope).
const StepResult& finish_evaluation(const WorldModel& m, WorldData& d) {
  StepScratch& s = d.scratch;
  evaluate_pairs(m, d, s.X0, d.state_now, true);
  d.state_now_valid = true;
  for (const std::size_t i : d.broad_phase.active()) {
    s.thresholds[i] = envelope_m(m.params(), d.pairs[i]);
    s.near[i] = d.state_now[i].exact;
  }
  reset_result(d.result);
  collect_contacts(m, d, s.X0, d.state_now);
  return finish(m, d, 0.0);
}

}  // namespace

const StepResult& evaluate(const WorldModel& m, WorldData& d) {
  if (d.pairs_dirty) rebuild_pairs(m, d);
  begin_call(d);
  StepScratch& s = d.scratch;
  s.X0 = d.X_WF;
  std::fill(s.bounds.begin(), s.bounds.end(), 0.0);
  d.broad_phase.activate_all();
  return finish_evaluation(m, d);
}

const StepResult& relocate(const WorldModel& m, WorldData& d, const Pose& X_WE, const std::vector<Pose>& X_WF) {
  const std::size_t nf = d.X_WF.size();
  if (d.pairs_dirty || !d.state_now_valid) {
    d.X_WF[0] = X_WE;
    for (std::size_t k = 1; k < nf; ++k) d.X_WF[k] = X_WF[k - 1];
    return evaluate(m, d);
  }
  begin_call(d);
  StepScratch& s = d.scratch;
  s.motions.resize(nf);
  s.X0.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    s.X0[k] = k == 0 ? X_WE : X_WF[k - 1];
    s.motions[k] = chord_bound(d.X_WF[k].inverse() * s.X0[k]);
  }
  // The displacement counts as travel: parked pairs it could bring within reach become active
  // (evaluated below at the new poses), the others keep bounds that stay certified.
  BroadPhase& bp = d.broad_phase;
  bp.compute_piece_bounds(s.motions);
  bp.wake([&](std::size_t i, double lb) {
    d.state_now[i].exact = false;
    d.state_now[i].lb = lb;
  });
  bp.add_travel(1.0);
  d.X_WF = s.X0;
  for (const std::size_t i : bp.active()) s.bounds[i] = 0.0;
  return finish_evaluation(m, d);
}

}  // namespace teleprog::world::detail
