#include "remote_workcell/app/error_report.h"

#include "remote_workcell/sim/workcell_sim.h"

#include <Eigen/Geometry>

#include <algorithm>

namespace teleprog::workcell {

transport::PoseValue pose_value(const geometry::Pose& X) {
  transport::PoseValue v;
  const Eigen::Quaterniond q(X.linear());
  v.p_m = {X.translation().x(), X.translation().y(), X.translation().z()};
  v.q_wxyz = {q.w(), q.x(), q.y(), q.z()};
  return v;
}

bool is_tool_body(const std::string& name) {
  return name == "palm" || name == "finger_left" || name == "finger_right";
}

bool is_robot_body(const std::string& name) {
  return is_tool_body(name) || name == "pedestal" || name.rfind("link", 0) == 0;
}

namespace {

/// The tool, or what it holds.
bool on_tool(const std::string& body, const std::string& held) {
  return is_tool_body(body) || (!held.empty() && body == held);
}

}  // namespace

transport::SensedContact sensed_contact(const sim::WorkcellSim& sim) {
  transport::SensedContact out;
  const std::string held = sim.gripper().grasped;
  double strongest = -1;
  for (const auto& c : sim.contacts()) {
    const bool a_tool = on_tool(c.a, held);
    const bool b_tool = on_tool(c.b, held);
    if (a_tool == b_tool) continue;
    if (is_robot_body(a_tool ? c.b : c.a)) continue;
    if (c.normal_force_N <= strongest) continue;
    strongest = c.normal_force_N;
    const geometry::Vector3 n_W = a_tool ? c.n_W : geometry::Vector3(-c.n_W);  // environment -> robot
    out.in_contact = true;
    out.p_W = {c.p_W.x(), c.p_W.y(), c.p_W.z()};
    out.n_W = {n_W.x(), n_W.y(), n_W.z()};
  }
  return out;
}

std::vector<std::string> touched_objects(const sim::WorkcellSim& sim) {
  std::vector<std::string> touched;
  const std::string held = sim.gripper().grasped;
  for (const auto& c : sim.contacts()) {
    for (const auto& [mine, other] : {std::pair{c.a, c.b}, std::pair{c.b, c.a}}) {
      if (on_tool(mine, held) && !is_robot_body(other)) touched.push_back(other);
    }
  }
  return touched;
}

std::vector<transport::ObjectPose> sensed_objects(const sim::WorkcellSim& sim, const std::vector<std::string>* only) {
  std::vector<transport::ObjectPose> out;
  for (const auto& o : sim.objects()) {
    const bool wanted = only == nullptr || std::find(only->begin(), only->end(), o.name) != only->end();
    if (wanted && out.size() < transport::kMaxObjectsPerUpdate) out.push_back({o.name, pose_value(o.X_WO), true});
  }
  return out;
}

void complete_error_report(transport::Alert& alert, const transport::SensedContact& contact,
                           std::vector<transport::ObjectPose> objects) {
  alert.contact = contact;
  alert.environment = true;
  alert.objects = std::move(objects);
}

}  // namespace teleprog::workcell
