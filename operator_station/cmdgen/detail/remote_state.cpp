#include "operator_station/cmdgen/detail/remote_state.h"

#include "common/geometry/displacement.h"
#include "operator_station/cmdgen/commands.h"
#include "operator_station/cmdgen/detail/motion_rules.h"
#include "operator_station/cmdgen/detail/rounding.h"

namespace teleprog::cmdgen::detail {
namespace {

bool same(const lang::Scalar& a, const lang::Scalar& b) {
  return a.coef == b.coef && (a.coef == 0.0 || a.symbol == b.symbol);
}

std::array<lang::Scalar, 3> part(const std::array<lang::Scalar, 6>& six, int first) {
  return {six[first], six[first + 1], six[first + 2]};
}

}  // namespace

void RemoteState::emit(std::vector<lang::Command>& out, lang::Command command) {
  std::vector<lang::Diagnostic> ignored;  // see the header
  language_.check(command, ignored);
  out.push_back(std::move(command));
}

TaskFrame RemoteState::ensure_frame(std::vector<lang::Command>& out, const TaskFrame& exact,
                                    bool origin_matters) {
  const Vector3 o(round_to(exact.p_BoTo_B.x(), q_.length), round_to(exact.p_BoTo_B.y(), q_.length),
                  round_to(exact.p_BoTo_B.z(), q_.length));
  std::array<Vector3, 3> axes;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) axes[static_cast<std::size_t>(j)](i) = round_to(exact.R_BT(i, j), q_.axis);
  }
  Matrix3 R;
  R << axes[0], axes[1], axes[2];
  const std::string& current = language().task_frame;
  for (const auto& f : frames_) {
    if (!origin_matters && f.name == current && f.axes_sent == R) return f.frame;
  }
  for (const auto& f : frames_) {
    if (f.frame.p_BoTo_B == o && f.axes_sent == R) {
      if (current != f.name) emit(out, build::assign_frame(f.name));
      return f.frame;
    }
  }
  SentFrame f;
  f.name = "tf" + std::to_string(next_frame_label_++);
  const std::string lo = intern_vector(out, o);
  const std::string lx = intern_vector(out, axes[0]);
  const std::string ly = intern_vector(out, axes[1]);
  const std::string lz = intern_vector(out, axes[2]);
  emit(out, build::create_frame(f.name, lo, lx, ly, lz));
  emit(out, build::assign_frame(f.name));
  f.frame.p_BoTo_B = o;
  f.frame.R_BT = geometry::orthonormalize(R);
  f.axes_sent = R;
  frames_.push_back(f);
  return f.frame;
}

void RemoteState::ensure_wrist_frame(std::vector<lang::Command>& out) {
  if (language().task_frame != kWrist) emit(out, build::assign_frame(kWrist));
}

void RemoteState::ensure_mode(std::vector<lang::Command>& out, const std::array<bool, 6>& force,
                              const std::array<lang::Scalar, 6>& preload) {
  const lang::ValidatorState& s = language();
  bool same_selection = s.mode_assigned;
  for (std::size_t i = 0; i < 6; ++i)
    same_selection = same_selection && (s.selection[i] == lang::Axis::kForce) == force[i];
  if (!same_selection) emit(out, build::assign_mode(force));  // resets the preload
  bool differs = false;
  for (std::size_t i = 0; i < 6; ++i)
    differs = differs || !s.preload.known[i] || !same(s.preload.value[i], preload[i]);
  if (differs) {
    emit(out, build::force(build::vector(part(preload, 0)), build::vector(part(preload, 3))));
  }
}

void RemoteState::ensure_contact(std::vector<lang::Command>& out, const std::string& f1,
                                 const std::string& f2) {
  const lang::ValidatorState& s = language();
  if (s.contact == lang::ContactState::kDeclared && s.contact_type == f1 + "/" + f2) return;
  emit(out, build::contact(f1, f2));
}

void RemoteState::ensure_tolerance(std::vector<lang::Command>& out, const lang::Tolerances& t) {
  if (language().has_tolerances) return;
  emit(out, build::tolerance(t.eps_p_m, t.eps_o_rad, t.max_guard_p_m, t.max_guard_o_rad));
}

Matrix3 RemoteState::R_B_current() const {
  const std::string& current = language().task_frame;
  if (current == kWrist) return nominal_X_BE.linear();
  for (const auto& f : frames_) {
    if (f.name == current) return f.frame.R_BT;
  }
  return Matrix3::Identity();  // KB
}

Pose RemoteState::X_B_current() const {
  const std::string& current = language().task_frame;
  if (current == kWrist) return nominal_X_BE;
  for (const auto& f : frames_) {
    if (f.name == current) return f.frame.X_BT();
  }
  return Pose::Identity();  // KB
}

void RemoteState::forget() {
  language_ = lang::Validator{};
  vectors_.clear();
  frames_.clear();
  nominal_X_BE = Pose::Identity();
}

void RemoteState::roll_back(RemoteState earlier) {
  earlier.next_vector_label_ = next_vector_label_;
  earlier.next_frame_label_ = next_frame_label_;
  *this = std::move(earlier);
}

std::string RemoteState::intern_vector(std::vector<lang::Command>& out, const Vector3& v) {
  for (const auto& [value, name] : vectors_)
    if (value == v) return name;
  const std::string name = "v" + std::to_string(next_vector_label_++);
  emit(out, build::label_vector(name, v.x(), v.y(), v.z()));
  vectors_.emplace_back(v, name);
  return name;
}

}  // namespace teleprog::cmdgen::detail
