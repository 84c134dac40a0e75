#include "operator_station/master/operator_io.h"

#include "operator_station/world/world.h"

#include <stdexcept>

namespace teleprog::master {

const char* to_string(OperatorEventKind kind) {
  switch (kind) {
    case OperatorEventKind::select_mode: return "select_mode";
    case OperatorEventKind::grasp: return "grasp";
    case OperatorEventKind::release: return "release";
    case OperatorEventKind::insert: return "insert";
  }
  return "?";
}

int Observation::find_body(const std::string& name) const {
  for (std::size_t b = 0; b < body_names.size(); ++b) {
    if (body_names[b] == name) return static_cast<int>(b);
  }
  return -1;
}

const Pose& Observation::pose_of(const std::string& name) const {
  const int b = find_body(name);
  if (b < 0) throw std::out_of_range("no body named '" + name + "' in the virtual world");
  return X_WO[static_cast<std::size_t>(b)];
}

void observe(const world::World& world, const world::StepResult& last, filter::Mode mode, Observation& out) {
  out.X_WE = world.X_WE();
  out.held = world.held();
  const std::size_t n = world.body_count();
  out.body_names.resize(n);
  out.X_WO.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    const int i = static_cast<int>(b);
    if (out.body_names[b] != world.body_name(i)) out.body_names[b] = world.body_name(i);
    out.X_WO[b] = world.body_pose(i);
  }
  out.contacts = last.contacts;
  out.constraints = last.constraints;
  out.mode = mode;
}

}  // namespace teleprog::master
