#include "common/robot/slave.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace teleprog::robot {
namespace {

using geometry::Matrix6;
using geometry::Pose;
using geometry::Vector6;

// Round-off allowance on joint limits for a solution that lands on a limit [rad].
constexpr double kLimitTolerance = 1e-12;

struct DlsOutcome {
  Joints q;
  bool converged = false;
};

bool reached(const Vector6& error, const SlaveOptions& options) {
  return error.head<3>().norm() <= options.position_tolerance_m &&
         error.tail<3>().norm() <= options.rotation_tolerance_rad;
}

DlsOutcome damped_least_squares(const RobotModel& model, const Joints& q_start,
                                const Pose& X_B6_target, const SlaveOptions& options) {
  DlsOutcome outcome{q_start, false};
  for (int iteration = 0; iteration <= options.dls_max_iterations; ++iteration) {
    const Vector6 error = flange_pose_error(model, outcome.q, X_B6_target);
    if (reached(error, options)) {
      outcome.converged = true;
      return outcome;
    }
    if (iteration == options.dls_max_iterations) break;
    const Matrix6 J = jacobian(model, outcome.q, JacobianPoint::kFlange);
    const double sigma_min = Eigen::JacobiSVD<Matrix6>(J).singularValues()(5);
    double lambda2 = 0.0;
    if (sigma_min < options.dls_singular_region) {
      const double ratio = sigma_min / options.dls_singular_region;
      lambda2 = (1.0 - ratio * ratio) * options.dls_max_damping * options.dls_max_damping;
    }
    const Matrix6 A = J * J.transpose() + lambda2 * Matrix6::Identity();
    const Joints dq = J.transpose() * A.ldlt().solve(error);
    if (!dq.allFinite()) break;
    outcome.q += dq;
  }
  return outcome;
}

double max_joint_step(const Joints& a, const Joints& b, int* joint) {
  const Joints diff = (a - b).cwiseAbs();
  Eigen::Index index = 0;
  const double value = diff.maxCoeff(&index);
  *joint = static_cast<int>(index) + 1;
  return value;
}

SlaveStepResult refuse(SlaveStatus status, const Joints& q_current, std::string message) {
  SlaveStepResult result;
  result.status = status;
  result.q = q_current;
  result.message = std::move(message);
  return result;
}

// Closed-form step: the solution on the current branch (letters near their singularity may change),
// nearest the current q.
SlaveStepResult analytic_step(const RobotModel& model, const Joints& q_current,
                              const Pose& X_B6_target, const SlaveOptions& options) {
  IkOptions ik_options;
  ik_options.reference = q_current;
  const IkResult ik = inverse_kinematics(model, X_B6_target, ik_options);
  if (!ik.reachable()) {
    return refuse(SlaveStatus::kRefusedWorkspace, q_current, "target outside the workspace: " +
                                                                 ik.message);
  }
  const std::string branch = branch_of(model, q_current);
  const SingularityMeasure near = singularity_proximity(model, q_current);
  const std::array<bool, 3> free_letter = {near.shoulder < options.branch_ambiguity,
                                           near.elbow < options.branch_ambiguity,
                                           near.wrist < options.branch_ambiguity};
  const IkSolution* best = nullptr;
  double best_distance = 0.0;
  for (const auto& solution : ik.solutions) {
    bool matches = true;
    for (std::size_t k = 0; k < 3; ++k) {
      matches = matches && (free_letter[k] || solution.branch[k] == branch[k]);
    }
    if (!matches) continue;
    const double distance = (solution.q - q_current).cwiseAbs().maxCoeff();
    const bool better = best == nullptr || (solution.within_limits && !best->within_limits) ||
                        (solution.within_limits == best->within_limits && distance < best_distance);
    if (better) {
      best = &solution;
      best_distance = distance;
    }
  }
  if (best == nullptr) {  // cannot happen: the current branch is always among the 8
    throw std::logic_error("slave_step: no IK solution on branch " + branch);
  }
  if (!best->within_limits) {
    SlaveStepResult result = refuse(SlaveStatus::kRefusedJointLimit, q_current,
                                    "refused on branch " + best->branch + ": " +
                                        best->violation->message);
    result.violation = best->violation;
    result.method_used = SlaveMethod::kAnalytic;
    return result;
  }
  SlaveStepResult result;
  result.status = SlaveStatus::kOk;
  result.q = best->q;
  result.method_used = SlaveMethod::kAnalytic;
  return result;
}

}  // namespace

const char* to_string(SlaveStatus status) {
  switch (status) {
    case SlaveStatus::kOk: return "ok";
    case SlaveStatus::kRefusedJointLimit: return "refused_joint_limit";
    case SlaveStatus::kRefusedWorkspace: return "refused_workspace";
    case SlaveStatus::kRefusedJointStep: return "refused_joint_step";
    case SlaveStatus::kRefusedInvalid: return "refused_invalid";
  }
  return "unknown";
}

const char* to_string(SlaveMethod method) {
  switch (method) {
    case SlaveMethod::kAuto: return "auto";
    case SlaveMethod::kAnalytic: return "analytic";
    case SlaveMethod::kDampedLeastSquares: return "damped_least_squares";
  }
  return "unknown";
}

Vector6 flange_pose_error(const RobotModel& model, const Joints& q, const Pose& X_B6_target) {
  const Pose X_B6 = flange_pose(model, q);
  Vector6 error;
  error.head<3>() = X_B6_target.translation() - X_B6.translation();
  const Eigen::AngleAxisd rotation(X_B6_target.linear() * X_B6.linear().transpose());
  error.tail<3>() = rotation.angle() * rotation.axis();
  return error;
}

SlaveStepResult slave_step(const RobotModel& model, const Joints& q_current,
                           const Pose& X_B6_target, const SlaveOptions& options) {
  const std::string structure = check_ik_structure(model);
  if (!structure.empty()) throw std::invalid_argument("slave_step: " + structure);
  if (!q_current.allFinite()) {
    return refuse(SlaveStatus::kRefusedInvalid, q_current, "current joint vector is not finite");
  }
  if (!geometry::is_finite(X_B6_target)) {
    return refuse(SlaveStatus::kRefusedInvalid, q_current, "target pose is not finite");
  }
  if (const auto violation = check_joint_limits(model, q_current, kLimitTolerance)) {
    SlaveStepResult result = refuse(SlaveStatus::kRefusedInvalid, q_current,
                                    "current configuration outside the limits: " +
                                        violation->message);
    result.violation = violation;
    return result;
  }

  const Pose X_B6_now = flange_pose(model, q_current);
  const bool small =
      geometry::translation_distance(X_B6_now, X_B6_target) <= options.small_translation_m &&
      geometry::rotation_angle(X_B6_now, X_B6_target) <= options.small_rotation_rad;
  const bool try_dls = options.method == SlaveMethod::kDampedLeastSquares ||
                       (options.method == SlaveMethod::kAuto && small);

  SlaveStepResult result;
  bool have_candidate = false;
  if (try_dls) {
    const DlsOutcome dls = damped_least_squares(model, q_current, X_B6_target, options);
    if (dls.converged || options.method == SlaveMethod::kDampedLeastSquares) {
      result.status = SlaveStatus::kOk;
      result.q = dls.q;
      result.method_used = SlaveMethod::kDampedLeastSquares;
      have_candidate = true;
    }
  }
  if (!have_candidate) {
    result = analytic_step(model, q_current, X_B6_target, options);
    if (!result.ok()) return result;
  }

  if (const auto violation = check_joint_limits(model, result.q, kLimitTolerance)) {
    SlaveStepResult refused = refuse(SlaveStatus::kRefusedJointLimit, q_current,
                                     "refused: " + violation->message);
    refused.violation = violation;
    refused.method_used = result.method_used;
    refused.branch = branch_of(model, q_current);
    return refused;
  }
  int joint = 0;
  const double step = max_joint_step(result.q, q_current, &joint);
  if (step > options.max_joint_step_rad) {
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer),
                  "refused: joint %d would move %.3f rad in one step (limit %.3f rad)", joint, step,
                  options.max_joint_step_rad);
    SlaveStepResult refused = refuse(SlaveStatus::kRefusedJointStep, q_current, buffer);
    refused.method_used = result.method_used;
    refused.branch = branch_of(model, q_current);
    return refused;
  }
  const Vector6 error = flange_pose_error(model, result.q, X_B6_target);
  result.position_error_m = error.head<3>().norm();
  result.rotation_error_rad = error.tail<3>().norm();
  result.branch = branch_of(model, result.q);
  return result;
}

SlaveStepResult slave_step_tool(const RobotModel& model, const Joints& q_current,
                                const Pose& X_BT_target, const SlaveOptions& options) {
  return slave_step(model, q_current, X_BT_target * model.X_6T.inverse(), options);
}

}  // namespace teleprog::robot
