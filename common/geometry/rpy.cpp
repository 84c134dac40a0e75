#include "common/geometry/rpy.h"

#include <cmath>

namespace teleprog::geometry {

Matrix3 rpy_to_matrix(const Vector3& r) {
  return (Eigen::AngleAxisd(r.z(), Vector3::UnitZ()) * Eigen::AngleAxisd(r.y(), Vector3::UnitY()) *
          Eigen::AngleAxisd(r.x(), Vector3::UnitX()))
      .toRotationMatrix();
}

Vector3 matrix_to_rpy(const Matrix3& R) {
  const Vector3 n = R.col(0);
  const Vector3 o = R.col(1);
  const Vector3 a = R.col(2);
  // Below this the roll is numerically undefined (pitch at +-pi/2); Paul's atan2 still returns a
  // consistent roll, but a tiny n_x, n_y pair from round-off would give a random one, so fix it.
  constexpr double kSingular = 1e-12;
  const double phi = (std::abs(n.x()) < kSingular && std::abs(n.y()) < kSingular)
                         ? 0.0
                         : std::atan2(n.y(), n.x());
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  const double theta = std::atan2(-n.z(), c * n.x() + s * n.y());
  const double psi = std::atan2(s * a.x() - c * a.y(), -s * o.x() + c * o.y());
  return Vector3(psi, theta, phi);
}

}  // namespace teleprog::geometry
