#include "common/geometry/displacement.h"

#include "common/geometry/rpy.h"

#include <stdexcept>

namespace teleprog::geometry {

Vector6 Displacement::as_vector() const {
  Vector6 v;
  v << t, r;
  return v;
}

Displacement Displacement::from_vector(const Vector6& v) {
  return Displacement{v.head<3>(), v.tail<3>()};
}

Pose to_pose(const Displacement& delta_F) { return make_pose(rpy_to_matrix(delta_F.r), delta_F.t); }

Displacement from_pose(const Pose& X_FFprime) {
  return Displacement{X_FFprime.translation(), matrix_to_rpy(X_FFprime.linear())};
}

Pose apply(const Pose& X_AF, const Displacement& delta_F) { return X_AF * to_pose(delta_F); }

Matrix3 frame_from_y_z(const Vector3& y_A, const Vector3& z_A) {
  constexpr double kTiny = 1e-12;
  if (y_A.norm() < kTiny || z_A.norm() < kTiny) {
    throw std::invalid_argument("frame_from_y_z: zero-length axis");
  }
  const Vector3 y = y_A.normalized();
  Vector3 z = z_A - z_A.dot(y) * y;
  if (z.norm() < 1e-9 * z_A.norm()) {
    throw std::invalid_argument("frame_from_y_z: y and z axes are parallel");
  }
  z.normalize();
  Matrix3 R_AB;
  R_AB.col(0) = y.cross(z);
  R_AB.col(1) = y;
  R_AB.col(2) = z;
  return R_AB;
}

Vector3 map_rotation_vector(const Matrix3& R_BA, const Vector3& r_A) { return R_BA * r_A; }

Vector3 map_rpy(const Matrix3& R_AB, const Vector3& rpy_A) {
  const Matrix3 R_A = rpy_to_matrix(rpy_A);
  return matrix_to_rpy(R_AB.transpose() * R_A * R_AB);
}

Displacement displace_point(const Displacement& delta_F, const Vector3& p_FoP_F) {
  const Matrix3 R = rpy_to_matrix(delta_F.r);
  return Displacement{delta_F.t + R * p_FoP_F - p_FoP_F, delta_F.r};
}

}  // namespace teleprog::geometry
