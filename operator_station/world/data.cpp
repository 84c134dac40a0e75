#include "operator_station/world/data.h"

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

WorldData::WorldData(const WorldModel& model, const Pose& X_WE)
    : X_WF(model.frame_count(), Pose::Identity()), realign(model.params().realign) {
  X_WF[kEndEffector] = X_WE;
  placement.reserve(model.body_count());
  for (const BodyModel& b : model.bodies()) placement.push_back(b.placement);
  const Scene& scene = model.scene();
  if (!scene.wanted.empty() || !scene.unwanted.empty()) {
    monitoring.wanted = scene.wanted;
    monitoring.unwanted = scene.unwanted;
    monitoring.explicit_lists = true;
  }
}

namespace detail {

void rebuild_pairs(const WorldModel& model, WorldData& data) {
  build_pairs(model, data.placement, data.monitoring, data.held_body, data.pairs);
  const std::size_t n = data.pairs.size();
  data.state_now.assign(n, {});
  StepScratch& s = data.scratch;
  s.s_lo.assign(n, {});
  s.s_try.assign(n, {});
  s.s_hi.assign(n, {});
  s.thresholds.assign(n, 0);
  s.bounds.assign(n, 0);
  s.near.assign(n, 0);
  s.feature_start.assign(2 * n, 0);
  const WorldParams& params = model.params();
  std::vector<BroadPhase::PairPieces> pieces(n);
  for (std::size_t i = 0; i < n; ++i) {
    const MonitoredPair& u = data.pairs[i];
    pieces[i].piece_a = u.moving_shape;
    pieces[i].piece_b = u.env_shape;
    pieces[i].both_move = data.placement[static_cast<std::size_t>(u.env_body)].frame != kEnvironment;
    pieces[i].envelope_m = u.wanted ? params.epsilon_m : params.unwanted_epsilon_m;
  }
  std::vector<MovingPiece> moving;
  for (std::size_t b = 0; b < data.placement.size(); ++b) {
    const BodyPlacement& at = data.placement[b];
    if (at.frame == kEnvironment) continue;
    for (int h : model.body(static_cast<int>(b)).pieces) {
      const Polyhedron& P = model.engine().shape(h);
      moving.push_back({at.X_FB * P.sphere_center_O(), P.sphere_radius_m(), h, at.frame});
    }
  }
  data.broad_phase.reset(pieces, model.engine().shape_count(), moving,
                         params.contact_tolerance_m + 1e-9);
  data.state_now_valid = false;
  data.pairs_dirty = false;
}

}  // namespace detail
}  // namespace teleprog::world
