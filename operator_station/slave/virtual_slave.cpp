#include "operator_station/slave/virtual_slave.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace teleprog::slave {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Link frames 0..6 occupy World frames 1..7, the fingers 8 and 9 (frame 0 is E).
constexpr int kLinkFrames = 7;
constexpr int kFrameCount = kLinkFrames + 2;

Pose translation(const Vector3& p) {
  Pose X = Pose::Identity();
  X.translation() = p;
  return X;
}

world::Polyhedron to_polyhedron(const robot::ConvexPolyhedron& c) {
  try {
    return world::Polyhedron::from_mesh(c.vertices, c.faces);
  } catch (const world::PolyhedronError&) {
    return world::Polyhedron::convex_hull(c.vertices);
  }
}

SlaveStatus map_status(robot::SlaveStatus s) {
  switch (s) {
    case robot::SlaveStatus::kOk: return SlaveStatus::ok;
    case robot::SlaveStatus::kRefusedJointLimit: return SlaveStatus::refused_joint_limit;
    case robot::SlaveStatus::kRefusedWorkspace: return SlaveStatus::refused_workspace;
    case robot::SlaveStatus::kRefusedJointStep: return SlaveStatus::refused_joint_step;
    case robot::SlaveStatus::kRefusedInvalid: return SlaveStatus::refused_invalid;
  }
  return SlaveStatus::refused_invalid;
}

bool same_pair(const world::NamePair& a, const world::NamePair& b) {
  return (a.first == b.first && a.second == b.second) ||
         (a.first == b.second && a.second == b.first);
}

Pose checked_initial_X_WE(const robot::RobotModel& model, const Joints& q0, const Pose& X_6E) {
  const std::string structure = robot::check_ik_structure(model);
  if (!structure.empty()) throw std::invalid_argument("VirtualSlave: " + structure);
  if (!q0.allFinite()) throw std::invalid_argument("VirtualSlave: initial joint vector is not finite");
  if (const auto v = robot::check_joint_limits(model, q0, 1e-12)) {
    throw std::invalid_argument("VirtualSlave: initial configuration: " + v->message);
  }
  return model.X_WB * robot::flange_pose(model, q0) * X_6E;
}

Pose choose_X_6E(const SlaveParams& p) {
  if (p.X_6E) {
    if (!geometry::is_finite(*p.X_6E)) throw std::invalid_argument("VirtualSlave: X_6E is not finite");
    return *p.X_6E;
  }
  return robot::parallel_jaw_gripper(0.0, p.gripper).X_6G;
}

}  // namespace

const char* to_string(SlaveStatus s) {
  switch (s) {
    case SlaveStatus::ok: return "ok";
    case SlaveStatus::stopped_at_contact: return "stopped_at_contact";
    case SlaveStatus::refused_joint_limit: return "refused_joint_limit";
    case SlaveStatus::refused_workspace: return "refused_workspace";
    case SlaveStatus::refused_joint_step: return "refused_joint_step";
    case SlaveStatus::refused_unwanted_collision: return "refused_unwanted_collision";
    case SlaveStatus::refused_invalid: return "refused_invalid";
    case SlaveStatus::refused_grasp: return "refused_grasp";
  }
  return "?";
}

bool is_refusal(SlaveStatus s) {
  return s != SlaveStatus::ok && s != SlaveStatus::stopped_at_contact;
}

VirtualSlave::VirtualSlave(world::Scene scene, robot::RobotModel model, const Joints& q0,
                           const SlaveParams& params)
    : model_(std::move(model)),
      params_(params),
      X_6E_(choose_X_6E(params_)),
      world_(scene, params_.world, checked_initial_X_WE(model_, q0, X_6E_)),
      q_(q0) {
  model_.X_6T = X_6E_;  // E is the tool frame T (see the header)
  scene_wanted_ = scene.wanted;
  scene_unwanted_ = scene.unwanted;
  const std::string& pre = params_.name_prefix;
  for (const auto& o : scene.objects) {
    if (o.name.rfind(pre + ".", 0) == 0) {
      throw std::invalid_argument("VirtualSlave: scene object '" + o.name +
                                  "' uses the robot's name prefix '" + pre + ".'");
    }
  }
  if (!(params_.initial_opening_m >= 0 && params_.initial_opening_m <= params_.gripper.max_opening_m)) {
    throw std::invalid_argument("VirtualSlave: initial gripper opening " +
                                std::to_string(params_.initial_opening_m) + " m outside [0, " +
                                std::to_string(params_.gripper.max_opening_m) + "] m");
  }
  opening_m_ = params_.initial_opening_m;

  frame_targets(q_, opening_m_, frame_cmd_);
  const std::vector<robot::LinkGeometry> links = robot::puma_link_geometry(model_);
  for (int i = 0; i < kLinkFrames; ++i) {
    const int f = world_.add_frame(pre + ".L" + std::to_string(i), frame_cmd_[static_cast<std::size_t>(i)]);
    if (f != i + 1) throw std::logic_error("VirtualSlave: unexpected frame id");
    link_frames_.push_back(f);
  }
  finger_frame_left_ = world_.add_frame(pre + ".Fl", frame_cmd_[kLinkFrames]);
  finger_frame_right_ = world_.add_frame(pre + ".Fr", frame_cmd_[kLinkFrames + 1]);
  if (finger_frame_right_ != kFrameCount) throw std::logic_error("VirtualSlave: unexpected frame id");

  auto add_body = [&](const std::string& name, int link, int frame,
                      const std::vector<robot::ConvexPolyhedron>& parts) {
    if (parts.empty()) return;
    RobotBody b;
    b.name = name;
    b.link = link;
    b.frame = frame;
    for (const auto& p : parts) b.pieces.push_back(to_polyhedron(p));
    world_.add_moving_body(b.name, frame, Pose::Identity(), b.pieces);
    b.body = world_.find_body(b.name);
    bodies_.push_back(std::move(b));
  };
  for (const auto& lg : links) {
    add_body(pre + ".link" + std::to_string(lg.link), lg.link, link_frames_[static_cast<std::size_t>(lg.link)],
             lg.parts);
  }
  const robot::GripperGeometry closed = robot::parallel_jaw_gripper(0.0, params_.gripper);
  add_body(pre + ".palm", -1, link_frames_[6], {closed.palm});
  add_body(pre + ".finger_left", -1, finger_frame_left_, {closed.finger_left});
  add_body(pre + ".finger_right", -1, finger_frame_right_, {closed.finger_right});
  if (const auto p = self_collision()) {
    throw std::invalid_argument("VirtualSlave: initial configuration: " + describe_self_collision(*p));
  }
  use_default_monitoring();
  evaluate();
}

// ---- kinematics -----------------------------------------------------------------------------

Pose VirtualSlave::finger_offset(double opening_m, bool left) const {
  return translation(Vector3(0, (left ? 0.5 : -0.5) * opening_m, 0));
}

void VirtualSlave::frame_targets(const Joints& q, double opening_m, std::vector<Pose>& out) const {
  out.resize(kFrameCount);
  const robot::FkResult fk = robot::forward_kinematics(model_, q);
  out[0] = model_.X_WB;
  for (int i = 0; i < robot::kJointCount; ++i) {
    out[static_cast<std::size_t>(i) + 1] = model_.X_WB * fk.X_BL[static_cast<std::size_t>(i)];
  }
  const Pose X_W6 = out[6];
  out[kLinkFrames] = X_W6 * finger_offset(opening_m, true);
  out[kLinkFrames + 1] = X_W6 * finger_offset(opening_m, false);
}

Pose VirtualSlave::fk_X_WE(const Joints& q) const {
  return model_.X_WB * robot::flange_pose(model_, q) * X_6E_;
}

std::optional<Joints> VirtualSlave::ik(const Pose& X_WE, const std::string& branch) const {
  robot::IkOptions o;
  o.branch = branch;
  const robot::IkResult r =
      robot::inverse_kinematics(model_, model_.X_WB.inverse() * X_WE * X_6E_.inverse(), o);
  for (const auto& s : r.solutions) {
    if (s.within_limits) return s.q;
  }
  return std::nullopt;
}

void VirtualSlave::place(const Joints& q) {
  frame_targets(q, opening_m_, frame_cmd_);
  for (int k = 0; k < kFrameCount; ++k) world_.set_frame_pose(k + 1, frame_cmd_[static_cast<std::size_t>(k)]);
  world_.set_frame_pose(world::World::kEndEffector, frame_cmd_[6] * X_6E_);
  q_ = q;
}

// ---- results ----------------------------------------------------------------------------------

bool VirtualSlave::is_robot_body(const std::string& name) const {
  return std::any_of(bodies_.begin(), bodies_.end(), [&](const RobotBody& b) { return b.name == name; });
}

std::string VirtualSlave::link_label(const std::string& body_name, int* link) const {
  *link = -1;
  for (const auto& b : bodies_) {
    if (b.name == body_name) {
      *link = b.link;
      return b.link >= 0 ? "link " + std::to_string(b.link) + " (" + b.name + ")" : b.name;
    }
  }
  return body_name;
}

const SlaveResult& VirtualSlave::from_world(const world::StepResult& r, SlaveStatus ok_status) {
  result_.status = ok_status;
  result_.message.clear();
  result_.violation.reset();
  result_.alert.reset();
  result_.fraction = r.fraction;
  result_.X_WE = world_.X_WE();
  result_.q = q_;
  result_.branch = robot::branch_of(model_, q_);
  result_.contacts = r.contacts;
  result_.constraints = r.constraints;
  result_.blocking_1 = r.blocking_1;
  result_.blocking_2 = r.blocking_2;
  result_.min_distance_m = r.min_distance_m;
  result_.penetration = r.penetration;
  result_.realigned = r.realigned;
  result_.distance_queries = r.distance_queries;
  if (r.status == world::StepStatus::refused_unwanted_collision) {
    CollisionAlert a;
    a.object_1 = r.blocking_1;
    a.object_2 = r.blocking_2;
    if (!is_robot_body(a.object_1) && is_robot_body(a.object_2)) {
      std::swap(a.object_1, a.object_2);  // a held object against the arm: name the arm first
    }
    int link_2 = -1;
    a.message = "unwanted collision: " + link_label(a.object_1, &a.link) + " would hit " +
                (is_robot_body(a.object_2) ? link_label(a.object_2, &link_2) : "'" + a.object_2 + "'");
    result_.status = SlaveStatus::refused_unwanted_collision;
    result_.message = a.message;
    result_.fraction = 0.0;
    result_.alert = std::move(a);
  } else if (r.status == world::StepStatus::invalid_command) {
    result_.status = SlaveStatus::refused_invalid;
    result_.message = "invalid (non-finite) command";
    result_.fraction = 0.0;
  } else if (r.status == world::StepStatus::stopped_at_contact &&
             ok_status == SlaveStatus::ok) {
    result_.status = SlaveStatus::stopped_at_contact;
  }
  return result_;
}

const SlaveResult& VirtualSlave::refuse(SlaveStatus status, std::string message) {
  // Nothing moved: the contacts of the previous result still describe the current state.
  result_.status = status;
  result_.message = std::move(message);
  result_.alert.reset();
  result_.violation.reset();
  result_.fraction = 0.0;
  result_.X_WE = world_.X_WE();
  result_.q = q_;
  result_.branch = robot::branch_of(model_, q_);
  result_.realigned = false;
  result_.distance_queries = 0;
  return result_;
}

const SlaveResult& VirtualSlave::evaluate() {
  return from_world(world_.evaluate(), SlaveStatus::ok);
}

const SlaveResult& VirtualSlave::set_joints(const Joints& q) {
  if (!q.allFinite()) throw std::invalid_argument("set_joints: joint vector is not finite");
  if (const auto v = robot::check_joint_limits(model_, q, 1e-12)) {
    throw std::invalid_argument("set_joints: " + v->message);
  }
  const Joints q_before = q_;
  place(q);
  if (const auto p = self_collision()) {
    const std::string why = describe_self_collision(*p);
    place(q_before);
    throw std::invalid_argument("set_joints: " + why);
  }
  return evaluate();
}

// ---- stepping ---------------------------------------------------------------------------------

const SlaveResult& VirtualSlave::step(const geometry::Displacement& delta_E) {
  return step(geometry::apply(world_.X_WE(), delta_E));
}

const SlaveResult& VirtualSlave::step(const Pose& X_WE_cmd) {
  if (!geometry::is_finite(X_WE_cmd)) return refuse(SlaveStatus::refused_invalid, "commanded pose is not finite");
  const Pose X_B6 = model_.X_WB.inverse() * X_WE_cmd * X_6E_.inverse();
  const robot::SlaveStepResult ik = robot::slave_step(model_, q_, X_B6, params_.ik);
  if (!ik.ok()) {
    const SlaveResult& r = refuse(map_status(ik.status), ik.message);
    result_.violation = ik.violation;
    return r;
  }
  const Joints q_before = q_;
  const Pose X_WE_before = world_.X_WE();
  frame_targets(ik.q, opening_m_, frame_cmd_);
  const world::StepResult& r = world_.step(frame_cmd_[6] * X_6E_, frame_cmd_);
  log_queries(true);
  if (r.status == world::StepStatus::refused_unwanted_collision ||
      r.status == world::StepStatus::invalid_command) {
    return from_world(r, SlaveStatus::ok);
  }
  if (r.fraction >= 1.0 && !r.realigned) {
    q_ = ik.q;
    return from_world(r, SlaveStatus::ok);
  }
  return consistent_after_world(r, ik.q, q_before, X_WE_before);
}

// The World stopped at a fraction t (or realigned E): it moved every frame along its own screw,
// which leaves links 1-5 slightly off the arm's configuration for the achieved E (and §5.5
// realignment turns E alone, not the arm). Solve IK for the achieved E on the current branch, put
// every frame at FK of that q and certify the result. When the certified configuration violates
// an envelope after a realignment, the step is redone without realignment; if it still does, the
// motion is refused (the state before the step is restored).
const SlaveResult& VirtualSlave::consistent_after_world(const world::StepResult& r,
                                                        const Joints& q_cmd,
                                                        const Joints& q_before,
                                                        const Pose& X_WE_before) {
  auto revert = [&]() {
    place(q_before);
    world_.set_frame_pose(world::World::kEndEffector, X_WE_before);
    world_.evaluate();
  };
  const world::StepResult* step = &r;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const double fraction = step->fraction;
    const bool realigned = step->realigned;
    const std::string b1 = step->blocking_1, b2 = step->blocking_2;
    const int queries = step->distance_queries;
    const Pose X_WE_t = world_.X_WE();
    const robot::SlaveStepResult ik = robot::slave_step(
        model_, q_before, model_.X_WB.inverse() * X_WE_t * X_6E_.inverse(), params_.ik);
    if (!ik.ok()) {
      revert();
      return refuse(SlaveStatus::refused_invalid,
                    "no consistent arm configuration for the achieved pose: " + ik.message);
    }
    frame_targets(ik.q, opening_m_, frame_cmd_);
    const world::StepResult& ev = world_.relocate(frame_cmd_[6] * X_6E_, frame_cmd_);
    q_ = ik.q;
    log_queries(false);
    if (!ev.penetration) {
      from_world(ev, SlaveStatus::ok);
      result_.status = fraction < 1.0 ? SlaveStatus::stopped_at_contact : SlaveStatus::ok;
      result_.fraction = fraction;
      result_.realigned = realigned;
      result_.blocking_1 = b1;
      result_.blocking_2 = b2;
      result_.distance_queries += queries;
      return result_;
    }
    revert();
    if (!realigned || attempt > 0) break;
    // Redo the step without the §5.5 realignment.
    frame_targets(q_cmd, opening_m_, frame_cmd_);
    world_.set_realign(false);
    step = &world_.step(frame_cmd_[6] * X_6E_, frame_cmd_);
    log_queries(false);
    world_.set_realign(params_.world.realign);
    if (step->status == world::StepStatus::refused_unwanted_collision ||
        step->status == world::StepStatus::invalid_command) {
      return from_world(*step, SlaveStatus::ok);
    }
    if (step->fraction >= 1.0) {
      q_ = q_cmd;
      return from_world(*step, SlaveStatus::ok);
    }
  }
  return refuse(SlaveStatus::refused_invalid,
                "the arm configuration of the achieved pose violates a collision envelope");
}

// ---- gripper ----------------------------------------------------------------------------------

const SlaveResult& VirtualSlave::set_opening(double opening_m) {
  if (!(opening_m >= 0 && opening_m <= params_.gripper.max_opening_m)) {
    throw std::invalid_argument("set_opening: gripper opening " + std::to_string(opening_m) +
                                " m outside [0, " + std::to_string(params_.gripper.max_opening_m) +
                                "] m");
  }
  const double before = opening_m_;
  frame_targets(q_, opening_m, frame_cmd_);
  const world::StepResult& r = world_.step(world_.X_WE(), frame_cmd_);
  if (r.status == world::StepStatus::ok || r.status == world::StepStatus::stopped_at_contact) {
    // Pure translation of each finger frame: the gap changes linearly with t.
    opening_m_ = r.fraction >= 1.0 ? opening_m : before + r.fraction * (opening_m - before);
  }
  return from_world(r, SlaveStatus::ok);
}

const SlaveResult& VirtualSlave::grasp(const std::string& name) {
  const world::Object* o = world_.scene().find(name);
  if (o == nullptr || world_.find_body(name) < 0) {
    return refuse(SlaveStatus::refused_grasp, "grasp: unknown object '" + name + "'");
  }
  if (o->fixed) return refuse(SlaveStatus::refused_grasp, "grasp: '" + name + "' is fixed");
  if (held() == name) return evaluate();
  if (!held().empty()) {
    return refuse(SlaveStatus::refused_grasp, "grasp: already holding '" + held() + "'");
  }
  const double before = opening_m_;
  const SlaveResult& r = set_opening(0.0);
  if (r.status == SlaveStatus::refused_unwanted_collision) return r;
  const bool finger = r.blocking_1 == params_.name_prefix + ".finger_left" ||
                      r.blocking_1 == params_.name_prefix + ".finger_right";
  if (r.status == SlaveStatus::stopped_at_contact && finger && r.blocking_2 == name) {
    world_.grasp(name);
    const std::string which = r.blocking_1;
    evaluate();
    result_.message = "grasped '" + name + "' (" + which + " touching, opening " +
                      std::to_string(opening_m_) + " m)";
    return result_;
  }
  const std::string why = r.status == SlaveStatus::stopped_at_contact
                              ? "the fingers touched '" + r.blocking_2 + "' (" + r.blocking_1 +
                                    ") before '" + name + "'"
                              : "nothing between the fingers (is '" + name +
                                    "' between them and monitored as wanted?)";
  set_opening(before);
  return refuse(SlaveStatus::refused_grasp, "grasp: " + why);
}

void VirtualSlave::attach(const std::string& name) {
  world_.grasp(name);
  evaluate();
}

const SlaveResult& VirtualSlave::release() {
  world_.release();
  return set_opening(params_.initial_opening_m);
}

// ---- monitoring -------------------------------------------------------------------------------

void VirtualSlave::use_default_monitoring() {
  std::vector<world::NamePair> wanted, unwanted;
  const auto& objects = world_.scene().objects;

  for (const auto& b : bodies_) {
    for (const auto& o : objects) {
      const bool gripper_may_touch = b.link < 0 && !o.fixed;
      (gripper_may_touch ? wanted : unwanted).push_back({b.name, o.name});
    }
  }
  for (const auto& p : self_collision_pairs()) unwanted.push_back(p);
  const bool scene_lists = !scene_wanted_.empty() || !scene_unwanted_.empty();
  if (!scene_lists) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      for (std::size_t j = 0; j < objects.size(); ++j) {
        if (i == j || objects[i].fixed) continue;
        if (!objects[j].fixed && j < i) continue;  // both movable: listed once
        wanted.push_back({objects[i].name, objects[j].name});
      }
    }
  }
  auto merge = [&](const std::vector<world::NamePair>& from, std::vector<world::NamePair>& into) {
    for (const auto& p : from) {
      if (is_robot_body(p.first) || is_robot_body(p.second)) {
        auto drop = [&](std::vector<world::NamePair>& l) {
          l.erase(std::remove_if(l.begin(), l.end(), [&](const world::NamePair& q) { return same_pair(p, q); }),
                  l.end());
        };
        drop(wanted);
        drop(unwanted);
      }
      into.push_back(p);
    }
  };
  merge(scene_wanted_, wanted);
  merge(scene_unwanted_, unwanted);
  set_monitoring(wanted, unwanted);
}

void VirtualSlave::set_monitoring(const std::vector<world::NamePair>& wanted,
                                  const std::vector<world::NamePair>& unwanted) {
  world_.set_monitoring(wanted, unwanted);
  wanted_ = wanted;
  unwanted_ = unwanted;
}

void VirtualSlave::record_queries(bool on) {
  recorder_ = on ? std::make_unique<world::QueryRecorder>() : nullptr;
  world_.set_query_recorder(recorder_.get());
  queries_.clear();
}

void VirtualSlave::log_queries(bool clear) {
  if (!recorder_) return;
  if (clear) queries_.clear();
  queries_.insert(queries_.end(), recorder_->last().begin(), recorder_->last().end());
}

// ---- inspection -------------------------------------------------------------------------------

std::vector<world::NamePair> VirtualSlave::self_collision_pairs() const {
  // Chain position: links 0..6, the gripper parts after link 6.
  auto order = [](const RobotBody& b) { return b.link >= 0 ? b.link : 7; };
  std::vector<world::NamePair> pairs;
  for (const auto& a : bodies_) {
    for (const auto& b : bodies_) {
      const int la = order(a), lb = order(b);
      if (la >= lb) continue;
      const bool base_vs_far = la <= 2 && lb >= 3 && !(la == 2 && lb == 3);
      const bool forearm_vs_hand = la == 3 && lb >= 6;
      if (base_vs_far || forearm_vs_hand) pairs.push_back({a.name, b.name});
    }
  }
  return pairs;
}

std::optional<world::NamePair> VirtualSlave::self_collision() const {
  auto find = [&](const std::string& n) -> const RobotBody& {
    return *std::find_if(bodies_.begin(), bodies_.end(), [&](const RobotBody& b) { return b.name == n; });
  };
  for (const auto& p : self_collision_pairs()) {
    const RobotBody& a = find(p.first);
    const RobotBody& b = find(p.second);
    const Pose X_WA = world_.frame_pose(a.frame), X_WB = world_.frame_pose(b.frame);
    for (const auto& pa : a.pieces) {
      for (const auto& pb : b.pieces) {
        if (world::exact_convex_distance(pa, X_WA, pb, X_WB).distance_m <= params_.world.unwanted_epsilon_m) {
          return p;
        }
      }
    }
  }
  return std::nullopt;
}

std::string VirtualSlave::describe_self_collision(const world::NamePair& p) const {
  int link = -1;
  return link_label(p.first, &link) + " overlaps " + link_label(p.second, &link);
}

std::vector<Clearance> VirtualSlave::clearances() const {
  std::vector<Clearance> out;
  for (const auto& b : bodies_) {
    Clearance best;
    best.robot_body = b.name;
    best.distance_m = kInf;
    const Pose X_WF = world_.frame_pose(b.frame);
    for (const auto& o : world_.scene().objects) {
      if (o.name == held()) continue;
      const Pose X_WO = world_.body_pose(world_.find_body(o.name));  // where it is now
      for (const auto& pa : b.pieces) {
        for (const auto& pb : o.pieces) {
          const double lb = (X_WF * pa.sphere_center_O() - X_WO * pb.sphere_center_O()).norm() -
                            pa.sphere_radius_m() - pb.sphere_radius_m();
          if (lb >= best.distance_m) continue;
          const world::ExactDistance d = world::exact_convex_distance(pa, X_WF, pb, X_WO);
          if (d.distance_m < best.distance_m || (d.overlapping && !best.overlapping)) {
            best.distance_m = d.distance_m;
            best.overlapping = d.overlapping;
            best.object = o.name;
          }
        }
      }
    }
    out.push_back(best);
  }
  return out;
}

}  // namespace teleprog::slave
