#include "operator_station/session/model_updates.h"

#include "common/log/log.h"

#include <Eigen/Geometry>

namespace teleprog::session {

geometry::Pose to_pose(const transport::PoseValue& v) {
  const Eigen::Quaterniond q(v.q_wxyz[0], v.q_wxyz[1], v.q_wxyz[2], v.q_wxyz[3]);
  return geometry::make_pose(q.normalized().toRotationMatrix(), geometry::Vector3(v.p_m[0], v.p_m[1], v.p_m[2]));
}

void ModelUpdates::moved(const std::string& object, std::uint64_t from_seq) { moved_from_seq_[object] = from_seq; }

void ModelUpdates::receive(const transport::EnvironmentUpdate& u, bool current, VirtualSite& site) {
  // The threshold below which a sensed pose agrees with the model [m, rad]: far below anything
  // the remote's sensing resolves, so only real differences rebuild the model.
  constexpr double kSame = 1e-7;
  for (const auto& o : u.objects) {
    const world::Object* modelled = site.model().find(o.name);
    if (modelled == nullptr) continue;
    if (const auto m = moved_from_seq_.find(o.name);
        !current && m != moved_from_seq_.end() && u.related_seq < m->second) {
      continue;
    }
    const geometry::Pose X_WO = to_pose(o.X_WO);
    const double moved_m = (X_WO.translation() - modelled->X_WO.translation()).norm();
    const double turned_rad = Eigen::AngleAxisd(modelled->X_WO.linear().transpose() * X_WO.linear()).angle();
    if (moved_m > kSame || turned_rad > kSame) {
      log::debug("environment update ({}, seq {}): '{}' sensed {:.4f} m / {:.4f} rad from the model", u.reason,
                 u.related_seq, o.name, moved_m, turned_rad);
      site.stage(o.name, X_WO);
    } else {
      site.unstage(o.name);
    }
  }
  if (current) {
    sensed_.clear();
    for (const auto& o : u.objects) sensed_[o.name] = to_pose(o.X_WO);
  }
}

}  // namespace teleprog::session
