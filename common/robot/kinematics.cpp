#include "common/robot/kinematics.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace teleprog::robot {
namespace {

using geometry::Matrix3;
using geometry::Matrix6;
using geometry::Pose;
using geometry::Vector3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
// Structural tolerance on DH values that the closed form assumes exact (alpha = +-pi/2, 0 and
// zero lengths); the shipped file writes pi/2 to 13 digits.
constexpr double kStructureTolerance = 1e-9;

// Dimensions the closed form uses, taken from the DH rows.
struct ArmDims {
  double d1, a2, shoulder_offset, L3, beta, d6;
};

ArmDims dims_of(const RobotModel& model) {
  const auto& dh = model.dh;
  ArmDims dims{};
  dims.d1 = dh[0].d_m;
  dims.a2 = dh[1].a_m;
  dims.shoulder_offset = dh[1].d_m + dh[2].d_m;
  dims.L3 = std::hypot(dh[2].a_m, dh[3].d_m);
  dims.beta = std::atan2(dh[3].d_m, dh[2].a_m);
  dims.d6 = dh[5].d_m;
  return dims;
}

std::string format(const char* fmt, double a, double b) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), fmt, a, b);
  return buffer;
}

// Shifts q by 2*pi*k: nearest to `reference` among the candidates inside [lower, upper] (or the
// nearest overall when none is inside); without reference, wrapped to (-pi, pi] and shifted only
// to get inside the limits.
double normalise_joint(double q, const JointLimit& limit, const double* reference) {
  q = wrap_to_pi(q);
  const auto inside = [&](double v) { return v >= limit.lower_rad && v <= limit.upper_rad; };
  if (reference != nullptr) {
    const double k0 = std::round((*reference - q) / kTwoPi);
    double best = q + k0 * kTwoPi;
    bool best_inside = inside(best);
    for (double dk = -1.0; dk <= 1.0; dk += 1.0) {
      const double candidate = q + (k0 + dk) * kTwoPi;
      const bool candidate_inside = inside(candidate);
      const bool nearer = std::abs(candidate - *reference) < std::abs(best - *reference);
      if ((candidate_inside && !best_inside) || (candidate_inside == best_inside && nearer)) {
        best = candidate;
        best_inside = candidate_inside;
      }
    }
    return best;
  }
  if (inside(q)) return q;
  if (inside(q + kTwoPi)) return q + kTwoPi;
  if (inside(q - kTwoPi)) return q - kTwoPi;
  return q;
}

}  // namespace

double wrap_to_pi(double angle_rad) {
  double wrapped = std::remainder(angle_rad, kTwoPi);  // in [-pi, pi]
  if (wrapped <= -kPi) wrapped += kTwoPi;
  return wrapped;
}

Pose link_transform(const DhRow& row, double q_rad) {
  const double theta = q_rad + row.offset_rad;
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(row.alpha_rad), sa = std::sin(row.alpha_rad);
  Pose X = Pose::Identity();
  X.matrix() << ct, -st * ca, st * sa, row.a_m * ct,  //
      st, ct * ca, -ct * sa, row.a_m * st,            //
      0.0, sa, ca, row.d_m,                           //
      0.0, 0.0, 0.0, 1.0;
  return X;
}

FkResult forward_kinematics(const RobotModel& model, const Joints& q) {
  FkResult result;
  Pose X_BL = Pose::Identity();
  for (int i = 0; i < kJointCount; ++i) {
    X_BL = X_BL * link_transform(model.dh[static_cast<std::size_t>(i)], q(i));
    result.X_BL[static_cast<std::size_t>(i)] = X_BL;
  }
  result.X_BT = X_BL * model.X_6T;
  return result;
}

Pose flange_pose(const RobotModel& model, const Joints& q) {
  return forward_kinematics(model, q).X_B6();
}

Pose tool_pose(const RobotModel& model, const Joints& q) {
  return forward_kinematics(model, q).X_BT;
}

const std::array<std::string, 8>& all_branches() {
  static const std::array<std::string, 8> codes = {"lun", "luf", "ldn", "ldf",
                                                   "run", "ruf", "rdn", "rdf"};
  return codes;
}

bool is_valid_branch(const std::string& code) {
  return code.size() == 3 && (code[0] == 'l' || code[0] == 'r') &&
         (code[1] == 'u' || code[1] == 'd') && (code[2] == 'n' || code[2] == 'f');
}

std::string branch_of(const RobotModel& model, const Joints& q) {
  const ArmDims dims = dims_of(model);
  const double th2 = q(1) + model.dh[1].offset_rad;
  const double th3 = q(2) + model.dh[2].offset_rad;
  const double th5 = q(4) + model.dh[4].offset_rad;
  const double psi = th3 + dims.beta;
  const double r = dims.a2 * std::cos(th2) + dims.L3 * std::cos(th2 + psi);
  const double sign_r = r >= 0.0 ? 1.0 : -1.0;
  std::string code(3, ' ');
  code[0] = r >= 0.0 ? 'r' : 'l';
  code[1] = sign_r * std::sin(psi) < 0.0 ? 'u' : 'd';
  code[2] = std::sin(th5) >= 0.0 ? 'n' : 'f';
  return code;
}

std::string check_ik_structure(const RobotModel& model) {
  const auto& dh = model.dh;
  const double half_pi = kPi / 2.0;
  const std::array<double, 6> alpha = {half_pi, 0.0, -half_pi, half_pi, -half_pi, 0.0};
  for (std::size_t i = 0; i < 6; ++i) {
    if (std::abs(dh[i].alpha_rad - alpha[i]) > kStructureTolerance) {
      return "alpha_" + std::to_string(i + 1) + " is " + std::to_string(dh[i].alpha_rad) +
             ", the PUMA closed form needs " + std::to_string(alpha[i]);
    }
  }
  const auto zero = [](double v) { return std::abs(v) <= kStructureTolerance; };
  if (!zero(dh[0].a_m)) return "a_1 must be 0 for the PUMA closed form";
  if (!zero(dh[3].a_m) || !zero(dh[4].a_m) || !zero(dh[5].a_m) || !zero(dh[4].d_m)) {
    return "the wrist is not spherical (a_4, a_5, a_6 and d_5 must be 0)";
  }
  if (!(dh[1].a_m > 0.0)) return "a_2 must be positive";
  if (!(std::hypot(dh[2].a_m, dh[3].d_m) > 0.0)) return "a_3 and d_4 must not both be 0";
  return "";
}

const IkSolution* IkResult::find(const std::string& code) const {
  for (const auto& solution : solutions) {
    if (solution.branch == code) return &solution;
  }
  return nullptr;
}

std::vector<IkSolution> IkResult::within_limits() const {
  std::vector<IkSolution> result;
  for (const auto& solution : solutions) {
    if (solution.within_limits) result.push_back(solution);
  }
  return result;
}

IkResult inverse_kinematics(const RobotModel& model, const Pose& X_B6, const IkOptions& options) {
  const std::string structure = check_ik_structure(model);
  if (!structure.empty()) throw std::invalid_argument("inverse_kinematics: " + structure);
  if (!options.branch.empty() && !is_valid_branch(options.branch)) {
    throw std::invalid_argument("inverse_kinematics: unknown branch '" + options.branch +
                                "' (expected 3 letters l|r, u|d, n|f, e.g. 'lun')");
  }
  IkResult result;
  if (!geometry::is_finite(X_B6)) {
    result.reach = Reach::kInvalidPose;
    result.message = "target pose is not finite";
    return result;
  }

  const ArmDims dims = dims_of(model);
  const Matrix3 R_B6 = X_B6.linear();
  const Vector3 p_w = X_B6.translation() - dims.d6 * R_B6.col(2);  // wrist centre in B
  const double rho2 = p_w.x() * p_w.x() + p_w.y() * p_w.y();
  const double offset2 = dims.shoulder_offset * dims.shoulder_offset;
  // Round-off allowance on squared lengths [m^2] at the workspace boundary.
  constexpr double kLength2Tolerance = 1e-14;
  if (rho2 < offset2 - kLength2Tolerance) {
    result.reach = Reach::kInsideShoulderOffset;
    result.message = format(
        "wrist centre lies %.4f m from the joint 1 axis, inside the shoulder offset %.4f m: no "
        "inverse kinematics solution",
        std::sqrt(rho2), std::abs(dims.shoulder_offset));
    return result;
  }
  const double r_abs = std::sqrt(std::max(0.0, rho2 - offset2));
  const double z = p_w.z() - dims.d1;
  const double h2 = r_abs * r_abs + z * z;
  const double max_reach = dims.a2 + dims.L3;
  const double min_reach = std::abs(dims.a2 - dims.L3);
  if (h2 > max_reach * max_reach + kLength2Tolerance) {
    result.reach = Reach::kBeyondReach;
    result.message = format(
        "wrist centre lies %.4f m from the shoulder in the arm plane, beyond the reach %.4f m "
        "(a2 + sqrt(a3^2 + d4^2)): no inverse kinematics solution",
        std::sqrt(h2), max_reach);
    return result;
  }
  if (h2 < min_reach * min_reach - kLength2Tolerance) {
    result.reach = Reach::kTooCloseToShoulder;
    result.message = format(
        "wrist centre lies %.4f m from the shoulder in the arm plane, nearer than the minimum "
        "reach %.4f m: no inverse kinematics solution",
        std::sqrt(h2), min_reach);
    return result;
  }
  result.reach = Reach::kReachable;
  const double D = std::clamp((h2 - dims.a2 * dims.a2 - dims.L3 * dims.L3) /
                                  (2.0 * dims.a2 * dims.L3),
                              -1.0, 1.0);
  const double psi_abs = std::acos(D);

  const auto& dh = model.dh;
  // At the wrist singularity q4 keeps the reference value (0 without one).
  const double reference_th4 = (options.reference ? (*options.reference)(3) : 0.0) + dh[3].offset_rad;

  for (const char arm : {'l', 'r'}) {
    const double sign_r = arm == 'r' ? 1.0 : -1.0;
    const double r = sign_r * r_abs;
    // Rz(-th1) * (px, py) = (r, -offset).
    const double th1 = std::atan2(p_w.y(), p_w.x()) - std::atan2(-dims.shoulder_offset, r);
    for (const char elbow : {'u', 'd'}) {
      // Elbow up <=> sign(r) * sin(psi) < 0.
      const double psi = (elbow == 'u' ? -sign_r : sign_r) * psi_abs;
      const double th3 = psi - dims.beta;
      const double th2 = std::atan2(z, r) - std::atan2(dims.L3 * std::sin(psi),
                                                       dims.a2 + dims.L3 * std::cos(psi));
      const double q1 = th1 - dh[0].offset_rad;
      const double q2 = th2 - dh[1].offset_rad;
      const double q3 = th3 - dh[2].offset_rad;
      const Matrix3 R_B3 =
          (link_transform(dh[0], q1) * link_transform(dh[1], q2) * link_transform(dh[2], q3))
              .linear();
      const Matrix3 M = R_B3.transpose() * R_B6;  // R_36 = Rz(th4) Ry(-th5) Rz(th6)
      const double s5 = std::hypot(M(0, 2), M(1, 2));
      double th4 = 0.0, th5 = 0.0, th6 = 0.0;
      if (s5 > options.wrist_singular_tolerance) {
        th4 = std::atan2(-M(1, 2), -M(0, 2));
        th5 = std::atan2(s5, M(2, 2));
        th6 = std::atan2(-M(2, 1), M(2, 0));
      } else if (M(2, 2) > 0.0) {  // th5 = 0: R_36 = Rz(th4 + th6)
        th4 = reference_th4;
        th5 = 0.0;
        th6 = std::atan2(M(1, 0), M(0, 0)) - th4;
      } else {  // th5 = pi: R_36 = Rz(th4 - th6) Ry(pi)
        th4 = reference_th4;
        th5 = kPi;
        th6 = th4 - std::atan2(-M(1, 0), -M(0, 0));
      }
      for (const char wrist : {'n', 'f'}) {
        std::string code{arm, elbow, wrist};
        if (!options.branch.empty() && options.branch != code) continue;
        const std::array<double, 6> theta =
            wrist == 'n' ? std::array<double, 6>{th1, th2, th3, th4, th5, th6}
                         : std::array<double, 6>{th1, th2, th3, th4 + kPi, -th5, th6 + kPi};
        IkSolution solution;
        solution.branch = code;
        for (int j = 0; j < kJointCount; ++j) {
          const auto ju = static_cast<std::size_t>(j);
          const double* reference = options.reference ? &(*options.reference)(j) : nullptr;
          solution.q(j) = normalise_joint(theta[ju] - dh[ju].offset_rad, model.limits[ju],
                                          reference);
        }
        // Round-off allowance when a solution lands exactly on a limit.
        constexpr double kLimitTolerance = 1e-12;
        solution.violation = check_joint_limits(model, solution.q, kLimitTolerance);
        solution.within_limits = !solution.violation.has_value();
        result.solutions.push_back(std::move(solution));
      }
    }
  }
  return result;
}

IkResult inverse_kinematics_tool(const RobotModel& model, const Pose& X_BT,
                                 const IkOptions& options) {
  return inverse_kinematics(model, X_BT * model.X_6T.inverse(), options);
}

Matrix6 jacobian(const RobotModel& model, const Joints& q, JacobianPoint point) {
  const FkResult fk = forward_kinematics(model, q);
  const Vector3 p = point == JacobianPoint::kTool ? Vector3(fk.X_BT.translation())
                                                  : Vector3(fk.X_B6().translation());
  Matrix6 J;
  for (int i = 0; i < kJointCount; ++i) {
    Vector3 z = Vector3::UnitZ();
    Vector3 o = Vector3::Zero();
    if (i > 0) {
      const Pose& X_BLprev = fk.X_BL[static_cast<std::size_t>(i - 1)];
      z = X_BLprev.linear().col(2);
      o = X_BLprev.translation();
    }
    J.block<3, 1>(0, i) = z.cross(p - o);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

SingularityMeasure singularity_proximity(const RobotModel& model, const Joints& q,
                                         double proximity_threshold) {
  SingularityMeasure measure;
  const ArmDims dims = dims_of(model);
  const double th2 = q(1) + model.dh[1].offset_rad;
  const double psi = q(2) + model.dh[2].offset_rad + dims.beta;
  const double th5 = q(4) + model.dh[4].offset_rad;
  const double r = dims.a2 * std::cos(th2) + dims.L3 * std::cos(th2 + psi);
  measure.shoulder = std::abs(r) / (dims.a2 + dims.L3);
  measure.elbow = std::abs(std::sin(psi));
  measure.wrist = std::abs(std::sin(th5));
  double smallest = proximity_threshold;
  const std::array<std::pair<const char*, double>, 3> named = {
      {{"shoulder", measure.shoulder}, {"elbow", measure.elbow}, {"wrist", measure.wrist}}};
  for (const auto& [name, value] : named) {
    if (value < smallest) {
      smallest = value;
      measure.nearest = name;
    }
  }
  return measure;
}

SingularityMeasure singularity_measure(const RobotModel& model, const Joints& q,
                                       double proximity_threshold) {
  SingularityMeasure measure = singularity_proximity(model, q, proximity_threshold);
  const Matrix6 J = jacobian(model, q, JacobianPoint::kFlange);
  const geometry::Vector6 sigma = Eigen::JacobiSVD<Matrix6>(J).singularValues();  // descending
  measure.manipulability = 1.0;
  for (int i = 0; i < 6; ++i) measure.manipulability *= sigma(i);
  measure.min_singular_value = sigma(5);
  measure.condition_number = sigma(5) > 0.0 ? sigma(0) / sigma(5)
                                            : std::numeric_limits<double>::infinity();
  return measure;
}

std::optional<Joints> configuration_within_limits(const RobotModel& model, const geometry::Pose& X_W6,
                                                  const std::optional<Joints>& near) {
  IkOptions o;
  o.reference = near;
  const IkResult r = inverse_kinematics(model, model.X_WB.inverse() * X_W6, o);
  if (near) {
    if (const IkSolution* s = r.find(branch_of(model, *near)); s != nullptr && s->within_limits) return s->q;
  }
  for (const char* branch : kStartBranchOrder) {
    const IkSolution* s = r.find(branch);
    if (s != nullptr && s->within_limits) return s->q;
  }
  return std::nullopt;
}

namespace {
geometry::Pose flange_down_at(const geometry::Vector3& p_W) {
  return geometry::make_pose(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), p_W);
}
}  // namespace

Joints flange_down_configuration(const RobotModel& model, const geometry::Vector3& p_W) {
  const geometry::Pose X_W6 = flange_down_at(p_W);
  if (const auto q = configuration_within_limits(model, X_W6)) return *q;
  throw std::invalid_argument("no joint configuration within limits puts the flange down at " +
                              geometry::to_string(X_W6));
}

geometry::Vector3 default_start_p_BoFo_B() { return geometry::Vector3(0.65, -0.15, 0.30); }

geometry::Pose default_start_X_W6(const RobotModel& model) {
  return flange_down_at(model.X_WB * default_start_p_BoFo_B());
}

Joints default_start_configuration(const RobotModel& model) {
  return flange_down_configuration(model, model.X_WB * default_start_p_BoFo_B());
}

}  // namespace teleprog::robot
