#pragma once
// SE(3) poses on Eigen. A pose X_AB is frame B measured and expressed in frame A; compose so the
// frames read through: X_AC = X_AB * X_BC. Units: metres and radians.

#include <Eigen/Geometry>

#include <string>

namespace teleprog::geometry {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
/// A rigid transform (rotation + translation). Always orthonormal in its rotation block.
using Pose = Eigen::Isometry3d;

/// Pose from a rotation R_AB and a translation p_AoBo_A.
Pose make_pose(const Matrix3& R_AB, const Vector3& p_AoBo_A);

/// Pose from a translation and Paul roll/pitch/yaw angles (see rpy.h).
Pose make_pose_rpy(const Vector3& p_AoBo_A, const Vector3& rpy);

/// True when every entry of the pose matrix is finite.
bool is_finite(const Pose& X_AB);

/// Translation distance |p| and rotation angle (rad, in [0, pi]) between two poses.
double translation_distance(const Pose& X_A1, const Pose& X_A2);
double rotation_angle(const Pose& X_A1, const Pose& X_A2);

/// Re-orthonormalises a nearly-rotation matrix (SVD projection onto SO(3)).
Matrix3 orthonormalize(const Matrix3& R);

/// Rotation vector (axis * angle, angle in [0, pi]) of a rotation matrix: the log map of SO(3).
/// Zero for the identity. Precondition: R is a rotation.
Vector3 rotation_vector(const Matrix3& R);

/// Skew-symmetric cross-product matrix: skew(a) * b == a.cross(b).
Matrix3 skew(const Vector3& a);

/// "x y z | r p y" for logs and error messages.
std::string to_string(const Pose& X_AB);
/// "(x, y, z)" (default stream precision) for error messages naming a point or a size.
std::string to_string(const Vector3& v);

}  // namespace teleprog::geometry
