#include "operator_station/session/virtual_site.h"

#include "common/log/log.h"
#include "common/robot/geometry.h"
#include "operator_station/session/arm_guard.h"

#include <optional>
#include <stdexcept>

namespace teleprog::session {
namespace {

using geometry::Pose;
using geometry::Vector3;

// Farthest the virtual tool is moved out of a penetration left by sensed poses [m].
constexpr double kMaxSeparation_m = 0.005;

}  // namespace

world::Object tool_object(double opening_m, const Pose& X_WE) {
  const robot::GripperGeometry g = robot::parallel_jaw_gripper(opening_m);
  Vector3 lo = Vector3::Constant(1e9), hi = Vector3::Constant(-1e9);
  for (const auto* f : {&g.finger_left, &g.finger_right}) {
    for (const auto& v : f->vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  }
  const Vector3 p_EoTo_E = 0.5 * (lo + hi);
  world::Object o;
  o.name = kToolName;
  o.X_WO = X_WE * geometry::make_pose(geometry::Matrix3::Identity(), p_EoTo_E);
  o.shape = world::Polyhedron::box(hi - lo);
  for (const auto* f : {&g.finger_left, &g.finger_right}) {
    std::vector<Vector3> v_T;
    for (const auto& v : f->vertices) v_T.push_back(v - p_EoTo_E);
    o.pieces.push_back(world::Polyhedron::convex_hull(v_T));
  }
  o.fixed = false;
  o.movable = true;
  return o;
}

VirtualSite::VirtualSite(world::Scene scene, const robot::RobotModel& robot, const robot::Joints& q0,
                         const SiteParams& params, const Pose& X_WE0)
    : params_(std::move(params)), scene_(std::move(scene)), robot_(robot), q_arm_(q0) {
  if (scene_.find(kToolName) != nullptr) {
    throw std::invalid_argument(std::string("scene object name '") + kToolName +
                                "' is reserved for the station's tool");
  }
  world::Scene with_tool = scene_;
  with_tool.objects.push_back(tool_object(params_.gripper_opening_m, X_WE0));
  X_ET_tool_ = tool_object(params_.gripper_opening_m, Pose::Identity()).X_WO;
  world_ = std::make_unique<world::World>(std::move(with_tool), params_.world, X_WE0);
  world_->grasp(kToolName);
  settle(true);
}

VirtualSite::~VirtualSite() = default;

const world::StepResult& VirtualSite::last_world() const { return loop_->last_world(); }
filter::Mode VirtualSite::mode() const { return loop_->modes().mode(); }
const filter::PushState& VirtualSite::push() const { return loop_->modes().push(); }
robot::Joints VirtualSite::q_arm() const { return arm_ ? arm_->q() : q_arm_; }

void VirtualSite::observe(master::Observation& out) const {
  master::observe(*world_, loop_->last_world(), loop_->modes().mode(), out);
}

void VirtualSite::place_staged() {
  // Objects on E move with it: their sensed poses are stale by the time they are applied.
  for (const auto& [name, X_WO] : staged_) {
    if (name != pushed_ && name != grip_.object) set_model_pose(name, X_WO);
  }
  staged_.clear();
}

void VirtualSite::set_model_pose(const std::string& object, const Pose& X_WO) {
  for (auto& o : scene_.objects) {
    if (o.name == object) o.X_WO = X_WO;
  }
}

void VirtualSite::configure() {
  // What rides on E as MO: the pushed object while pushing (§6.4: rigidly attached), else the
  // grasped one, else the tool itself; a grasped object that pushes rides on E as well. Every
  // other object is in the environment at its model pose. The poses on E are composed as a World
  // built afresh at E would compose them (placed in W, then taken relative to E), so a change of
  // configuration gives that World's numbers to the last bit.
  const Pose X_WE = world_->X_WE();
  const auto on_E = [&](const Pose& X_EO) { return Pose(X_WE.inverse() * Pose(X_WE * X_EO)); };
  const std::string& attached = !pushed_.empty() ? pushed_ : grip_.object;
  const bool held_rides = !pushed_.empty() && !grip_.object.empty();
  world_->attach(kToolName, on_E(X_ET_tool_));  // the tool first: nothing is MO meanwhile
  for (const auto& o : scene_.objects) {
    if (o.name == attached || (held_rides && o.name == grip_.object)) continue;
    world_->detach(o.name);
    world_->move_object(o.name, o.X_WO);
  }
  if (attached.empty()) {
    world_->grasp(kToolName);
  } else {
    world_->attach(attached, on_E(!pushed_.empty() ? X_EO_pushed_ : grip_.X_EO));
    world_->grasp(attached);
  }
  if (held_rides) {
    world_->attach(grip_.object, grip_.X_EO);
    monitor_held_pusher();
  } else {
    restore_monitoring();
  }
  settle(false);
}

void VirtualSite::restore_monitoring() {
  if (scene_.wanted.empty() && scene_.unwanted.empty()) {
    world_->use_default_monitoring();
  } else {
    world_->set_monitoring(scene_.wanted, scene_.unwanted);
  }
}

void VirtualSite::monitor_held_pusher() {
  // The grasped object pushes: it rides on E beside the pushed one (MO), and its contacts are
  // wanted like the pushed object's; only the fingers must keep clear.
  std::vector<world::NamePair> wanted, unwanted;
  for (std::size_t b = 0; b < world_->body_count(); ++b) {
    const std::string& name = world_->body_name(static_cast<int>(b));
    if (name == pushed_ || name == grip_.object || name == kToolName) continue;
    wanted.emplace_back(pushed_, name);
    wanted.emplace_back(grip_.object, name);
    unwanted.emplace_back(kToolName, name);
  }
  world_->set_monitoring(wanted, unwanted);
}

void VirtualSite::settle(bool at_start) {
  // Sensed poses (a rollback, an object attached where it rests) touch or overlap their
  // supports by micrometres, and a world step cannot stop a pair that starts overlapped from
  // going deeper: move out to epsilon first, where those pairs are contacts.
  const double moved_m = world_->separate(kMaxSeparation_m);
  if (moved_m < 0) {
    log::warn("the virtual tool stays in penetration (no way out within {} m)", kMaxSeparation_m);
  } else if (moved_m > 0) {
    log::info("moved the virtual tool {:.6f} m out of penetration", moved_m);
  }
  rebuild_arm(at_start);
  make_loop();
}

void VirtualSite::rebuild_arm(bool at_start) {
  const Pose X_WE = world_->X_WE();
  // Where it is when its flange is at E (every rebuild but a rollback), else the configuration
  // for E on its branch.
  if (arm_) q_arm_ = arm_->q();
  const robot::Joints q_near = q_arm_;  // the arm's last configuration (the start's at first)
  std::optional<robot::Joints> q;
  if ((robot_.X_WB * robot::flange_pose(robot_, q_near)).isApprox(X_WE, 1e-12)) {
    q = q_near;
  } else {
    q = robot::configuration_within_limits(robot_, X_WE, q_near);
  }
  arm_.reset();
  world::Scene scene = scene_;
  ArmGuardOptions o;
  o.world = params_.world;
  o.opening_m = params_.gripper_opening_m;
  o.held = grip_.object;
  if (!pushed_.empty()) o.ignored.push_back(pushed_);
  for (auto& obj : scene.objects) {
    if (obj.name == grip_.object) obj.X_WO = X_WE * grip_.X_EO;
  }
  try {
    if (!q) {
      throw std::invalid_argument("no joint configuration within the limits puts the flange at " +
                                  geometry::to_string(X_WE));
    }
    arm_ = std::make_unique<ArmGuard>(scene, robot_, *q, o);
  } catch (const std::invalid_argument& e) {
    if (at_start) throw std::invalid_argument(std::string("the arm at the session's start: ") + e.what());
    log::warn("the virtual arm cannot follow E here ({}); its joint-limit and collision checks are off until the "
              "next change of the model",
              e.what());
  }
}

void VirtualSite::make_loop() {
  loop_ = std::make_unique<master::KinestheticLoop>(*world_, params_.loop);
  loop_->set_guard(arm_.get());
  if (!pushed_.empty()) {  // a change of the model while pushing carries the push over
    push_state_.pushed_object = world_->find_body(pushed_);
    loop_->modes().resume_push(push_state_);
  }
}

VirtualSite::CycleResult VirtualSite::cycle(const master::HandleSample& handle) {
  CycleResult r;
  r.step = loop_->step(handle);
  const world::StepResult& w = loop_->last_world();
  r.blocking_1 = w.blocking_1;
  r.blocking_2 = w.blocking_2;
  if (r.step.push_attach_failed && pushed_.empty()) {
    begin_push();
    r.push_started = pushed_;
  }
  if (!pushed_.empty() && world_->held().empty()) {
    r.push_ended = pushed_;
    end_push();
  }
  return r;
}

void VirtualSite::begin_push() {
  // The station loop could not attach the pushed object (the World holds the tool or a grasped
  // object): it becomes MO, the tool (and a grasped pusher) ride on E beside it, and the push
  // state carries over to the new loop.
  const filter::PushState push = loop_->modes().push();
  if (!push.active || push.pushed_object < 0) return;
  const std::string name = world_->body_name(push.pushed_object);
  pushed_ = name;
  X_EO_pushed_ = world_->X_WE().inverse() * world_->body_pose(push.pushed_object);
  push_state_ = push;
  place_staged();
  configure();
  log::debug("pushing '{}' (attached to E): {} contacts", name, world_->evaluate().contacts.size());
}

void VirtualSite::end_push() {
  // The station loop released the pushed object on a decisive pull (before that cycle's
  // motion): it stays where the World left it.
  const int b = world_->find_body(pushed_);
  set_model_pose(pushed_, b >= 0 ? world_->body_pose(b) : world_->X_WE() * X_EO_pushed_);
  log::debug("pushing '{}' ended", pushed_);
  pushed_.clear();
  place_staged();
  configure();
}

void VirtualSite::select_mode(filter::Mode mode) { loop_->modes().select(mode); }

void VirtualSite::grasp(const std::string& object) {
  const int b = world_->find_body(object);
  if (b < 0) throw std::logic_error("grasp of '" + object + "', which is not in the virtual world");
  grip_.object = object;
  grip_.X_EO = world_->X_WE().inverse() * world_->body_pose(b);
  place_staged();
  configure();
}

bool VirtualSite::release() {
  if (grip_.object.empty()) return false;
  set_model_pose(grip_.object, world_->X_WE() * grip_.X_EO);
  grip_ = Grip{};
  place_staged();
  configure();
  return true;
}

void VirtualSite::stage(const std::string& object, const Pose& X_WO) { staged_[object] = X_WO; }
void VirtualSite::unstage(const std::string& object) { staged_.erase(object); }

void VirtualSite::apply_staged() {
  place_staged();
  configure();
}

bool VirtualSite::in_contact() { return !world_->evaluate().contacts.empty(); }

void VirtualSite::roll_back(const Pose& X_WE, const Grip& grip) {
  grip_ = grip;
  pushed_.clear();  // the push restarts from its approach (the object at its sensed pose)
  place_staged();
  world_->attach(kToolName);  // so that what is MO now does not ride to X_WE
  world_->set_frame_pose(world::World::kEndEffector, X_WE);
  configure();  // which also moves the tool out of any penetration the sensed poses leave
}

void VirtualSite::edit_task(const TaskEdit& edit) {
  std::vector<std::string> bodies;
  for (std::size_t b = 0; b < world_->body_count(); ++b) bodies.push_back(world_->body_name(static_cast<int>(b)));
  std::vector<std::string> on_E;
  for (const auto* n : {&grip_.object, &pushed_}) {
    if (!n->empty()) on_E.push_back(*n);
  }
  apply_task_edit(scene_, edit, bodies, kToolName, on_E);
  if (edit.kind == TaskEdit::Kind::kSetFlags) {
    const world::Object* o = scene_.find(edit.object);
    world_->set_task_flags(o->name, o->fixed, o->movable, o->pushable);
  }
  configure();  // the lists, the arm's view of the flags and the loop's pushable objects
}

}  // namespace teleprog::session
