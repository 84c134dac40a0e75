#include "common/geometry/pose.h"

#include "common/geometry/rpy.h"

#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace teleprog::geometry {

Pose make_pose(const Matrix3& R_AB, const Vector3& p_AoBo_A) {
  Pose X_AB = Pose::Identity();
  X_AB.linear() = R_AB;
  X_AB.translation() = p_AoBo_A;
  return X_AB;
}

Pose make_pose_rpy(const Vector3& p_AoBo_A, const Vector3& rpy) {
  return make_pose(rpy_to_matrix(rpy), p_AoBo_A);
}

bool is_finite(const Pose& X_AB) { return X_AB.matrix().allFinite(); }

double translation_distance(const Pose& X_A1, const Pose& X_A2) {
  return (X_A1.translation() - X_A2.translation()).norm();
}

double rotation_angle(const Pose& X_A1, const Pose& X_A2) {
  const Matrix3 R_12 = X_A1.linear().transpose() * X_A2.linear();
  return Eigen::AngleAxisd(R_12).angle();
}

Matrix3 orthonormalize(const Matrix3& R) {
  Eigen::JacobiSVD<Matrix3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 result = svd.matrixU() * svd.matrixV().transpose();
  if (result.determinant() < 0) {
    Matrix3 U = svd.matrixU();
    U.col(2) *= -1.0;
    result = U * svd.matrixV().transpose();
  }
  return result;
}

Vector3 rotation_vector(const Matrix3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Matrix3 skew(const Vector3& a) {
  Matrix3 S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

std::string to_string(const Pose& X_AB) {
  const Vector3 p = X_AB.translation();
  const Vector3 r = matrix_to_rpy(X_AB.linear());
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), "%.6g %.6g %.6g | %.6g %.6g %.6g", p.x(), p.y(), p.z(),
                r.x(), r.y(), r.z());
  return buffer;
}

std::string to_string(const Vector3& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

}  // namespace teleprog::geometry
