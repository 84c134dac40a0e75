#pragma once
// Roll/pitch/yaw exactly as Paul (1981), "Robot Manipulators", §1.9, used by the seed (App. A.3).
//
// The seed writes a rotation as r = (theta_x, theta_y, theta_z). Paul's RPY(phi, theta, psi) is
//   RPY = Rot(z, phi) * Rot(y, theta) * Rot(x, psi)
// (roll phi about z, pitch theta about y, yaw psi about x). With r = (theta_x, theta_y, theta_z):
//   RPYtoM(r) = Rot(z, theta_z) * Rot(y, theta_y) * Rot(x, theta_x).
// MtoRPY uses Paul's solution: phi = atan2(n_y, n_x), theta = atan2(-n_z, c_phi n_x + s_phi n_y),
// psi = atan2(s_phi a_x - c_phi a_y, -s_phi o_x + c_phi o_y), with R = [n o a].

#include "common/geometry/pose.h"

namespace teleprog::geometry {

/// RPYtoM: rotation matrix of r = (theta_x, theta_y, theta_z), radians.
Matrix3 rpy_to_matrix(const Vector3& r);

/// MtoRPY: (theta_x, theta_y, theta_z) of a rotation matrix, Paul's branch: theta_z in (-pi, pi],
/// theta_y in [-pi/2, pi/2], theta_x in (-pi, pi]. At the pitch singularity (theta_y = +-pi/2) the
/// roll is taken as atan2(n_y, n_x) as Paul does (0 when n_x = n_y = 0), and yaw absorbs the rest,
/// so rpy_to_matrix(matrix_to_rpy(R)) == R everywhere.
/// Precondition: R is a rotation (orthonormal, det +1).
Vector3 matrix_to_rpy(const Matrix3& R);

}  // namespace teleprog::geometry
