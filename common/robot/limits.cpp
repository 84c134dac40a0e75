#include "common/robot/limits.h"

#include "common/robot/kinematics.h"

#include <cmath>
#include <cstdio>

namespace teleprog::robot {
namespace {

std::optional<LimitViolation> check_one(const RobotModel& model, const Joints& q, int j,
                                        double tolerance_rad) {
  const JointLimit& limit = model.limits[static_cast<std::size_t>(j)];
  const double value = q(j);
  LimitViolation violation{j + 1, value, limit.lower_rad, limit.upper_rad, ""};
  char buffer[160];
  if (!std::isfinite(value)) {
    std::snprintf(buffer, sizeof(buffer), "joint %d at %g rad is not finite", j + 1, value);
  } else if (value > limit.upper_rad + tolerance_rad) {
    std::snprintf(buffer, sizeof(buffer), "joint %d at %.2f rad beyond upper limit %.3f rad",
                  j + 1, value, limit.upper_rad);
  } else if (value < limit.lower_rad - tolerance_rad) {
    std::snprintf(buffer, sizeof(buffer), "joint %d at %.2f rad beyond lower limit %.3f rad",
                  j + 1, value, limit.lower_rad);
  } else {
    return std::nullopt;
  }
  violation.message = buffer;
  return violation;
}

}  // namespace

std::optional<LimitViolation> check_joint_limits(const RobotModel& model, const Joints& q,
                                                 double tolerance_rad) {
  for (int j = 0; j < kJointCount; ++j) {
    if (auto violation = check_one(model, q, j, tolerance_rad)) return violation;
  }
  return std::nullopt;
}

std::vector<LimitViolation> joint_limit_violations(const RobotModel& model, const Joints& q,
                                                   double tolerance_rad) {
  std::vector<LimitViolation> result;
  for (int j = 0; j < kJointCount; ++j) {
    if (auto violation = check_one(model, q, j, tolerance_rad)) result.push_back(*violation);
  }
  return result;
}

const char* to_string(WorkspaceStatus status) {
  switch (status) {
    case WorkspaceStatus::kReachable: return "reachable";
    case WorkspaceStatus::kBeyondReach: return "beyond_reach";
    case WorkspaceStatus::kTooCloseToShoulder: return "too_close_to_shoulder";
    case WorkspaceStatus::kInsideShoulderOffset: return "inside_shoulder_offset";
    case WorkspaceStatus::kNoSolutionWithinLimits: return "no_solution_within_limits";
    case WorkspaceStatus::kInvalidPose: return "invalid_pose";
  }
  return "unknown";
}

WorkspaceCheck check_workspace(const RobotModel& model, const geometry::Pose& X_B6) {
  WorkspaceCheck check;
  const IkResult ik = inverse_kinematics(model, X_B6);
  switch (ik.reach) {
    case Reach::kReachable: break;
    case Reach::kBeyondReach: check.status = WorkspaceStatus::kBeyondReach; break;
    case Reach::kTooCloseToShoulder: check.status = WorkspaceStatus::kTooCloseToShoulder; break;
    case Reach::kInsideShoulderOffset:
      check.status = WorkspaceStatus::kInsideShoulderOffset;
      break;
    case Reach::kInvalidPose: check.status = WorkspaceStatus::kInvalidPose; break;
  }
  if (!ik.reachable()) {
    check.message = ik.message;
    return check;
  }
  std::string reasons;
  for (const auto& solution : ik.solutions) {
    if (solution.within_limits) {
      check.branches_within_limits.push_back(solution.branch);
    } else {
      reasons += (reasons.empty() ? "" : "; ") + solution.branch + ": " +
                 solution.violation->message;
    }
  }
  if (check.branches_within_limits.empty()) {
    check.status = WorkspaceStatus::kNoSolutionWithinLimits;
    check.message = "no inverse kinematics solution within the joint limits (" + reasons + ")";
  } else {
    check.status = WorkspaceStatus::kReachable;
  }
  return check;
}

}  // namespace teleprog::robot
