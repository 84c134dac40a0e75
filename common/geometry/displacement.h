#pragma once
// Incremental displacements and the frame operations of the seed's Appendix A.

#include "common/geometry/pose.h"

namespace teleprog::geometry {

/// An incremental displacement Δd = (t, r) of a frame (seed Eq. 2): translation t [m] and rotation
/// r = (theta_x, theta_y, theta_z) [rad] as Paul RPY parameters, both expressed in the frame that
/// moves (the seed's convention: the displacement is applied in the moving frame's coordinates).
struct Displacement {
  Vector3 t = Vector3::Zero();
  Vector3 r = Vector3::Zero();

  static Displacement zero() { return {}; }
  bool is_zero(double tolerance = 0.0) const {
    return t.lpNorm<Eigen::Infinity>() <= tolerance && r.lpNorm<Eigen::Infinity>() <= tolerance;
  }
  /// (t, r) stacked as a 6-vector.
  Vector6 as_vector() const;
  static Displacement from_vector(const Vector6& v);
};

/// The transform of a displacement: X_FF' = [RPYtoM(r), t] (F' is F after the motion).
Pose to_pose(const Displacement& delta_F);

/// Inverse of to_pose: the displacement that moves F to F'.
Displacement from_pose(const Pose& X_FFprime);

/// Applies Δd, given in the moving frame F, to its pose in A: X_AF' = X_AF * X_FF'.
Pose apply(const Pose& X_AF, const Displacement& delta_F);

/// Seed App. A.2, Eq. 3-4: the rotation R_AB of frame B = {y x z, y, z} built from two orthogonal
/// unit vectors given in A. The inputs are normalised, and z is orthogonalised against y, so
/// nearly-orthogonal inputs (e.g. from measured geometry) give a proper rotation.
/// @throws std::invalid_argument if either vector is (near) zero or they are (near) parallel.
Matrix3 frame_from_y_z(const Vector3& y_A, const Vector3& z_A);

/// Seed App. A.3, Eq. 7: a rotation vector r_A = theta * k_A seen in frame B: r_B = R_BA * r_A.
Vector3 map_rotation_vector(const Matrix3& R_BA, const Vector3& r_A);

/// Seed App. A.3, Eq. 8-10: RPY parameters r_A, given in A, re-expressed in B:
/// r_B = MtoRPY(R_AB^-1 * RPYtoM(r_A) * R_AB).
Vector3 map_rpy(const Matrix3& R_AB, const Vector3& rpy_A);

/// Seed App. A.4, Eq. 11: displacement of a point p (from F's origin, in F) when F moves by
/// Δd_F = (t, r): Δd_p = (t + R p - p, r), R = RPYtoM(r), all in F's original coordinates.
Displacement displace_point(const Displacement& delta_F, const Vector3& p_FoP_F);

}  // namespace teleprog::geometry
