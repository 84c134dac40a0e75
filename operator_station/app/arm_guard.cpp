#include "operator_station/app/arm_guard.h"

#include "common/robot/kinematics.h"

#include <algorithm>
#include <stdexcept>

namespace teleprog::station {
namespace {

slave::SlaveParams guard_params(const ArmGuardOptions& o) {
  slave::SlaveParams p;
  p.world = o.world;
  p.initial_opening_m = o.opening_m;
  p.X_6E = geometry::Pose::Identity();  // E is the flange, as in the live session
  return p;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

ArmGuard::ArmGuard(const world::Scene& scene, const robot::RobotModel& model, const robot::Joints& q,
                   const ArmGuardOptions& options)
    : slave_(scene, model, q, guard_params(options)) {
  for (const auto& name : options.ignored) {
    if (scene.find(name) == nullptr) throw std::invalid_argument("ArmGuard: unknown ignored object '" + name + "'");
  }
  if (!options.held.empty()) slave_.attach(options.held);
  std::vector<world::NamePair> unwanted = slave_.self_collision_pairs();
  const std::string palm_name = guard_params(options).name_prefix + ".palm";
  for (const auto& body : slave_.robot_bodies()) {
    const bool palm = body.name == palm_name;
    if (body.link < 0 && !palm) continue;  // the fingers: the session's tool box carries them
    for (const auto& o : scene.objects) {
      if (contains(options.ignored, o.name)) continue;
      if (palm && (!o.fixed || o.name == options.held)) continue;
      unwanted.emplace_back(body.name, o.name);
    }
  }
  slave_.set_monitoring({}, unwanted);
  slave_.evaluate();
}

master::GuardVerdict ArmGuard::follow(const geometry::Pose& X_WE) {
  const slave::SlaveResult& r = slave_.step(X_WE);
  master::GuardVerdict v;
  if (!r.frozen()) return v;
  v.accepted = false;
  v.message = r.message;
  if (r.alert) {
    v.collision = true;
    v.object_1 = r.alert->object_1;
    v.object_2 = r.alert->object_2;
  }
  return v;
}

std::optional<robot::Joints> ArmGuard::configuration_for(const robot::RobotModel& model, const geometry::Pose& X_WE,
                                                         const std::optional<robot::Joints>& near) {
  const robot::IkResult r = robot::inverse_kinematics(model, model.X_WB.inverse() * X_WE);
  if (near) {
    if (const robot::IkSolution* s = r.find(robot::branch_of(model, *near)); s != nullptr && s->within_limits) {
      return s->q;
    }
  }
  for (const char* branch : robot::kStartBranchOrder) {
    const robot::IkSolution* s = r.find(branch);
    if (s != nullptr && s->within_limits) return s->q;
  }
  return std::nullopt;
}

}  // namespace teleprog::station
