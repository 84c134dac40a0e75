#include "operator_station/world/world.h"

#include "operator_station/world/motion.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

namespace teleprog::world {

const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::ok: return "ok";
    case StepStatus::stopped_at_contact: return "stopped_at_contact";
    case StepStatus::refused_unwanted_collision: return "refused_unwanted_collision";
    case StepStatus::invalid_command: return "invalid_command";
    case StepStatus::refused_kinematics: return "refused_kinematics";
  }
  return "?";
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMinHeapCompaction = 64;  // entries before a waiting heap is first cleaned
}

World::World(Scene scene, const WorldParams& params, const Pose& X_WE)
    : scene_(std::move(scene)), params_(params), engine_(params.distance) {
  if (!geometry::is_finite(X_WE)) throw std::invalid_argument("World: X_WE is not finite");
  frames_.push_back({"E", X_WE});
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const Object& o = scene_.objects[i];
    if (!geometry::is_finite(o.X_WO)) {
      throw std::invalid_argument("World: pose of '" + o.name + "' is not finite");
    }
    Body b;
    b.name = o.name;
    b.frame = -1;
    b.X_FB = o.X_WO;
    b.shape = o.shape;
    for (const auto& piece : o.pieces) b.pieces.push_back(engine_.add_shape(piece));
    b.scene_object = static_cast<int>(i);
    bodies_.push_back(std::move(b));
  }
  if (!scene_.wanted.empty() || !scene_.unwanted.empty()) {
    wanted_names_ = scene_.wanted;
    unwanted_names_ = scene_.unwanted;
    explicit_monitoring_ = true;
  }
}

World::FrameId World::add_frame(const std::string& name, const Pose& X_WF) {
  if (!geometry::is_finite(X_WF)) throw std::invalid_argument("frame '" + name + "': pose not finite");
  frames_.push_back({name, X_WF});
  units_dirty_ = true;
  return static_cast<FrameId>(frames_.size()) - 1;
}

void World::set_frame_pose(FrameId f, const Pose& X_WF) {
  if (!geometry::is_finite(X_WF)) throw std::invalid_argument("set_frame_pose: pose not finite");
  frames_.at(f).X_WF = X_WF;
  state_now_valid_ = false;
}

void World::add_moving_body(const std::string& name, FrameId f, const Pose& X_FB,
                            const std::vector<Polyhedron>& pieces) {
  if (find_body(name) >= 0) throw std::invalid_argument("duplicate body name '" + name + "'");
  if (f < 0 || f >= static_cast<FrameId>(frames_.size())) {
    throw std::invalid_argument("body '" + name + "': unknown frame " + std::to_string(f));
  }
  if (pieces.empty()) throw std::invalid_argument("body '" + name + "' has no pieces");
  Body b;
  b.name = name;
  b.frame = f;
  b.X_FB = X_FB;
  b.shape = pieces.front();
  for (const auto& p : pieces) {
    if (!p.is_convex()) throw std::invalid_argument("body '" + name + "': a piece is not convex");
    b.pieces.push_back(engine_.add_shape(p));
  }
  bodies_.push_back(std::move(b));
  units_dirty_ = true;
}

int World::find_body(const std::string& name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void World::grasp(const std::string& name) {
  const int b = find_body(name);
  if (b < 0 || bodies_[b].scene_object < 0) {
    throw std::invalid_argument("grasp: unknown scene object '" + name + "'");
  }
  const Object& o = scene_.objects[bodies_[b].scene_object];
  if (o.fixed) throw std::invalid_argument("grasp: '" + name + "' is fixed");
  release();
  bodies_[b].X_FB = X_WE().inverse() * bodies_[b].X_FB;
  bodies_[b].frame = kEndEffector;
  held_body_ = b;
  held_name_ = name;
  units_dirty_ = true;
}

void World::release() {
  if (held_body_ < 0) return;
  Body& b = bodies_[held_body_];
  b.X_FB = X_WE() * b.X_FB;
  b.frame = -1;
  scene_.objects[b.scene_object].X_WO = b.X_FB;
  held_body_ = -1;
  held_name_.clear();
  units_dirty_ = true;
}

void World::set_monitoring(const std::vector<NamePair>& wanted, const std::vector<NamePair>& unwanted) {
  for (const auto* list : {&wanted, &unwanted}) {
    for (const auto& p : *list) {
      for (const auto* n : {&p.first, &p.second}) {
        if (find_body(*n) < 0) {
          throw std::invalid_argument(std::string("unknown object '") + *n + "' in the " +
                                      (list == &wanted ? "wanted" : "unwanted") +
                                      " collision list");
        }
      }
    }
  }
  wanted_names_ = wanted;
  unwanted_names_ = unwanted;
  explicit_monitoring_ = true;
  units_dirty_ = true;
}

void World::use_default_monitoring() {
  explicit_monitoring_ = false;
  units_dirty_ = true;
}

void World::rebuild_units() {
  units_.clear();
  auto add_pair = [&](int a, int b, bool wanted) {
    const bool am = bodies_[a].frame >= 0, bm = bodies_[b].frame >= 0;
    if (!am && !bm) return;  // two environment bodies: nothing moves them
    if (am && bm && (wanted || bodies_[a].frame == bodies_[b].frame)) return;  // see set_monitoring
    if (!am) std::swap(a, b);
    for (const auto& u : units_) {
      if ((u.moving_body == a && u.env_body == b) || (u.moving_body == b && u.env_body == a)) return;
    }
    for (int pa : bodies_[a].pieces) {
      for (int pb : bodies_[b].pieces) {
        Unit u;
        u.moving_body = a;
        u.env_body = b;
        u.moving_shape = pa;
        u.env_shape = pb;
        u.wanted = wanted;
        units_.push_back(u);
      }
    }
  };
  if (explicit_monitoring_) {
    // Unwanted first so that a pair listed in both is treated as unwanted (the safe choice).
    for (const auto& p : unwanted_names_) {
      const int a = find_body(p.first), b = find_body(p.second);
      if (a < 0 || b < 0) {
        throw std::invalid_argument("unknown object '" + (a < 0 ? p.first : p.second) +
                                    "' in the unwanted collision list");
      }
      add_pair(a, b, false);
    }
    for (const auto& p : wanted_names_) {
      const int a = find_body(p.first), b = find_body(p.second);
      if (a < 0 || b < 0) {
        throw std::invalid_argument("unknown object '" + (a < 0 ? p.first : p.second) +
                                    "' in the wanted collision list");
      }
      add_pair(a, b, true);
    }
  } else {
    for (std::size_t m = 0; m < bodies_.size(); ++m) {
      if (bodies_[m].frame < 0) continue;
      for (std::size_t e = 0; e < bodies_.size(); ++e) {
        if (bodies_[e].frame >= 0) continue;
        add_pair(static_cast<int>(m), static_cast<int>(e), static_cast<int>(m) == held_body_);
      }
    }
  }
  const std::size_t n = units_.size();
  state_now_.assign(n, {});
  s_lo_.assign(n, {});
  s_try_.assign(n, {});
  s_hi_.assign(n, {});
  thresholds_.assign(n, 0);
  bounds_.assign(n, 0);
  near_.assign(n, 0);
  parked_.assign(n, 0);
  park_lb_.assign(n, 0);
  park_travel_a_.assign(n, 0);
  park_travel_b_.assign(n, 0);
  park_count_.assign(n, 0);
  feature_start_.assign(2 * n, 0);
  piece_travel_.assign(engine_.shape_count(), 0.0);
  piece_bounds_.assign(engine_.shape_count(), 0.0);
  parked_heaps_.assign(engine_.shape_count(), {});
  heap_min_.assign(engine_.shape_count(), kInf);
  heap_compact_at_.assign(engine_.shape_count(), kMinHeapCompaction);
  moving_pieces_.clear();
  for (const Body& b : bodies_) {
    if (b.frame < 0) continue;
    for (int h : b.pieces) {
      const Polyhedron& P = engine_.shape(h);
      moving_pieces_.push_back({b.X_FB * P.sphere_center_O(), P.sphere_radius_m(), h, b.frame});
    }
  }
  activate_all();
  state_now_valid_ = false;
  units_dirty_ = false;
}

double World::envelope_m(const Unit& u) const {
  return u.wanted ? params_.epsilon_m : params_.unwanted_epsilon_m;
}

double World::reach_m(std::size_t i) const {
  return envelope_m(units_[i]) + bounds_[i] + (params_.contact_tolerance_m + 1e-9);
}

void World::compute_piece_bounds() {
  for (const MovingPiece& m : moving_pieces_) {
    piece_bounds_[static_cast<std::size_t>(m.handle)] =
        motion_bound(motions_[static_cast<std::size_t>(m.frame)], m.c_F, m.radius_m);
  }
}

void World::add_travel(double fraction) {
  for (const MovingPiece& m : moving_pieces_) {
    const auto h = static_cast<std::size_t>(m.handle);
    piece_travel_[h] += piece_bounds_[h] * fraction;
  }
}

void World::activate_all() {
  active_.resize(units_.size());
  for (std::size_t i = 0; i < units_.size(); ++i) active_[i] = i;
  std::fill(parked_.begin(), parked_.end(), 0);
  for (auto& h : parked_heaps_) h.clear();
  std::fill(heap_min_.begin(), heap_min_.end(), kInf);
}

// Precondition: the unit's state is not exact and st.lb is a certified lower bound at the
// current configuration, whose piece travel is piece_travel_.
void World::park(int i) {
  const auto k = static_cast<std::size_t>(i);
  const Unit& u = units_[k];
  const double eps = envelope_m(u);
  const auto a = static_cast<std::size_t>(u.moving_shape), b = static_cast<std::size_t>(u.env_shape);
  const bool both_move = bodies_[static_cast<std::size_t>(u.env_body)].frame >= 0;
  parked_[k] = 1;
  ++park_count_[k];
  park_lb_[k] = state_now_[k].lb;
  park_travel_a_[k] = piece_travel_[a];
  park_travel_b_[k] = piece_travel_[b];
  // Active again once lb - (travel since parking) <= eps + this step's bounds + margin: before
  // that, the travel plus this step's bound of one piece reaches its share of the slack.
  const double slack = park_lb_[k] - eps - (params_.contact_tolerance_m + 1e-9);
  const double share = both_move ? 0.5 * slack : slack;
  auto push = [&](std::size_t piece) {
    auto& heap = parked_heaps_[piece];
    heap.push_back({piece_travel_[piece] + share, i, park_count_[k]});
    std::push_heap(heap.begin(), heap.end(), std::greater<Parked>());
    if (heap.size() >= heap_compact_at_[piece]) {  // amortised O(1): the limit doubles with live entries
      heap.erase(std::remove_if(heap.begin(), heap.end(),
                                [&](const Parked& p) {
                                  const auto unit = static_cast<std::size_t>(p.unit);
                                  return !parked_[unit] || park_count_[unit] != p.parking;
                                }),
                 heap.end());
      std::make_heap(heap.begin(), heap.end(), std::greater<Parked>());
      heap_compact_at_[piece] = std::max(kMinHeapCompaction, 2 * heap.size());
    }
    heap_min_[piece] = heap.empty() ? kInf : heap.front().key;
  };
  push(a);
  if (both_move) push(b);
}

std::size_t World::parked_entries() const {
  std::size_t n = 0;
  for (const auto& h : parked_heaps_) n += h.size();
  return n;
}

// Moves the parked units that this step's motion could bring within reach back to active_, with
// their lower bound decayed by the travel since parking. Needs piece_bounds_ of this step.
void World::wake_parked() {
  bool woke = false;
  for (const MovingPiece& m : moving_pieces_) {
    const auto h = static_cast<std::size_t>(m.handle);
    const double reach = piece_travel_[h] + piece_bounds_[h];
    if (heap_min_[h] > reach) continue;  // the usual case: the heap itself is not touched
    auto& heap = parked_heaps_[h];
    while (!heap.empty() && heap.front().key <= reach) {
      const Parked top = heap.front();
      std::pop_heap(heap.begin(), heap.end(), std::greater<Parked>());
      heap.pop_back();
      const auto k = static_cast<std::size_t>(top.unit);
      if (!parked_[k] || park_count_[k] != top.parking) continue;  // stale entry
      const Unit& u = units_[k];
      parked_[k] = 0;
      state_now_[k].exact = false;
      state_now_[k].lb = park_lb_[k] -
                         (piece_travel_[static_cast<std::size_t>(u.moving_shape)] - park_travel_a_[k]) -
                         (piece_travel_[static_cast<std::size_t>(u.env_shape)] - park_travel_b_[k]);
      active_.push_back(k);
      woke = true;
    }
    heap_min_[h] = heap.empty() ? kInf : heap.front().key;
  }
  if (woke) std::sort(active_.begin(), active_.end());
}

Pose World::piece_pose(int body, const std::vector<Pose>& X_WF) const {
  const Body& b = bodies_[body];
  return b.frame >= 0 ? Pose(X_WF[b.frame] * b.X_FB) : b.X_FB;
}

Pose World::body_pose(int body) const {
  const Body& b = bodies_.at(body);
  return b.frame >= 0 ? Pose(frames_[b.frame].X_WF * b.X_FB) : b.X_FB;
}

// Evaluates units at the configuration X_WF: all of them (`all`, with a sphere cull against the
// motion bound) or only the near ones.
void World::evaluate_units(const std::vector<Pose>& X_WF, std::vector<UnitState>& out, bool all,
                           bool far_as_bound) {
  for (const std::size_t i : active_) {
    if (!all && !near_[i]) continue;
    Unit& u = units_[i];
    const Pose XA = piece_pose(u.moving_body, X_WF);
    const Pose XB = piece_pose(u.env_body, X_WF);
    const Polyhedron& A = engine_.shape(u.moving_shape);
    const Polyhedron& B = engine_.shape(u.env_shape);
    UnitState& st = out[i];
    const double reach = reach_m(i);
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
    const PairDistance pd = engine_.distance(u.moving_shape, XA, u.env_shape, XB, &u.warm,
                                             far_as_bound ? reach : kInf);
    ++queries_;
    if (record_queries_) last_queries_.push_back({u.moving_shape, u.env_shape, XA, XB});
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

const StepResult& World::step(const geometry::Displacement& delta_E) {
  return step(geometry::apply(X_WE(), delta_E));
}

const StepResult& World::evaluate() {
  if (units_dirty_) rebuild_units();
  queries_ = 0;
  last_queries_.clear();
  const std::size_t nf = frames_.size();
  X0_.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) X0_[k] = frames_[k].X_WF;
  std::fill(bounds_.begin(), bounds_.end(), 0.0);
  activate_all();
  return finish_evaluation();
}

void World::reset_result() {
  result_.status = StepStatus::ok;
  result_.blocking_1.clear();
  result_.blocking_2.clear();
  result_.realigned = false;
  result_.penetration = false;
}

const StepResult& World::finish_evaluation() {
  evaluate_units(X0_, state_now_, true);
  state_now_valid_ = true;
  for (const std::size_t i : active_) {
    thresholds_[i] = envelope_m(units_[i]);
    near_[i] = state_now_[i].exact;
  }
  reset_result();
  collect_contacts(X0_, state_now_);
  return finish(0.0);
}

const StepResult& World::relocate(const Pose& X_WE, const std::vector<Pose>& X_WF) {
  const std::size_t nf = frames_.size();
  if (X_WF.size() + 1 != nf) {
    throw std::invalid_argument("relocate: expected " + std::to_string(nf - 1) + " frame poses, got " +
                                std::to_string(X_WF.size()));
  }
  bool finite = geometry::is_finite(X_WE);
  for (const auto& X : X_WF) finite = finite && geometry::is_finite(X);
  if (!finite) throw std::invalid_argument("relocate: pose not finite");
  if (units_dirty_ || !state_now_valid_) {
    frames_[0].X_WF = X_WE;
    for (std::size_t k = 1; k < nf; ++k) frames_[k].X_WF = X_WF[k - 1];
    return evaluate();
  }
  queries_ = 0;
  last_queries_.clear();
  motions_.resize(nf);
  X0_.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    X0_[k] = k == 0 ? X_WE : X_WF[k - 1];
    motions_[k] = chord_bound(frames_[k].X_WF.inverse() * X0_[k]);
  }
  // The displacement counts as travel: parked pairs it could bring within reach become active
  // (evaluated below at the new poses), the others keep bounds that stay certified.
  compute_piece_bounds();
  wake_parked();
  add_travel(1.0);
  for (std::size_t k = 0; k < nf; ++k) frames_[k].X_WF = X0_[k];
  for (const std::size_t i : active_) bounds_[i] = 0.0;
  return finish_evaluation();
}

double World::separate(double max_m) {
  if (!evaluate().penetration) return 0.0;
  const Pose X_WE0 = X_WE();
  Vector3 moved = Vector3::Zero();
  // One penetrating pair at a time, out along the face normal of either piece that needs the
  // shortest translation (the separating-axis test on face normals, exact for touching boxes),
  // to epsilon plus the penetration tolerance: the pair is then in contact, not apart.
  for (int iter = 0; iter < 16 && result_.penetration; ++iter) {
    int worst = -1;
    double worst_gap = kInf;
    for (std::size_t i = 0; i < units_.size(); ++i) {
      const UnitState& st = state_now_[i];
      // Only E moves here: pairs of two moving bodies are not separated (they then stay in
      // penetration and separate() reports failure).
      if (!st.exact || bodies_[units_[i].env_body].frame >= 0) continue;
      const double gap = st.overlapping ? -kInf : st.d - thresholds_[i];
      if (gap < -params_.penetration_tolerance_m && gap < worst_gap) worst_gap = gap, worst = static_cast<int>(i);
    }
    if (worst < 0) break;
    const Unit& u = units_[static_cast<std::size_t>(worst)];
    const Polyhedron& A = engine_.shape(u.moving_shape);
    const Polyhedron& B = engine_.shape(u.env_shape);
    const Pose X_WA = piece_pose(u.moving_body, X0_), X_WB = piece_pose(u.env_body, X0_);
    const double eps = envelope_m(u);
    auto lowest = [](const Polyhedron& P, const Pose& X, const Vector3& n) {
      double lo = kInf;
      for (const Vector3& v : P.vertices()) lo = std::min(lo, n.dot(X * v));
      return lo;
    };
    double best_t = kInf;
    Vector3 best_u = Vector3::Zero();
    auto consider = [&](const Vector3& n) {  // move A along n until it clears B by eps
      const double t = -lowest(B, X_WB, -n) + eps - lowest(A, X_WA, n);
      if (t < best_t) best_t = t, best_u = n;
    };
    for (const auto& f : B.faces()) consider(X_WB.linear() * f.normal_O);
    for (const auto& f : A.faces()) consider(-(X_WA.linear() * f.normal_O));
    if (!(best_t > 0) || best_t == kInf) break;
    moved += (best_t + params_.penetration_tolerance_m) * best_u;
    if (moved.norm() > max_m) break;
    Pose X = X_WE0;
    X.translation() += moved;
    set_frame_pose(kEndEffector, X);
    evaluate();
  }
  if (!result_.penetration && moved.norm() <= max_m) return moved.norm();
  set_frame_pose(kEndEffector, X_WE0);
  evaluate();
  return -1.0;
}

const StepResult& World::step(const Pose& X_WE_cmd, const std::vector<Pose>& X_WF_cmd) {
  if (units_dirty_) rebuild_units();
  queries_ = 0;
  last_queries_.clear();
  reset_result();
  const std::size_t nf = frames_.size();
  auto reject = [&]() -> const StepResult& {  // nothing has moved
    evaluate();
    result_.status = StepStatus::invalid_command;
    return result_;
  };
  if (X_WF_cmd.size() >= nf) return reject();
  X0_.resize(nf);
  X1_.resize(nf);
  Xs_.resize(nf);
  twists_.resize(nf);
  motions_.resize(nf);
  for (std::size_t k = 0; k < nf; ++k) {
    X0_[k] = frames_[k].X_WF;
    X1_[k] = k == 0 ? X_WE_cmd : (k - 1 < X_WF_cmd.size() ? X_WF_cmd[k - 1] : X0_[k]);
    // One pass over the rotation finds both drift and non-finite entries: a NaN or an infinity
    // (or entries so large that R^T R overflows) makes the error's sum NaN or infinite.
    const geometry::Matrix3 E = X1_[k].linear().transpose() * X1_[k].linear() - geometry::Matrix3::Identity();
    if (!std::isfinite(E.sum()) || !X1_[k].translation().allFinite()) return reject();
    // Re-orthonormalise only a rotation that drifted (the SVD costs ~1 us per frame).
    if (E.lpNorm<Eigen::Infinity>() > 1e-12) X1_[k].linear() = geometry::orthonormalize(X1_[k].linear());
    // The motion bounds need no log; the twists (screw interpolation) are taken only for the
    // frames that near pairs ride on, and for the others only when the step stops short.
    motions_[k] = chord_bound(X0_[k].inverse() * X1_[k]);
  }
  const double tol_pen = params_.penetration_tolerance_m;
  const double tol_c = params_.contact_tolerance_m;
  // Bound on how far each pair's distance can shrink over the step: the moving piece's motion
  // bound, plus the other piece's when it moves too. Once per moving piece (a piece's engine
  // handle belongs to one body), not once per pair.
  compute_piece_bounds();
  if (!state_now_valid_) {
    activate_all();
  } else {
    wake_parked();
  }
  for (const std::size_t i : active_) {
    const Unit& u = units_[i];
    bounds_[i] = piece_bounds_[static_cast<std::size_t>(u.moving_shape)] +
                 piece_bounds_[static_cast<std::size_t>(u.env_shape)];  // 0 for a static piece
  }
  // Start state: reuse the previous step's end state (warm start) and evaluate only the pairs
  // whose certified lower bound no longer rules out contact within this step's motion.
  if (!state_now_valid_) {
    evaluate_units(X0_, state_now_, true, true);
  } else {
    bool missing = false;
    for (const std::size_t i : active_) {
      UnitState& st = state_now_[i];
      near_[i] = !st.exact && st.lb <= reach_m(i);
      if (near_[i]) {
        // The decayed bound no longer rules the pair out: refresh it from the bounding spheres
        // before paying for a narrow-phase query.
        const Unit& u = units_[i];
        const Polyhedron& A = engine_.shape(u.moving_shape);
        const Polyhedron& B = engine_.shape(u.env_shape);
        st.lb = std::max(st.lb, (piece_pose(u.moving_body, X0_) * A.sphere_center_O() -
                                 piece_pose(u.env_body, X0_) * B.sphere_center_O())
                                        .norm() -
                                    A.sphere_radius_m() - B.sphere_radius_m());
        near_[i] = st.lb <= reach_m(i);
      }
      missing = missing || near_[i];
    }
    if (missing) evaluate_units(X0_, state_now_, false, true);
  }
  bool penetration_at_start = false;
  for (const std::size_t i : active_) {
    const UnitState& st = state_now_[i];
    const double eps = envelope_m(units_[i]);
    near_[i] = st.exact && !st.overlapping && st.d <= reach_m(i);
    thresholds_[i] = st.exact ? std::min(eps, st.d) : eps;
    s_lo_[i] = st;
    if (st.exact && st.overlapping) penetration_at_start = true;
  }

  // Only the frames that near pairs ride on are placed at intermediate s (evaluate_units looks
  // at near pairs only).
  frame_needed_.assign(nf, 0);
  for (const std::size_t i : active_) {
    if (!near_[i]) continue;
    for (const int body : {units_[i].moving_body, units_[i].env_body}) {
      const int f = bodies_[static_cast<std::size_t>(body)].frame;
      if (f >= 0) frame_needed_[static_cast<std::size_t>(f)] = 1;
    }
  }
  for (std::size_t k = 0; k < nf; ++k) {
    if (frame_needed_[k]) twists_[k] = log_se3(motions_[k].X_F0F1);
  }
  auto configure = [&](double s) {
    for (std::size_t k = 0; k < nf; ++k) {
      // s = 1 is the commanded pose itself (the pose the frame gets when the step completes).
      if (frame_needed_[k]) Xs_[k] = s == 0 ? X0_[k] : s == 1 ? X1_[k] : Pose(X0_[k] * exp_se3(twists_[k], s));
    }
  };
  auto feasible = [&](const std::vector<UnitState>& st, int* worst) {
    bool ok = true;
    double worst_gap = kInf;
    for (const std::size_t i : active_) {
      if (!near_[i]) continue;
      const double gap = st[i].overlapping ? -kInf : st[i].d - thresholds_[i];
      if (gap < -tol_pen) {
        ok = false;
        if (gap < worst_gap) worst_gap = gap, *worst = static_cast<int>(i);
      }
    }
    return ok;
  };
  // First s in [a, b] where unit i's gap along its normal, measured at s_ref, reaches zero
  // (seed Eq. 8-9 evaluated on the exact screw motion); b when none, a when blocked.
  auto root = [&](int i, const UnitState& st, double s_ref, double a, double b, bool* valid_model) {
    *valid_model = true;
    if (!st.exact || st.overlapping || st.d <= 0) {
      *valid_model = false;
      return b;
    }
    // The nearest points ride on their frames (the environment's stays put): gap along the
    // fixed normal n as both move.
    const int k = bodies_[units_[i].moving_body].frame;
    const int kb = bodies_[units_[i].env_body].frame;
    const Vector3 n = (st.pB - st.pA) / st.d;
    auto pose_at = [&](int f, double s) {
      return s == 0 ? X0_[f] : s == 1 ? X1_[f] : Pose(X0_[f] * exp_se3(twists_[f], s));
    };
    // Both frames at a, once: the nearest points' frame coordinates (s_ref is a or b), h(a) and
    // the slope at a all need them.
    const Pose Xk_a = pose_at(k, a);
    const Pose Xkb_a = kb >= 0 ? pose_at(kb, a) : Pose::Identity();
    auto pose_of = [&](int f, double s) { return s == a ? (f == k ? Xk_a : Xkb_a) : pose_at(f, s); };
    auto translates_only = [&](int f) { return twists_[f].omega.isZero(0.0); };
    // A point fixed in frame f at x (f coordinates) at parameter s, in W. A frame that only
    // translates carries its points along X0 x + s R0 v, exactly and without exp_se3.
    auto point_at = [&](int f, const Vector3& x, double s) -> Vector3 {
      if (s == 0) return X0_[f] * x;
      if (s == 1) return X1_[f] * x;
      if (translates_only(f)) return X0_[f] * x + s * (X0_[f].linear() * twists_[f].v);
      return pose_of(f, s) * x;
    };
    auto in_frame = [&](int f, double s, const Vector3& p_W) -> Vector3 {  // inverse of point_at
      const Pose X = pose_of(f, s);
      return X.linear().transpose() * (p_W - X.translation());
    };
    const Vector3 x_F = in_frame(k, s_ref, st.pA);
    const Vector3 x_G = kb >= 0 ? in_frame(kb, s_ref, st.pB) : st.pB;
    const double thr = thresholds_[i];
    auto h = [&](double s) {
      const Vector3 pB = kb >= 0 ? point_at(kb, x_G, s) : st.pB;
      return n.dot(pB - point_at(k, x_F, s)) - thr;
    };
    // Velocity of a point fixed in frame f at x (in f) at parameter s, in W.
    auto point_velocity = [&](int f, const Vector3& x, double s) -> Vector3 {
      if (f < 0) return Vector3::Zero();
      const Vector3 v_F = twists_[f].omega.cross(x) + twists_[f].v;
      return s == 0 || translates_only(f) ? Vector3(X0_[f].linear() * v_F) : Vector3(pose_of(f, s).linear() * v_F);
    };
    auto point_speed = [&](int f, const Vector3& x) {  // constant along the screw
      return f < 0 ? 0.0 : (twists_[f].v + twists_[f].omega.cross(x)).norm();
    };
    auto angular_speed = [&](int f) { return f < 0 ? 0.0 : twists_[f].omega.norm(); };
    const double delta = 0.25 * tol_pen;
    const double ha = h(a);
    if (ha < -delta) {
      *valid_model = false;
      return b;
    }
    {
      const Vector3 vel = point_velocity(k, x_F, a) - point_velocity(kb, x_G, a);
      const double slope = -n.dot(vel);  // Eq. 8: rate of change of d along the motion
      if (ha <= tol_c && slope < -1e-12 * (1.0 + vel.norm())) {
        // Already at contact and moving in: Eq. 9 gives t ~ 0, unless the gap allows a sliver.
        if (ha <= delta) return a;
      }
    }
    // Cheap exits before sampling. The gap's second derivative is bounded by |omega| |x_dot|
    // (constant speed on a screw), so h stays within that bound * (b-a)^2 / 8 of its chord.
    const double hb = h(b);
    const double sag = (angular_speed(k) * point_speed(k, x_F) + angular_speed(kb) * point_speed(kb, x_G)) *
                       (b - a) * (b - a) / 8.0;
    // h >= chord - sag >= min(ha, hb) - sag on [a, b]: when that stays above -delta no sample
    // below could find a crossing (sliding contacts, h ~ 0 all along, end here).
    if (std::min(ha, hb) - sag >= -delta) return b;  // no contact within [a, b]
    if (angular_speed(k) == 0.0 && angular_speed(kb) == 0.0 && hb < -delta) {
      // Pure translation: h is linear and Eq. 9 is exact, t = -(d - eps) / delta_d.
      const double s = a + (b - a) * ha / (ha - hb);
      return h(s) >= 0 ? s : a + (b - a) * std::max(0.0, (ha - 1e-15) / (ha - hb));
    }
    constexpr int kSamples = 8;
    double lo = a, hlo = ha, hi = b, hhi = 0;
    bool found = false;
    for (int j = 1; j <= kSamples; ++j) {
      const double s = a + (b - a) * j / kSamples;
      const double hs = h(s);
      if (hs < -delta) {
        hi = s, hhi = hs, found = true;
        break;
      }
      lo = s, hlo = hs;
    }
    if (!found) return b;
    if (hlo < 0) return lo;
    int side = 0;
    for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {  // Illinois regula falsi
      double s = (lo * hhi - hi * hlo) / (hhi - hlo);
      if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
      const double hs = h(s);
      if (hs >= 0) {
        lo = s, hlo = hs;
        if (side == 1) hhi *= 0.5;
        side = 1;
        if (hs <= 1e-15) break;
      } else {
        hi = s, hhi = hs;
        if (side == -1) hlo *= 0.5;
        side = -1;
      }
    }
    return lo;
  };

  double s_lo = 0, s_hi = 1;
  bool hi_known = false;
  int blocking = -1;
  bool done = false;
  for (int iter = 0; iter < params_.max_iterations && !done; ++iter) {
    const double s_end = hi_known ? s_hi : 1.0;
    double prop = s_end;
    int lim = -1;
    for (const std::size_t i : active_) {
      if (!near_[i]) continue;
      bool ok = false;
      const double r = root(static_cast<int>(i), s_lo_[i], s_lo, s_lo, s_end, &ok);
      if (ok && r < prop) prop = r, lim = static_cast<int>(i);
      if (hi_known && s_hi_[i].exact && !s_hi_[i].overlapping &&
          s_hi_[i].d - thresholds_[i] < -tol_pen) {
        // §5.7: the nearest point jumped; re-check from s_lo with the new nearest point.
        const double r2 = root(static_cast<int>(i), s_hi_[i], s_hi, s_lo, s_hi, &ok);
        if (ok && r2 < prop) prop = r2, lim = static_cast<int>(i);
      }
    }
    if (hi_known && prop >= s_hi) {
      prop = 0.5 * (s_lo + s_hi);  // unreliable distance at s_hi (overlap): bisect
      lim = -1;
    }
    if (prop - s_lo <= 1e-13) {
      if (lim >= 0) blocking = lim;
      done = true;
      break;
    }
    configure(prop);
    evaluate_units(Xs_, s_try_, false);
    int worst = -1;
    if (feasible(s_try_, &worst)) {
      s_lo = prop;
      for (const std::size_t i : active_) {
        if (near_[i]) s_lo_[i] = s_try_[i];
      }
      if (s_lo >= 1.0) {
        done = true;
      } else if (lim >= 0 && s_lo_[lim].d - thresholds_[lim] <= tol_c) {
        blocking = lim;
        done = true;
      } else if (hi_known && s_hi - s_lo <= 1e-13) {
        done = true;
      }
    } else {
      s_hi = prop;
      hi_known = true;
      for (const std::size_t i : active_) {
        if (near_[i]) s_hi_[i] = s_try_[i];
      }
      if (blocking < 0 || s_hi - s_lo <= 1e-13) blocking = worst;
      if (s_hi - s_lo <= 1e-13) done = true;
    }
  }
  if (s_lo < 1.0 && blocking < 0) {
    // Ran out of iterations: the last infeasible unit, else the closest near unit.
    double best = kInf;
    for (const std::size_t i : active_) {
      if (near_[i] && s_lo_[i].exact && s_lo_[i].d - thresholds_[i] < best) {
        best = s_lo_[i].d - thresholds_[i];
        blocking = static_cast<int>(i);
      }
    }
  }
  // Unwanted collisions refuse the whole motion (§5.6).
  if (s_lo < 1.0 && blocking >= 0 && !units_[blocking].wanted) {
    result_.status = StepStatus::refused_unwanted_collision;
    result_.blocking_1 = bodies_[units_[blocking].moving_body].name;
    result_.blocking_2 = bodies_[units_[blocking].env_body].name;
    collect_contacts(X0_, state_now_);
    return finish(0.0);
  }
  for (std::size_t k = 0; k < nf; ++k) {
    if (s_lo >= 1.0) {
      frames_[k].X_WF = X1_[k];
      continue;
    }
    if (!frame_needed_[k]) twists_[k] = log_se3(motions_[k].X_F0F1);
    frames_[k].X_WF = X0_[k] * exp_se3(twists_[k], s_lo);
  }
  add_travel(s_lo);
  std::size_t kept = 0;
  for (const std::size_t i : active_) {
    if (near_[i]) {
      state_now_[i] = s_lo_[i];
      active_[kept++] = i;
      continue;
    }
    // Far pairs were not evaluated: park them with a certified lower bound.
    UnitState& st = state_now_[i];
    st.lb = (st.exact ? st.d : st.lb) - bounds_[i] * s_lo;
    st.exact = false;
    park(static_cast<int>(i));
  }
  active_.resize(kept);
  state_now_valid_ = true;
  if (s_lo < 1.0) {
    result_.status = StepStatus::stopped_at_contact;
    if (blocking >= 0) {
      result_.blocking_1 = bodies_[units_[blocking].moving_body].name;
      result_.blocking_2 = bodies_[units_[blocking].env_body].name;
    }
  }
  if (s_lo < 1.0) {
    for (std::size_t k = 0; k < nf; ++k) Xs_[k] = frames_[k].X_WF;
  }
  collect_contacts(s_lo >= 1.0 ? X1_ : Xs_, state_now_);  // the frames' poses now

  // §5.5 realignment of the held object's upgraded contacts.
  if (params_.realign && held_body_ >= 0) {
    const Body& mb = bodies_[held_body_];
    Pose X_WE_new = frames_[mb.frame].X_WF;
    bool any = false;
    for (const Contact& c : result_.contacts) {
      if (c.f1.object != held_body_ || c.misalignment_rad <= 1e-12) continue;
      const Pose correction_prev = X_WE_new * frames_[mb.frame].X_WF.inverse();
      Contact moved = c;
      moved.pivot_W = correction_prev * c.pivot_W;
      const Pose X_WM = X_WE_new * mb.X_FB;
      const Pose corr = realignment(mb.shape, X_WM, bodies_[c.f2.object].shape,
                                    body_pose(c.f2.object), moved);
      X_WE_new = corr * X_WE_new;
      any = true;
    }
    if (any) {
      for (std::size_t k = 0; k < nf; ++k) Xs_[k] = frames_[k].X_WF;
      Xs_[mb.frame] = X_WE_new;
      evaluate_units(Xs_, s_try_, false);
      int worst = -1;
      if (feasible(s_try_, &worst)) {
        frames_[mb.frame].X_WF = X_WE_new;
        for (const std::size_t i : active_) {
          if (near_[i]) state_now_[i] = s_try_[i];
        }
        collect_contacts(Xs_, state_now_);
        result_.realigned = true;
      }
    }
  }
  if (penetration_at_start) result_.penetration = true;
  return finish(s_lo);
}

void World::collect_contacts(const std::vector<Pose>& X_WF, const std::vector<UnitState>& state) {
  result_.contacts.clear();
  const double limit = params_.epsilon_m + params_.contact_tolerance_m;
  std::size_t begin = 0;
  for (std::size_t k = 0; k < active_.size(); ++k) {
    const std::size_t i = active_[k];
    const Unit& u = units_[i];
    const UnitState& st = state[i];
    if (u.wanted && st.exact && !st.overlapping && st.d <= limit && st.d > 0) {
      const Body& M = bodies_[u.moving_body];
      const Body& O = bodies_[u.env_body];
      const Pose X_WM = piece_pose(u.moving_body, X_WF);
      const Pose X_WO = piece_pose(u.env_body, X_WF);
      const Vector3 toward_M = (st.pA - st.pB) / st.d;
      // The contact's misalignment is make_contact's (between the two features); the features'
      // own tilts are not asked for (each costs an acos).
      Feature f1 = M.shape.is_convex()
                       ? support_feature(M.shape, X_WM, -toward_M, params_.contact, nullptr, &feature_start_[2 * i])
                       : located_feature(M.shape, X_WM, st.pA, -toward_M, params_.contact, nullptr);
      Feature f2 = O.shape.is_convex()
                       ? support_feature(O.shape, X_WO, toward_M, params_.contact, nullptr, &feature_start_[2 * i + 1])
                       : located_feature(O.shape, X_WO, st.pB, toward_M, params_.contact, nullptr);
      f1.object = u.moving_body;
      f2.object = u.env_body;
      result_.contacts.push_back(make_contact(M.shape, X_WM, f1, O.shape, X_WO, f2, toward_M,
                                              st.d, st.pA, params_.contact));
    }
    const bool last_of_pair = k + 1 == active_.size() || units_[active_[k + 1]].moving_body != u.moving_body ||
                              units_[active_[k + 1]].env_body != u.env_body;
    if (last_of_pair) {
      if (result_.contacts.size() - begin > 1) {
        scratch_contacts_.assign(result_.contacts.begin() + static_cast<long>(begin), result_.contacts.end());
        merge_concave_contacts(bodies_[u.moving_body].shape, piece_pose(u.moving_body, X_WF),
                               bodies_[u.env_body].shape, piece_pose(u.env_body, X_WF),
                               params_.contact, scratch_contacts_);
        result_.contacts.resize(begin);
        result_.contacts.insert(result_.contacts.end(), scratch_contacts_.begin(), scratch_contacts_.end());
      }
      begin = result_.contacts.size();
    }
  }
}

const StepResult& World::finish(double fraction) {
  result_.fraction = fraction;
  result_.X_WE = X_WE();
  result_.constraints.clear();
  for (const auto& c : result_.contacts) {
    result_.constraints.push_back(make_constraint(c, result_.X_WE.translation()));
  }
  result_.min_distance_m = kInf;
  bool penetration = result_.penetration;
  for (const std::size_t i : active_) {  // parked units are not exact
    const UnitState& st = state_now_[i];
    if (!st.exact) continue;
    // Over the pairs within the step's reach: a refused step ends before its far pairs are
    // parked, and whether one of those is exact depends on FCL's certificate (exact_below_m).
    if (near_[i] || st.overlapping) {
      result_.min_distance_m = std::min(result_.min_distance_m, st.overlapping ? 0.0 : st.d);
    }
    if (st.overlapping || st.d < thresholds_[i] - params_.penetration_tolerance_m) penetration = true;
  }
  result_.penetration = penetration;
  result_.distance_queries = queries_;
  return result_;
}

}  // namespace teleprog::world
