#include "operator_station/app/live_session.h"

#include "operator_station/app/arm_guard.h"

#include "common/log/log.h"
#include "common/robot/geometry.h"
#include "common/robot/kinematics.h"
#include "operator_station/master/loop_config.h"
#include "operator_station/operator/plan.h"
#include "operator_station/world/scene.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace teleprog::station {
namespace {

// Farthest the virtual tool is moved out of a penetration left by sensed poses [m].
constexpr double kMaxSeparation_m = 0.005;

using geometry::Pose;
using geometry::Vector3;

geometry::Pose to_pose(const transport::PoseValue& v) {
  const Eigen::Quaterniond q(v.q_wxyz[0], v.q_wxyz[1], v.q_wxyz[2], v.q_wxyz[3]);
  return geometry::make_pose(q.normalized().toRotationMatrix(), Vector3(v.p_m[0], v.p_m[1], v.p_m[2]));
}

cmdgen::MotionMode motion_mode(filter::Mode m) {
  switch (m) {
    case filter::Mode::free_general: return cmdgen::MotionMode::kFree;
    case filter::Mode::free_freeze_position: return cmdgen::MotionMode::kFreeFrozenPosition;
    case filter::Mode::free_freeze_orientation: return cmdgen::MotionMode::kFreeFrozenOrientation;
    case filter::Mode::freeze: return cmdgen::MotionMode::kFreeze;
    case filter::Mode::slide: return cmdgen::MotionMode::kSlide;
    case filter::Mode::pivot: return cmdgen::MotionMode::kPivot;
    case filter::Mode::push: return cmdgen::MotionMode::kPush;
    case filter::Mode::push_align: return cmdgen::MotionMode::kPivot;
  }
  return cmdgen::MotionMode::kFree;
}

/// A contact in W re-expressed in B (points moved, directions rotated).
world::Contact to_base(const world::Contact& c, const Pose& X_BW) {
  world::Contact b = c;
  const auto R = X_BW.linear();
  b.p_W = X_BW * c.p_W;
  b.c1_W = X_BW * c.c1_W;
  b.c2_W = X_BW * c.c2_W;
  b.pivot_W = X_BW * c.pivot_W;
  b.n_W = R * c.n_W;
  b.e_W = R * c.e_W;
  for (int i = 0; i < c.patch_W.size; ++i) {
    b.patch_W.corners[static_cast<std::size_t>(i)] = X_BW * c.patch_W.corners[static_cast<std::size_t>(i)];
  }
  return b;
}

scripted::Plan plan_of(const scenario::Scenario& s) {
  if (!s.plan) throw std::invalid_argument(s.source + ": the scenario has no plan: section");
  return scripted::load_plan(*s.plan);
}

master::LoopParams loop_params_for(const scenario::Scenario& s, double loop_rate_hz) {
  if (!(loop_rate_hz > 0) || !std::isfinite(loop_rate_hz)) {
    throw std::invalid_argument("LiveSessionConfig.loop_rate_hz: must be finite and > 0, got " +
                                std::to_string(loop_rate_hz));
  }
  master::LoopParams p;
  const double input_hz = s.plan ? scripted::load_plan(*s.plan).op.input_rate_hz : 30.0;
  p.period_s = 1.0 / std::max(loop_rate_hz, input_hz);
  // A device workspace with room for the plan's motions (the scripted operator does not
  // reindex) and a wide twist range.
  p.device.half_extents_m = Vector3(0.6, 0.6, 0.6);
  p.device.max_twist_rad = 2.0;
  // The scenario's station: section (docs/station_params.md) overrides any of these.
  return s.station ? master::load_loop_params(*s.station, p) : p;
}

world::Scene scene_of(const scenario::Scenario& s) {
  if (s.source.empty()) throw std::invalid_argument("the scenario has no source file to read its scene from");
  world::Scene scene = world::load_scene_file(s.source);
  if (scene.find(kToolName) != nullptr) {
    throw std::invalid_argument(s.source + ": scene object name '" + kToolName +
                                "' is reserved for the live session's tool");
  }
  return scene;
}

// The arm at the session's start (the workcell runner's default when the scenario gives none).
robot::Joints start_configuration(const scenario::Scenario& s) {
  const auto& model = s.robot.model;
  if (s.robot.initial_given) return s.robot.q0;
  return robot::default_start_configuration(model);
}

}  // namespace

geometry::Pose LiveSession::initial_X_WE(const scenario::Scenario& s) {
  const auto& model = s.robot.model;
  if (s.robot.initial_given) return model.X_WB * robot::flange_pose(model, s.robot.q0);
  return robot::default_start_X_W6(model);
}

world::Object LiveSession::tool_object(double opening_m, const geometry::Pose& X_WE) {
  const robot::GripperGeometry g = robot::parallel_jaw_gripper(opening_m);
  Vector3 lo = Vector3::Constant(1e9), hi = Vector3::Constant(-1e9);
  for (const auto* f : {&g.finger_left, &g.finger_right}) {
    for (const auto& v : f->vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  }
  const Vector3 centre_E = 0.5 * (lo + hi);
  world::Object o;
  o.name = kToolName;
  o.X_WO = X_WE * geometry::make_pose(geometry::Matrix3::Identity(), centre_E);
  o.shape = world::Polyhedron::box(hi - lo);
  for (const auto* f : {&g.finger_left, &g.finger_right}) {
    std::vector<Vector3> v_T;
    for (const auto& v : f->vertices) v_T.push_back(v - centre_E);
    o.pieces.push_back(world::Polyhedron::convex_hull(v_T));
  }
  o.fixed = false;
  o.movable = true;
  return o;
}

LiveSession::~LiveSession() = default;

LiveSession::LiveSession(const scenario::Scenario& scenario, LiveSessionConfig config)
    : config_(std::move(config)),
      X_WB_(scenario.robot.model.X_WB),
      scene_(scene_of(scenario)),
      gripper_opening_m_(scenario.robot.gripper_opening_m.value_or(0.06)),
      loop_params_(loop_params_for(scenario, config_.loop_rate_hz)),
      model_(scenario.robot.model),
      q_start_(start_configuration(scenario)),
      q_arm_(q_start_),
      op_(plan_of(scenario), loop_params_),
      gen_(config_.generator),
      supervisor_(config_.supervisor) {
  if (config_.max_recoveries < 0) {
    throw std::invalid_argument("LiveSessionConfig.max_recoveries: must be >= 0, got " +
                                std::to_string(config_.max_recoveries));
  }
  world::Scene with_tool = scene_;
  with_tool.objects.push_back(tool_object(gripper_opening_m_, initial_X_WE(scenario)));
  scripted::check_plan(op_.plan(), with_tool);
  rebuild_world(initial_X_WE(scenario), true);
}

void LiveSession::rebuild_world(geometry::Pose X_WE, bool at_start) {
  // What rides on E as MO: the pushed object while pushing (§6.4: rigidly attached), else the
  // grasped one, else the tool itself. A grasped object that pushes rides on E as well.
  const std::string& attached = !pushed_.empty() ? pushed_ : held_;
  const Pose& X_EO_attached = !pushed_.empty() ? X_EO_pushed_ : X_EO_held_;
  const bool held_rides = !pushed_.empty() && !held_.empty();
  for (auto it = pending_updates_.begin(); it != pending_updates_.end(); it = pending_updates_.erase(it)) {
    if (it->first == attached || it->first == held_) continue;  // they move with E
    for (auto& o : scene_.objects) {
      if (o.name == it->first) o.X_WO = it->second;
    }
  }
  world::Scene scene = scene_;
  const world::Object tool = tool_object(gripper_opening_m_, X_WE);
  if (attached.empty()) scene.objects.push_back(tool);
  std::vector<world::Polyhedron> held_pieces;
  if (held_rides) {
    for (auto it = scene.objects.begin(); it != scene.objects.end(); ++it) {
      if (it->name == held_) {
        held_pieces = it->pieces;
        scene.objects.erase(it);
        break;
      }
    }
  }
  for (auto& o : scene.objects) {
    if (o.name == attached) o.X_WO = X_WE * X_EO_attached;
  }
  loop_.reset();  // it refers to the old world
  world_ = std::make_unique<world::World>(std::move(scene), config_.world, X_WE);
  if (attached.empty()) {
    world_->grasp(kToolName);
  } else {
    // The fingers ride on E by the attached object; they must not touch the environment
    // (default monitoring: unwanted), the attached object's contacts are the wanted ones.
    world_->add_moving_body(kToolName, world::World::kEndEffector, X_WE.inverse() * tool.X_WO,
                            tool.pieces);
    world_->grasp(attached);
  }
  if (held_rides) {
    // The grasped object pushes: it rides on E too, and its contacts are wanted like the
    // pushed object's; only the fingers must keep clear.
    world_->add_moving_body(held_, world::World::kEndEffector, X_EO_held_, held_pieces);
    std::vector<world::NamePair> wanted, unwanted;
    for (std::size_t b = 0; b < world_->body_count(); ++b) {
      const std::string& name = world_->body_name(static_cast<int>(b));
      if (name == attached || name == held_ || name == kToolName) continue;
      wanted.emplace_back(attached, name);
      wanted.emplace_back(held_, name);
      unwanted.emplace_back(kToolName, name);
    }
    world_->set_monitoring(wanted, unwanted);
  }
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

void LiveSession::rebuild_arm(bool at_start) {
  const Pose X_WE = world_->X_WE();
  // Where it is when its flange is at E (every rebuild but a rollback), else the configuration
  // for E on its branch.
  if (arm_) q_arm_ = arm_->q();
  const robot::Joints q_near = q_arm_;  // the arm's last configuration (the start's at first)
  std::optional<robot::Joints> q;
  if ((model_.X_WB * robot::flange_pose(model_, q_near)).isApprox(X_WE, 1e-12)) {
    q = q_near;
  } else {
    q = robot::configuration_within_limits(model_, X_WE, q_near);
  }
  arm_.reset();
  world::Scene scene = scene_;
  ArmGuardOptions o;
  o.world = config_.world;
  o.opening_m = gripper_opening_m_;
  o.held = held_;
  if (!pushed_.empty()) o.ignored.push_back(pushed_);
  for (auto& obj : scene.objects) {
    if (obj.name == held_) obj.X_WO = X_WE * X_EO_held_;
  }
  try {
    if (!q) throw std::invalid_argument("no joint configuration within the limits puts the flange at " + geometry::to_string(X_WE));
    arm_ = std::make_unique<ArmGuard>(scene, model_, *q, o);
  } catch (const std::invalid_argument& e) {
    if (at_start) throw std::invalid_argument(std::string("the arm at the session's start: ") + e.what());
    log::warn("the virtual arm cannot follow E here ({}); its joint-limit and collision checks are off until the "
              "next rebuild of the model", e.what());
  }
}

void LiveSession::make_loop() {
  loop_ = std::make_unique<master::KinestheticLoop>(*world_, loop_params_);
  loop_->set_guard(arm_.get());
  if (!pushed_.empty()) {  // a rebuild while pushing carries the push over
    push_state_.pushed_object = world_->find_body(pushed_);
    loop_->modes().resume_push(push_state_);
  }
}

void LiveSession::begin_push() {
  // The station loop could not attach the pushed object (the World holds the tool or a grasped
  // object): rebuild the World with it attached, the tool (and a grasped pusher) riding on E,
  // and carry the push state over.
  filter::PushState push = loop_->modes().push();
  if (!push.active || push.pushed_object < 0) return;
  const std::string name = world_->body_name(push.pushed_object);
  const Pose X_WE = world_->X_WE();
  pushed_ = name;
  X_EO_pushed_ = X_WE.inverse() * world_->body_pose(push.pushed_object);
  moved_from_seq_[pushed_] = next_seq();
  push_state_ = push;
  rebuild_world(X_WE);
  log::debug("pushing '{}' (attached to E): {} contacts", name, world_->evaluate().contacts.size());
}

void LiveSession::end_push() {
  // The station loop released the pushed object on a decisive pull (before that cycle's
  // motion): it stays where the World left it.
  const int b = world_->find_body(pushed_);
  const Pose X_WO = b >= 0 ? world_->body_pose(b) : world_->X_WE() * X_EO_pushed_;
  for (auto& o : scene_.objects) {
    if (o.name == pushed_) o.X_WO = X_WO;
  }
  log::debug("pushing '{}' ended", pushed_);
  moved_from_seq_[pushed_] = next_seq();
  pushed_.clear();
  rebuild_world(world_->X_WE());
}

void LiveSession::apply_events(const scripted::OperatorOutput& out) {
  scripted::OperatorOutput rest;
  for (const auto& e : out.events) {
    if (e.kind == scripted::EventKind::grasp) {
      const int b = world_->find_body(e.object);
      if (b < 0) throw std::logic_error("grasp of '" + e.object + "', which check_plan accepted, is not in the world");
      held_ = e.object;
      X_EO_held_ = world_->X_WE().inverse() * world_->body_pose(b);
      moved_from_seq_[held_] = next_seq();
      rebuild_world(world_->X_WE());
    } else if (e.kind == scripted::EventKind::release) {
      if (held_.empty()) continue;
      const Pose X_WO = world_->X_WE() * X_EO_held_;
      for (auto& o : scene_.objects) {
        if (o.name == held_) o.X_WO = X_WO;
      }
      moved_from_seq_[held_] = next_seq();  // sensed before the release runs: where it no longer is
      held_.clear();
      rebuild_world(world_->X_WE());
    } else {
      rest.events.push_back(e);
    }
  }
  scripted::apply_events(rest, *loop_, *world_);
}

int LiveSession::step_at(double t_s) const {
  int step = 0;
  for (const auto& [t, s] : sample_steps_) {
    if (t > t_s + 1e-9) break;
    step = s;
  }
  return step;
}

std::uint64_t LiveSession::next_seq() const {
  return supervisor_.commands().empty() ? 1 : supervisor_.commands().back().seq + 1;
}

void LiveSession::submit(cmdgen::GeneratedStream stream, double now_s) {
  const std::uint64_t first_seq = next_seq();
  const std::uint64_t id = supervisor_.submit(stream.commands, now_s);
  if (id != 0) {
    stream_step_[id] = step_at(stream.t_end_s);
    if (sink_) sink_(id, first_seq, stream.commands);
  }
  streams_.push_back(std::move(stream));
}

void LiveSession::trace_contacts(double t_s, const world::StepResult& w) {
  if (!log::debug_enabled()) return;  // the trace builds strings: not in every cycle for nothing
  std::string now;
  for (const auto& c : w.contacts) {
    now += " " + world_->body_name(c.f1.object) + "/" + world_->body_name(c.f2.object) + ":" + world::to_string(c.type) +
           fmt::format(" n ({:.2f}, {:.2f}, {:.2f})", c.n_W.x(), c.n_W.y(), c.n_W.z());
  }
  if (w.status == world::StepStatus::refused_unwanted_collision) now += " refused(" + w.blocking_1 + "/" + w.blocking_2 + ")";
  if (w.status == world::StepStatus::refused_kinematics) now += " refused(arm kinematics)";
  if (now == traced_contacts_) return;
  traced_contacts_ = now;
  const Vector3 p = world_->X_WE().translation();
  log::debug("t {:.3f} s, plan step {}, E at ({:.5f}, {:.5f}, {:.5f}): contacts{}", t_s, op_.current_step(), p.x(),
             p.y(), p.z(), now.empty() ? " none" : now);
}

void LiveSession::note_refusal(double t_s, const master::LoopStep& ls) {
  const world::StepResult& w = loop_->last_world();
  const bool collision = ls.world_status == world::StepStatus::refused_unwanted_collision;
  const bool kinematics = ls.world_status == world::StepStatus::refused_kinematics;
  if ((collision || kinematics) && !refusing_) {
    collision ? ++unwanted_collisions_ : ++arm_refusals_;
    refusal_ = !ls.guard.accepted ? ls.guard.message
                                  : "unwanted collision: '" + w.blocking_1 + "' would hit '" + w.blocking_2 + "'";
    log::warn("t {:.3f} s, plan step {}: motion refused, master frozen: {}", t_s, op_.current_step(), refusal_);
  }
  refusing_ = collision || kinematics;
  if (!refusing_) refusal_.clear();
}

void LiveSession::cycle(double t_s) {
  // Sensed poses are applied where they cannot break a contact of the virtual tool.
  if (!pending_updates_.empty() && loop_->last_world().contacts.empty()) rebuild_world(world_->X_WE());

  const scripted::OperatorOutput& out = op_.step(*world_, loop_->last_world(), loop_->modes().mode());
  held_at_step_.emplace(op_.current_step(), std::make_pair(held_, X_EO_held_));  // before its events
  apply_events(out);
  const master::LoopStep ls = loop_->step(out.sample);  // a copy: begin/end_push rebuild the loop
  note_refusal(t_s, ls);  // before a push rebuilds the loop (its world step is this cycle's)
  if (ls.push_attach_failed && pushed_.empty()) begin_push();
  if (!pushed_.empty() && world_->held().empty()) end_push();
  const world::StepResult& w = loop_->last_world();
  max_penetration_m_ = std::max(max_penetration_m_, -w.min_distance_m);
  trace_contacts(t_s, w);

  const Pose X_BW = X_WB_.inverse();
  cmdgen::Sample s;
  s.t_s = t_s;
  s.X_WE = X_BW * world_->X_WE();
  s.mode = motion_mode(ls.mode);
  s.contacts.reserve(w.contacts.size());
  for (const auto& c : w.contacts) s.contacts.push_back(to_base(c, X_BW));
  if (s.mode == cmdgen::MotionMode::kPush) {
    const filter::PushState& push = loop_->modes().push();
    const Vector3 p_W = world_->X_WE() * push.p_EoC_E;  // the pushing contact, riding with E
    s.push = cmdgen::PushContact{X_BW * p_W, X_BW.linear() * push.n_p_W};
  }
  for (const auto& e : out.events) {
    if (e.kind == scripted::EventKind::grasp) {
      s.gripper = cmdgen::GripperEvent{cmdgen::GripperEvent::Kind::kGrasp, e.object + ".side1", e.object + ".side2"};
    } else if (e.kind == scripted::EventKind::release) {
      s.gripper = cmdgen::GripperEvent{cmdgen::GripperEvent::Kind::kRelease, "", ""};
    } else if (e.kind == scripted::EventKind::insert) {
      cmdgen::InsertRequest r;
      r.peg = world_->held() + ".tip";
      r.hole = e.insert.hole;
      r.axis_W = X_BW.linear() * -Vector3::UnitZ();
      r.depth_m = e.insert.depth_m;
      r.clearance_m = std::max(e.insert.clearance_m, 1e-5);  // the generator needs > 0
      s.insert = r;
    }
  }
  sample_steps_.emplace_back(t_s, std::min(op_.current_step(), static_cast<int>(op_.plan().steps.size()) - 1));
  last_sample_s_ = t_s;
  for (auto& g : gen_.step(s)) submit(std::move(g), t_s);

  if (op_.failed()) {
    failure_ = "the operator's plan failed in the virtual world: " + op_.failure();
    if (!refusal_.empty()) *failure_ += " (its last motions were refused: " + refusal_ + ")";
    return;
  }
  if (op_.done()) {
    if (auto g = gen_.flush()) submit(std::move(*g), t_s);
    plan_done_s_ = t_s;
    state_ = State::kFinished;
  }
}

std::vector<transport::Message> LiveSession::step(double now_s) {
  std::vector<transport::Message> out;
  if (start_s_ < 0) {
    start_s_ = now_s;
    t_loop_s_ = now_s;
  }
  if (!failure_) {
    if (auto e = supervisor_.take_error()) begin_recovery(*e, now_s, out);
  }
  if (!failure_ && state_ == State::kAwaitingEnvironment) {
    if (env_request_s_ < 0) {
      finish_recovery(now_s, out);
    } else if (now_s - env_request_s_ > config_.environment_timeout_s) {
      transport::OperatorControl c;
      c.header = {config_.supervisor.source, 0, now_s};
      c.kind = transport::OperatorControl::Kind::kRequestEnvironment;
      c.stream_id = error_ ? error_->stream_id : 0;
      c.seq = error_ ? error_->seq : 0;
      out.emplace_back(c);
      env_request_s_ = now_s;
    }
  }
  if (!failure_ && state_ == State::kRunning) {
    const double dt = loop_params_.period_s;
    while (t_loop_s_ + dt <= now_s + 1e-9) {
      t_loop_s_ += dt;
      cycle(t_loop_s_);
      if (failure_ || state_ != State::kRunning) break;
    }
  }
  for (auto& m : supervisor_.step(now_s)) out.push_back(std::move(m));
  return out;
}

void LiveSession::begin_recovery(const supervisor::RemoteError& e, double now_s,
                                 std::vector<transport::Message>& out) {
  error_ = e;
  error_out_ = e;
  if (recoveries_ >= config_.max_recoveries) {
    failure_ = "remote error at seq " + std::to_string(e.seq) + " (" + e.op + "): " + e.reason +
               "; giving up after " + std::to_string(recoveries_) + " recoveries";
    out.emplace_back(supervisor_.abort(now_s));
    return;
  }
  log::info("remote error at seq {} ({}): {}; holding the operator, requesting the environment", e.seq, e.op,
            e.reason);
  op_.hold();
  state_ = State::kAwaitingEnvironment;
  // The rollback needs the workcell's sensed environment (a failed guard senses nothing).
  transport::OperatorControl c;
  c.header = {config_.supervisor.source, 0, now_s};
  c.kind = transport::OperatorControl::Kind::kRequestEnvironment;
  c.stream_id = e.stream_id;
  c.seq = e.seq;
  out.emplace_back(c);
  env_request_s_ = now_s;
}

void LiveSession::finish_recovery(double now_s, std::vector<transport::Message>& out) {
  // Roll the virtual world back to the workcell's state: E where the remote reported it, the
  // model at the sensed poses, the hand holding what it held when the failed step began.
  const auto it = stream_step_.find(error_->stream_id);
  int step = it != stream_step_.end() ? it->second : std::max(0, op_.current_step() - 1);
  // (scene_ keeps an object's pose from before its grasp, so rolling back past a grasp puts it
  // where it was; rolling back past a release puts it in the hand again.)
  auto roll_back_to = [&](int k) {
    if (const auto h = held_at_step_.find(k); h != held_at_step_.end()) std::tie(held_, X_EO_held_) = h->second;
    pushed_.clear();  // the push restarts from its approach (the object at its sensed pose)
    // Holding an object, the hand goes where the object was sensed: the reported flange is
    // behind the compliant wrist, whose deflection under a preload (mm at 10 N) would put the
    // modelled object into the surface it is pressed on.
    Pose X_WE = to_pose(error_->X_WE);
    if (const auto o = sensed_at_request_.find(held_); !held_.empty() && o != sensed_at_request_.end()) {
      // The whole sensed pose: the object may have turned in the grasp (a guarded edge pressed
      // 4 mm past the model turns a block by ~0.01 rad), and the next pivot's landing is
      // predicted from the object's tilt, not the flange's.
      X_WE = o->second * X_EO_held_.inverse();
    }
    log::debug("rollback to plan step {} (holding '{}'): E at {}", k, held_, geometry::to_string(X_WE));
    for (const auto& [name, X] : sensed_at_request_) log::debug("  sensed '{}' at {}", name, geometry::to_string(X));
    rebuild_world(X_WE);  // which also moves the tool out of any penetration the sensed poses leave
  };
  roll_back_to(step);
  // A contact step (slide, pivot, push) cannot restart without its contact, which the remote's
  // compliance may leave a fraction of a millimetre open: re-run from the last approach then.
  const auto& steps = op_.plan().steps;
  const auto needs_contact = [](scripted::Action a) {
    return a == scripted::Action::slide || a == scripted::Action::pivot || a == scripted::Action::push;
  };
  if (needs_contact(steps[static_cast<std::size_t>(step)].action) && world_->evaluate().contacts.empty()) {
    for (int k = step - 1; k >= 0; --k) {
      if (steps[static_cast<std::size_t>(k)].action == scripted::Action::approach) {
        step = k;
        roll_back_to(step);
        break;
      }
    }
  }
  gen_.reset();
  recovered_below_seq_ = next_seq();
  out.emplace_back(supervisor_.resume(now_s));
  op_.restart_step(static_cast<std::size_t>(step));
  ++recoveries_;
  state_ = State::kRunning;
  plan_done_s_ = -1;
  t_loop_s_ = std::max(now_s, last_sample_s_);
  error_.reset();
}

void LiveSession::on_message(const transport::Message& message, double now_s) {
  if (const auto* u = std::get_if<transport::EnvironmentUpdate>(&message)) {
    // An answer to the station's request while it waits for one is the current state; a late
    // answer to a repeated request (slow links) is as old as any other update.
    const bool current = u->reason == "request" && state_ == State::kAwaitingEnvironment && error_ &&
                         u->related_seq == error_->seq;
    for (const auto& o : u->objects) {
      const world::Object* modelled = scene_.find(o.name);
      if (modelled == nullptr) continue;  // not in the model (the model gains no objects here)
      // An object the operator has moved since (grasped or pushed) was sensed where it no longer
      // is in the model: the remote has not run those commands yet when it sensed.
      if (const auto m = moved_from_seq_.find(o.name);
          !current && m != moved_from_seq_.end() && u->related_seq < m->second) {
        continue;
      }
      const Pose X_WO = to_pose(o.X_WO);
      const double moved_m = (X_WO.translation() - modelled->X_WO.translation()).norm();
      const double turned_rad = Eigen::AngleAxisd(modelled->X_WO.linear().transpose() * X_WO.linear()).angle();
      if (moved_m > 1e-7 || turned_rad > 1e-7) {
        log::debug("environment update ({}, seq {}): '{}' sensed {:.4f} m / {:.4f} rad from the model", u->reason,
                   u->related_seq, o.name, moved_m, turned_rad);
        pending_updates_[o.name] = X_WO;
      } else {
        pending_updates_.erase(o.name);
      }
    }
    if (current) {
      env_request_s_ = -1;  // answered
      sensed_at_request_.clear();
      for (const auto& o : u->objects) sensed_at_request_[o.name] = to_pose(o.X_WO);
    }
    return;
  }
  supervisor_.on_message(message, now_s);
}

bool LiveSession::done() const {
  if (failure_) return true;
  return state_ == State::kFinished && !supervisor_.halted() && supervisor_.idle();
}

std::optional<supervisor::RemoteError> LiveSession::take_error() {
  auto e = std::move(error_out_);
  error_out_.reset();
  return e;
}

geometry::Pose LiveSession::virtual_X_WE() const { return world_->X_WE(); }

ProgramSummary LiveSession::summary() const {
  ProgramSummary s;
  s.start_s = start_s_;
  s.operator_time_s = plan_done_s_ >= 0 ? plan_done_s_ - start_s_ : std::max(0.0, t_loop_s_ - start_s_);
  s.stats = supervisor_.stats();
  const auto& commands = supervisor_.commands();
  bool all_done = state_ == State::kFinished && !failure_ && !supervisor_.halted() && !commands.empty();
  double last = -1;
  for (const auto& c : commands) {
    const bool recovered = c.seq < recovered_below_seq_;
    if (recovered) {
      all_done = all_done && supervisor::is_final(c.state);
    } else {
      all_done = all_done && c.state == supervisor::CommandState::kDone;
      if (s.failure_reason.empty() && (c.state == supervisor::CommandState::kFailed ||
                                       c.state == supervisor::CommandState::kRejected)) {
        s.failure_reason = "seq " + std::to_string(c.seq) + " " + lang::op_name(c.command.op) + " " +
                           supervisor::state_name(c.state) + ": " + c.reason;
      }
    }
    if (supervisor::is_final(c.state)) last = std::max(last, c.finished_s);
  }
  if (failure_) s.failure_reason = *failure_;
  s.success = all_done;
  s.last_confirmation_s = last;
  s.task_time_s = all_done && last >= 0 ? last - start_s_ : -1;
  if (!all_done && s.failure_reason.empty()) s.failure_reason = "unfinished";
  return s;
}

}  // namespace teleprog::station
