#include "common/robot/slave.h"

#include "tests/common/robot/test_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace teleprog::robot {
namespace {

using geometry::Matrix3;
using geometry::Pose;
using geometry::Vector3;
using testing::puma;

const Joints kDextrous = (Joints() << 0.2, -0.5, 0.7, 0.1, 0.6, 0.3).finished();

Pose moved(const Pose& X_B6, const Vector3& dp, const Vector3& axis, double angle) {
  Pose result = X_B6;
  result.translation() += dp;
  result.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix() * X_B6.linear();
  return result;
}

TEST(SlaveStep, ASmallDisplacementIsTrackedByDampedLeastSquaresOnTheSameBranch) {
  const RobotModel& m = puma();
  const Pose target = moved(flange_pose(m, kDextrous), {0.002, -0.001, 0.001}, {1, 2, 3}, 0.01);
  const SlaveStepResult step = slave_step(m, kDextrous, target);
  ASSERT_TRUE(step.ok()) << step.message;
  EXPECT_EQ(step.method_used, SlaveMethod::kDampedLeastSquares);
  EXPECT_EQ(step.branch, branch_of(m, kDextrous));
  EXPECT_LT(step.position_error_m, 1e-9);
  EXPECT_LT(step.rotation_error_rad, 1e-9);
  EXPECT_LT((step.q - kDextrous).cwiseAbs().maxCoeff(), 0.05);  // a small joint motion
}

TEST(SlaveStep, ALargeDisplacementUsesTheClosedFormOnTheCurrentBranch) {
  const RobotModel& m = puma();
  const Pose target = moved(flange_pose(m, kDextrous), {0.1, 0.05, -0.08}, {0, 1, 0}, 0.4);
  const SlaveStepResult step = slave_step(m, kDextrous, target);
  ASSERT_TRUE(step.ok()) << step.message;
  EXPECT_EQ(step.method_used, SlaveMethod::kAnalytic);
  EXPECT_EQ(step.branch, branch_of(m, kDextrous));
  // Closed form: round-off only.
  EXPECT_LT(step.position_error_m, 1e-12);
  EXPECT_LT(step.rotation_error_rad, 1e-12);
}

TEST(SlaveStep, AStepThatWouldPassAJointLimitIsRefusedNamingTheJoint) {
  const RobotModel& m = puma();
  Joints q = kDextrous;
  q(4) = 1.70;
  Joints beyond = q;
  beyond(4) = 1.90;  // joint 5 stops at 1.745 rad
  const SlaveStepResult step = slave_step(m, q, flange_pose(m, beyond));
  EXPECT_EQ(step.status, SlaveStatus::kRefusedJointLimit);
  EXPECT_EQ(step.q, q);  // the slave does not move
  ASSERT_TRUE(step.violation.has_value());
  EXPECT_EQ(step.violation->joint, 5);
  EXPECT_EQ(step.message, "refused on branch " + branch_of(m, q) +
                              ": joint 5 at 1.90 rad beyond upper limit 1.745 rad");
}

TEST(SlaveStep, ASmallStepAcrossALimitIsRefusedToo) {
  const RobotModel& m = puma();
  Joints q = kDextrous;
  q(4) = 1.74;
  Joints beyond = q;
  beyond(4) = 1.75;
  SlaveOptions options;
  options.method = SlaveMethod::kDampedLeastSquares;
  const SlaveStepResult step = slave_step(m, q, flange_pose(m, beyond), options);
  EXPECT_EQ(step.status, SlaveStatus::kRefusedJointLimit);
  EXPECT_EQ(step.message, "refused: joint 5 at 1.75 rad beyond upper limit 1.745 rad");
  EXPECT_EQ(step.q, q);
}

TEST(SlaveStep, ATargetOutsideTheWorkspaceIsRefusedSayingSo) {
  const RobotModel& m = puma();
  const Pose target = geometry::make_pose(Matrix3::Identity(), Vector3(1.2, 0.0, 0.9));
  const SlaveStepResult step = slave_step(m, kDextrous, target);
  EXPECT_EQ(step.status, SlaveStatus::kRefusedWorkspace);
  EXPECT_NE(step.message.find("target outside the workspace: wrist centre lies"), std::string::npos)
      << step.message;
  EXPECT_EQ(step.q, kDextrous);
}

TEST(SlaveStep, ACurrentConfigurationOutsideTheLimitsIsInvalid) {
  const RobotModel& m = puma();
  const SlaveStepResult step = slave_step(m, m.configuration("qn"), flange_pose(m, kDextrous));
  EXPECT_EQ(step.status, SlaveStatus::kRefusedInvalid);
  EXPECT_EQ(step.message,
            "current configuration outside the limits: joint 3 at 3.14 rad beyond upper limit 2.356 rad");
}

TEST(SlaveStep, AJumpLargerThanTheStepLimitIsRefused) {
  const RobotModel& m = puma();
  SlaveOptions options;
  options.max_joint_step_rad = 0.1;
  const Pose target = moved(flange_pose(m, kDextrous), {0.1, 0.05, -0.08}, {0, 1, 0}, 0.4);
  const SlaveStepResult step = slave_step(m, kDextrous, target, options);
  EXPECT_EQ(step.status, SlaveStatus::kRefusedJointStep);
  EXPECT_NE(step.message.find("rad in one step (limit 0.100 rad)"), std::string::npos) << step.message;
}

TEST(SlaveStep, ThroughTheWristSingularityTheWristMayFlipToTheNearestSolution) {
  const RobotModel& m = puma();
  Joints q = kDextrous;
  q(4) = 0.0;  // wrist singular: the n/f letter is ambiguous here
  Joints next = q;
  next(4) = -0.3;  // sin(q5) < 0: the "f" branch
  next(3) += 0.05;
  const SlaveStepResult step = slave_step(m, q, flange_pose(m, next));
  ASSERT_TRUE(step.ok()) << step.message;
  EXPECT_EQ(step.branch[2], 'f');
  EXPECT_LT((step.q - next).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SlaveStep, ToolTargetsGoThroughTheToolTransform) {
  RobotModel m = puma();
  m.X_6T = geometry::make_pose(Matrix3::Identity(), Vector3(0, 0, 0.15));
  Joints goal = kDextrous;
  goal(0) += 0.3;
  const SlaveStepResult step = slave_step_tool(m, kDextrous, tool_pose(m, goal));
  ASSERT_TRUE(step.ok()) << step.message;
  EXPECT_LT((step.q - goal).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(SlaveStep, NonFiniteInputsAreRefused) {
  const RobotModel& m = puma();
  Joints q = kDextrous;
  q(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(slave_step(m, q, flange_pose(m, kDextrous)).status, SlaveStatus::kRefusedInvalid);
  Pose bad = flange_pose(m, kDextrous);
  bad.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(slave_step(m, kDextrous, bad).message, "target pose is not finite");
}

}  // namespace
}  // namespace teleprog::robot
