#include "operator_station/session/arm_guard.h"

#include "common/robot/kinematics.h"

#include <algorithm>
#include <stdexcept>

namespace teleprog::session {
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
  auto monitored = [&](const std::string& body_name, int link) { return link >= 0 || body_name == palm_name; };
  for (const auto& body : slave_.robot_bodies()) {
    // The fingers are left to the session's tool box, which encloses them; the palm is not in
    // it, so the palm must keep clear of everything but what the fingers hold.
    if (!monitored(body.name, body.link)) continue;
    for (const auto& o : scene.objects) {
      if (contains(options.ignored, o.name)) continue;
      if (body.name == palm_name && o.name == options.held) continue;
      unwanted.emplace_back(body.name, o.name);
    }
  }
  slave_.set_monitoring({}, unwanted);
  // A start inside an envelope would never be refused (a World step cannot stop a pair that
  // starts overlapped): reject it, naming the pair.
  if (slave_.evaluate().penetration) {
    std::string pair = "an arm body and a scene object";
    const double envelope_m = slave_.world().params().unwanted_epsilon_m;
    for (const auto& c : slave_.clearances()) {
      int link = -1;
      for (const auto& b : slave_.robot_bodies()) {
        if (b.name == c.robot_body) link = b.link;
      }
      if (!monitored(c.robot_body, link) || contains(options.ignored, c.object)) continue;
      if (c.robot_body == palm_name && c.object == options.held) continue;
      if (c.overlapping || c.distance_m < envelope_m) {
        pair = c.robot_body + " and '" + c.object + "'";
        break;
      }
    }
    throw std::invalid_argument("ArmGuard: " + pair + " are closer than the unwanted-collision envelope (" +
                                std::to_string(envelope_m) + " m) at the start configuration");
  }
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

}  // namespace teleprog::session
