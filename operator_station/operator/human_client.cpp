#include "operator_station/operator/human_client.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace teleprog::human {
namespace {

using geometry::Vector3;

bool is_contact_mode(filter::Mode m) {
  return m == filter::Mode::slide || m == filter::Mode::pivot || m == filter::Mode::push ||
         m == filter::Mode::push_align;
}

double finite_or_zero(double x) { return std::isfinite(x) ? std::clamp(x, -1.0, 1.0) : 0.0; }

// Farthest a movable object's origin may be from E for a grasp of "the one between the fingers".
constexpr double kGraspReach_m = 0.05;

}  // namespace

void HumanClientParams::validate() const {
  const auto positive = [](double v, const char* field) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("HumanClientParams.") + field + ": must be finite and > 0, got " +
                                  std::to_string(v));
    }
  };
  positive(force_full_scale_N, "force_full_scale_N");
  positive(torque_full_scale_Nm, "torque_full_scale_Nm");
  if (clutch_button == 0) throw std::invalid_argument("HumanClientParams.clutch_button: must name a button");
}

master::OperatorEvent select_mode(filter::Mode mode) {
  master::OperatorEvent e;
  e.kind = master::OperatorEventKind::select_mode;
  e.mode = mode;
  return e;
}

master::OperatorEvent release() {
  master::OperatorEvent e;
  e.kind = master::OperatorEventKind::release;
  return e;
}

master::OperatorEvent insert(const master::InsertRequest& request) {
  master::OperatorEvent e;
  e.kind = master::OperatorEventKind::insert;
  e.insert = request;
  return e;
}

HumanClient::HumanClient(const master::LoopParams& loop, HumanClientParams params)
    : params_((params.validate(), params)),
      R_EH_(loop.scaling.R_EH * loop.X_MH.linear()) {}

void HumanClient::set_axes(const HeldAxes& held) {
  held_ = held;
  for (double& a : held_.axes) a = finite_or_zero(a);
  held_.speed = std::isfinite(held.speed) ? std::clamp(held.speed, 0.0, kFast) : 1.0;
}

void HumanClient::queue(master::OperatorEvent event) { pending_.push_back(std::move(event)); }

std::string HumanClient::grasp(const std::string& object, const master::Observation& seen,
                               const std::vector<std::string>& movable) {
  std::string chosen = object;
  if (chosen.empty()) {
    const int tool = seen.find_body(seen.held);
    for (const auto& c : seen.contacts) {
      const std::string& other = seen.body_names.at(static_cast<std::size_t>(c.f1.object == tool ? c.f2.object : c.f1.object));
      if (std::find(movable.begin(), movable.end(), other) != movable.end()) chosen = other;
    }
  }
  if (chosen.empty()) {
    double best_m = kGraspReach_m;
    for (const auto& name : movable) {
      const int b = seen.find_body(name);
      if (b < 0) continue;
      const double d = (seen.X_WO[static_cast<std::size_t>(b)].translation() - seen.X_WE.translation()).norm();
      if (d <= best_m) {
        best_m = d;
        chosen = name;
      }
    }
  }
  if (chosen.empty()) return "nothing movable between the fingers (within 5 cm of E)";
  if (std::find(movable.begin(), movable.end(), chosen) == movable.end()) return "'" + chosen + "' is not movable";
  master::OperatorEvent e;
  e.kind = master::OperatorEventKind::grasp;
  e.object = chosen;
  queue(std::move(e));
  return "";
}

master::Wrench HumanClient::wrench_H(const HeldAxes& held, const geometry::Pose& X_WE) const {
  // Δd_E = R_EH Δd_H (handle_to_end_effector, WorkspaceScaling), and a W direction is R_EW d in E.
  const geometry::Matrix3 R_HW = R_EH_.transpose() * X_WE.linear().transpose();
  const double s = std::clamp(held.speed, 0.0, kFast);
  const Vector3 f_W(held.axes[0], held.axes[1], held.axes[2]);
  const Vector3 tau_W(held.axes[3], held.axes[4], held.axes[5]);
  master::Wrench w;
  w.f = R_HW * f_W * (params_.force_full_scale_N * s);
  w.tau = R_HW * tau_W * (params_.torque_full_scale_Nm * s);
  return w;
}

void HumanClient::next_step(filter::Mode mode, bool in_contact) {
  ++step_.id;
  step_.needs_contact = is_contact_mode(mode);
  step_.fallback = step_.needs_contact ? last_free_step_ : -1;
  if (!in_contact) last_free_step_ = step_.id;
}

session::SessionInput HumanClient::input(const session::SessionOutput& seen, double now_s) {
  if (seen.recoveries != recoveries_seen_ || seen.joins != joins_seen_) {
    // Rolled back, or joined a mission in progress: she goes on from there, a new step.
    recoveries_seen_ = seen.recoveries;
    joins_seen_ = seen.joins;
    finish_ = false;  // the task goes on from the rollback
    next_step(seen.seen.mode, !seen.seen.contacts.empty());
  }
  session::SessionInput in;
  in.now_s = now_s;
  if (source_ == nullptr || !source_->poll(in.op.handle)) {
    in.op.handle.wrench_H = wrench_H(held_, seen.seen.X_WE);
  }
  if (held_.clutch) in.op.handle.buttons |= params_.clutch_button;
  filter::Mode mode = seen.seen.mode;
  const bool acts = !pending_.empty();
  for (const auto& e : pending_) {
    if (e.kind == master::OperatorEventKind::select_mode) mode = e.mode;
  }
  if (acts || seen.seen.contacts.size() != contacts_seen_) next_step(mode, !seen.seen.contacts.empty());
  contacts_seen_ = seen.seen.contacts.size();
  in.op.events.swap(pending_);
  pending_.clear();
  in.step = step_;
  in.task_done = finish_;
  return in;
}

}  // namespace teleprog::human
