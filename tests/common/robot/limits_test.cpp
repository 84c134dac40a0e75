#include "common/robot/limits.h"

#include "common/robot/kinematics.h"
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

TEST(JointLimits, AJointBeyondItsUpperLimitIsNamedWithValueAndLimit) {
  Joints q = Joints::Zero();
  q(2) = 2.50;
  const auto violation = check_joint_limits(puma(), q);
  ASSERT_TRUE(violation.has_value());
  EXPECT_EQ(violation->joint, 3);
  EXPECT_DOUBLE_EQ(violation->value_rad, 2.50);
  EXPECT_DOUBLE_EQ(violation->lower_rad, -2.356194);
  EXPECT_DOUBLE_EQ(violation->upper_rad, 2.356194);
  EXPECT_EQ(violation->message, "joint 3 at 2.50 rad beyond upper limit 2.356 rad");
}

TEST(JointLimits, AJointBelowItsLowerLimitIsNamed) {
  Joints q = Joints::Zero();
  q(1) = -2.0;
  const auto violation = check_joint_limits(puma(), q);
  ASSERT_TRUE(violation.has_value());
  EXPECT_EQ(violation->message, "joint 2 at -2.00 rad beyond lower limit -1.920 rad");
}

TEST(JointLimits, NotANumberIsAViolation) {
  Joints q = Joints::Zero();
  q(5) = std::numeric_limits<double>::quiet_NaN();
  const auto violation = check_joint_limits(puma(), q);
  ASSERT_TRUE(violation.has_value());
  EXPECT_EQ(violation->joint, 6);
  EXPECT_EQ(violation->message, "joint 6 at nan rad is not finite");
}

TEST(JointLimits, TheFirstViolatedJointIsReportedAndAllCanBeListed) {
  Joints q = Joints::Zero();
  q(4) = 1.8;
  q(0) = -3.0;
  EXPECT_EQ(check_joint_limits(puma(), q)->joint, 1);
  const auto all = joint_limit_violations(puma(), q);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[1].message, "joint 5 at 1.80 rad beyond upper limit 1.745 rad");
}

TEST(JointLimits, ValuesOnTheLimitAreInsideAndTheToleranceAbsorbsRoundOff) {
  Joints q = Joints::Zero();
  q(2) = 2.356194;
  EXPECT_FALSE(check_joint_limits(puma(), q).has_value());
  q(2) = 2.356194 + 1e-13;
  EXPECT_TRUE(check_joint_limits(puma(), q).has_value());
  EXPECT_FALSE(check_joint_limits(puma(), q, 1e-12).has_value());
}

TEST(JointLimits, TheNominalConfigurationQnLiesBeyondJoint3sLimit) {
  // qn has q3 = pi while joint 3 stops at 135 deg in this data set.
  const auto violation = check_joint_limits(puma(), puma().configuration("qn"));
  ASSERT_TRUE(violation.has_value());
  EXPECT_EQ(violation->message, "joint 3 at 3.14 rad beyond upper limit 2.356 rad");
  EXPECT_FALSE(check_joint_limits(puma(), puma().configuration("qz")).has_value());
  EXPECT_FALSE(check_joint_limits(puma(), puma().configuration("qr")).has_value());
  EXPECT_FALSE(check_joint_limits(puma(), puma().configuration("qs")).has_value());
}

TEST(Workspace, ATargetWithinLimitsIsReachableAndListsItsBranches) {
  const RobotModel& m = puma();
  const Joints q = (Joints() << 0.2, -0.5, 0.7, 0.1, 0.6, 0.3).finished();
  const WorkspaceCheck check = check_workspace(m, flange_pose(m, q));
  EXPECT_TRUE(check.ok());
  EXPECT_EQ(check.message, "");
  bool own = false;
  for (const auto& code : check.branches_within_limits) own = own || code == branch_of(m, q);
  EXPECT_TRUE(own);
}

TEST(Workspace, ATargetBeyondTheReachSphereSaysSo) {
  const WorkspaceCheck check =
      check_workspace(puma(), geometry::make_pose(Matrix3::Identity(), Vector3(0.0, 1.2, 1.5)));
  EXPECT_EQ(check.status, WorkspaceStatus::kBeyondReach);
  EXPECT_NE(check.message.find("beyond the reach"), std::string::npos) << check.message;
  EXPECT_STREQ(to_string(check.status), "beyond_reach");
}

TEST(Workspace, ATargetOnTheBaseAxisIsInsideTheShoulderOffset) {
  const WorkspaceCheck check =
      check_workspace(puma(), geometry::make_pose(Matrix3::Identity(), Vector3(0.0, 0.0, 1.2)));
  EXPECT_EQ(check.status, WorkspaceStatus::kInsideShoulderOffset);
  EXPECT_NE(check.message.find("inside the shoulder offset"), std::string::npos) << check.message;
}

TEST(Workspace, ATargetNearTheShoulderIsTooClose) {
  // Wrist centre 0.15005 m off the joint 1 axis (r = 0) at shoulder height: planar distance 0,
  // below |a2 - sqrt(a3^2 + d4^2)| = 0.48 mm.
  const RobotModel& m = puma();
  const Pose target = geometry::make_pose(Matrix3::Identity(),
                                          Vector3(0.0, -m.dh[2].d_m, m.dh[0].d_m - 0.0));
  const WorkspaceCheck check = check_workspace(m, target);
  EXPECT_EQ(check.status, WorkspaceStatus::kTooCloseToShoulder);
  EXPECT_NE(check.message.find("nearer than the minimum reach"), std::string::npos) << check.message;
}

TEST(Workspace, AGeometricallyReachableTargetOutsideEveryBranchsLimitsListsEachViolation) {
  const RobotModel& m = puma();
  // Wrist centre straight behind the base, low (z = 0.3 m, 0.37 m below the shoulder), tool
  // pointing back at the pedestal: the right arm needs q1 beyond -160 deg, the left arm bends
  // the shoulder below -110 deg.
  const Pose target = geometry::make_pose(Matrix3::Identity(), Vector3(-0.45, 0.0, 0.3));
  const IkResult ik = inverse_kinematics(m, target);
  ASSERT_TRUE(ik.reachable()) << ik.message;
  const WorkspaceCheck check = check_workspace(m, target);
  EXPECT_EQ(check.status, WorkspaceStatus::kNoSolutionWithinLimits) << check.message;
  EXPECT_TRUE(check.branches_within_limits.empty());
  for (const auto& code : all_branches()) {
    EXPECT_NE(check.message.find(code + ": joint "), std::string::npos) << code << ": " << check.message;
  }
}

}  // namespace
}  // namespace teleprog::robot
