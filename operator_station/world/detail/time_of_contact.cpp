#include "operator_station/world/detail/time_of_contact.h"

#include <algorithm>

namespace teleprog::world::detail {

namespace {

using geometry::Pose;
using geometry::Vector3;

// A point fixed in a frame that moves along a screw path, or fixed in W (path null). Its frame
// coordinates come from its position at s_ref; the frame's pose at a is computed once (the
// point's coordinates, h(a) and the slope at a all need it).
class RidingPoint {
 public:
  RidingPoint(const ScrewPath* path, double a, double s_ref, const Vector3& p_W)
      : path_(path), a_(a) {
    if (path_ == nullptr) {
      x_ = p_W;
      return;
    }
    X_a_ = path_->at(a);
    translates_ = path_->translates_only();
    const Pose X = s_ref == a ? X_a_ : path_->at(s_ref);
    x_ = X.linear().transpose() * (p_W - X.translation());
  }
  // In W at parameter s. A frame that only translates carries its points along
  // X0 x + s R0 v, exactly and without exp_se3.
  Vector3 at(double s) const {
    if (path_ == nullptr) return x_;
    if (s == 0) return *path_->X_WF0 * x_;
    if (s == 1) return *path_->X_WF1 * x_;
    if (translates_) return *path_->X_WF0 * x_ + s * (path_->X_WF0->linear() * path_->xi->v);
    return (s == a_ ? X_a_ : path_->at(s)) * x_;
  }
  // Velocity in W at a.
  Vector3 velocity_at_a() const {
    if (path_ == nullptr) return Vector3::Zero();
    const Vector3 v_F = path_->xi->omega.cross(x_) + path_->xi->v;
    return a_ == 0 || translates_ ? Vector3(path_->X_WF0->linear() * v_F) : Vector3(X_a_.linear() * v_F);
  }
  double speed() const {  // constant along the screw
    return path_ == nullptr ? 0.0 : (path_->xi->v + path_->xi->omega.cross(x_)).norm();
  }
  double angular_speed() const { return path_ == nullptr ? 0.0 : path_->xi->omega.norm(); }

 private:
  const ScrewPath* path_;
  double a_;
  Pose X_a_ = Pose::Identity();
  bool translates_ = false;
  Vector3 x_;  // in the frame (in W when fixed)
};

}  // namespace

TimeOfContact time_of_contact(const ScrewPath& A, const ScrewPath* B, const NearestPoints& at_ref,
                              double s_ref, double threshold_m, double a, double b,
                              const TocTolerances& tol) {
  if (at_ref.distance_m <= 0) return {b, false};
  const Vector3 n = (at_ref.p_B_W - at_ref.p_A_W) / at_ref.distance_m;
  const RidingPoint pa(&A, a, s_ref, at_ref.p_A_W);
  const RidingPoint pb(B, a, s_ref, at_ref.p_B_W);
  auto h = [&](double s) { return n.dot(pb.at(s) - pa.at(s)) - threshold_m; };
  const double delta = 0.25 * tol.penetration_m;
  const double ha = h(a);
  if (ha < -delta) return {b, false};
  {
    const Vector3 vel = pa.velocity_at_a() - pb.velocity_at_a();
    const double slope = -n.dot(vel);  // Eq. 8: rate of change of d along the motion
    // Already at contact and moving in: Eq. 9 gives t ~ 0, unless the gap allows a sliver.
    if (ha <= tol.contact_m && slope < -1e-12 * (1.0 + vel.norm()) && ha <= delta) return {a, true};
  }
  // Cheap exits before sampling. The gap's second derivative is bounded by |omega| |x_dot|
  // (constant speed on a screw), so h stays within that bound * (b-a)^2 / 8 of its chord.
  const double hb = h(b);
  const double sag = (pa.angular_speed() * pa.speed() + pb.angular_speed() * pb.speed()) * (b - a) * (b - a) / 8.0;
  // h >= chord - sag >= min(ha, hb) - sag on [a, b]: when that stays above -delta no sample
  // below could find a crossing (sliding contacts, h ~ 0 all along, end here).
  if (std::min(ha, hb) - sag >= -delta) return {b, true};  // no contact within [a, b]
  if (pa.angular_speed() == 0.0 && pb.angular_speed() == 0.0 && hb < -delta) {
    // Pure translation: h is linear and Eq. 9 is exact, t = -(d - eps) / delta_d.
    const double s = a + (b - a) * ha / (ha - hb);
    return {h(s) >= 0 ? s : a + (b - a) * std::max(0.0, (ha - 1e-15) / (ha - hb)), true};
  }
  return {first_crossing(h, a, b, ha, delta), true};
}

}  // namespace teleprog::world::detail
