#include "operator_station/master/station_loop.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::master {

KinestheticLoop::KinestheticLoop(world::World& world, const LoopParams& params)
    : world_(world), params_(params), pipeline_(params.input), device_(params.device), modes_(params.filter) {
  if (!(params.period_s > 0) || !std::isfinite(params.period_s)) {
    throw std::invalid_argument("LoopParams.period_s: must be finite and > 0, got " +
                                std::to_string(params.period_s));
  }
  if (!(params.scaling.translation_scale > 0)) {
    throw std::invalid_argument("LoopParams.scaling.translation_scale: must be > 0, got " +
                                std::to_string(params.scaling.translation_scale));
  }
  // Task information: pushable objects (§4.7) with their friction.
  for (std::size_t b = 0; b < world_.body_count(); ++b) {
    const world::Object* o = world_.scene().find(world_.body_name(static_cast<int>(b)));
    if (o && o->pushable) modes_.set_pushable(static_cast<int>(b), o->friction);
  }
  last_ = &world_.evaluate();
  constraints_ = last_->constraints;
}

const LoopStep& KinestheticLoop::step(const HandleSample& sample) {
  const double dt = params_.period_s;
  out_ = LoopStep{};
  device_.set_clutch(params_.clutch_button_mask != 0 && (sample.buttons & params_.clutch_button_mask) != 0);
  const Displacement d_H = pipeline_.step(sample.wrench_H, dt);
  const Pose X_BH_before = X_BH();
  Displacement d_H_used;
  if (device_.state() == DeviceState::clutched) {
    device_.move_decoupled(handle_to_end_effector(d_H, params_.X_MH));  // display decoupled
  } else if (device_.state() == DeviceState::tracking) {
    const Displacement d_M = device_.admissible(handle_to_end_effector(d_H, params_.X_MH));
    d_H_used = end_effector_to_handle(d_M, params_.X_MH);
  }
  out_.commanded_E = params_.scaling.to_slave(d_H_used);

  const filter::FilterOutput& f = modes_.step(out_.commanded_E, world_.X_WE(), constraints_);
  for (const auto& e : modes_.events()) {
    if (e.kind == filter::ControllerEventKind::push_started) {
      if (world_.held().empty()) {
        world_.grasp(world_.body_name(e.object));
      } else {
        out_.push_attach_failed = true;
      }
    } else if (e.kind == filter::ControllerEventKind::push_ended && !world_.held().empty() &&
               world_.held() == world_.body_name(e.object)) {
      world_.release();
    }
  }
  const Pose X_WE_before = world_.X_WE();
  if (guard_ != nullptr) {
    X_WF_before_.clear();
    for (std::size_t k = 1; k < world_.frame_count(); ++k) X_WF_before_.push_back(world_.frame_pose(static_cast<int>(k)));
  }
  last_ = &world_.step(f.filtered);
  if (guard_ != nullptr) last_ = &guarded(X_WE_before);
  constraints_ = last_->constraints;
  modes_.update_contacts(constraints_);
  out_.achieved_E = geometry::from_pose(X_WE_before.inverse() * last_->X_WE);
  out_.mode = modes_.mode();
  out_.filter_status = f.status;
  out_.world_status = last_->status;

  // §4.4 backdriving: the master follows what the slave achieved.
  if (device_.state() == DeviceState::tracking) {
    device_.backdrive(handle_to_end_effector(params_.scaling.to_master(out_.achieved_E), params_.X_MH));
  }
  // Rendered constraint force: commanded handle pose (proxy before + raw Δd) vs achieved.
  const Pose X_BH_commanded = geometry::apply(X_BH_before, d_H_used);
  out_.rendered_B = coupling_wrench(X_BH_commanded, X_BH(), params_.coupling);

  out_.device = device_.update(dt);
  out_.device_state = device_.state();
  return out_;
}

const world::StepResult& KinestheticLoop::guarded(const Pose& X_WE_before) {
  const world::StepResult& r = *last_;
  if (r.status == world::StepStatus::refused_unwanted_collision || r.status == world::StepStatus::invalid_command ||
      r.X_WE.matrix() == X_WE_before.matrix()) {
    return r;  // nothing moved: nothing for the arm to follow (a frozen or idle cycle)
  }
  out_.guard = guard_->follow(r.X_WE);
  if (out_.guard.accepted) return r;
  // The arm cannot follow: the world goes back to where the step started (a teleport of the
  // motion just checked, so no collision check is needed) and the cycle reports a refusal.
  refused_ = world_.relocate(X_WE_before, X_WF_before_);
  refused_.status = out_.guard.collision ? world::StepStatus::refused_unwanted_collision
                                         : world::StepStatus::refused_kinematics;
  refused_.fraction = 0.0;
  refused_.blocking_1 = out_.guard.object_1;
  refused_.blocking_2 = out_.guard.object_2;
  return refused_;
}

}  // namespace teleprog::master
