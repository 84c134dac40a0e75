#include "common/robot/kinematics.h"
#include "common/robot/limits.h"

#include "tests/common/robot/test_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace teleprog::robot {
namespace {

using geometry::Matrix3;
using geometry::Matrix6;
using geometry::Pose;
using geometry::Vector3;
using testing::puma;

constexpr double kPi = 3.14159265358979323846;

Matrix3 rot_y(double angle) { return Eigen::AngleAxisd(angle, Vector3::UnitY()).toRotationMatrix(); }
Matrix3 rot_z(double angle) { return Eigen::AngleAxisd(angle, Vector3::UnitZ()).toRotationMatrix(); }

// Hand derivation from the DH table (alpha = pi/2, 0, -pi/2, pi/2, -pi/2, 0; a1 = d2 = 0;
// a4 = a5 = a6 = d5 = d6 = 0). Frame 1 has x1 = Rz(q1) x0, y1 = z0, z1 = -Rz(q1) y0. Joints 2 and
// 3 turn about z1 (parallel axes), so the elbow o2 = o1 + a2 (c2 x1 + s2 y1), o3 = o2 + d3 z1 +
// a3 (c23 x1 + s23 y1), and the forearm axis z3 = -s23 x1 + c23 y1 carries the wrist centre
// o4 = o3 + d4 z3 (= o5 = o6). Hence the flange position
//   p = Rz(q1) (a2 c2 + a3 c23 - d4 s23, -d3, 0) + (0, 0, d1 + a2 s2 + a3 s23 + d4 c23).
// With q4 = q6 = 0 the rotation is R = Rx(pi/2) Rz(q23) Rx(-pi/2) Rx(pi/2) Rz(q5) Rx(-pi/2)
// (behind Rz(q1)), and Rx(pi/2) Rz(t) Rx(-pi/2) = rotation by t about -y:
//   R = Rz(q1) Ry(-(q2 + q3 + q5)).
Vector3 hand_flange_position(const RobotModel& m, const Joints& q) {
  const double d1 = m.dh[0].d_m, a2 = m.dh[1].a_m, d3 = m.dh[2].d_m, a3 = m.dh[2].a_m;
  const double d4 = m.dh[3].d_m;
  const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
  const double c23 = std::cos(q(1) + q(2)), s23 = std::sin(q(1) + q(2));
  return rot_z(q(0)) * Vector3(a2 * c2 + a3 * c23 - d4 * s23, -d3, 0.0) +
         Vector3(0.0, 0.0, d1 + a2 * s2 + a3 * s23 + d4 * c23);
}

Matrix3 hand_flange_rotation_q4_q6_zero(const Joints& q) {
  return rot_z(q(0)) * rot_y(-(q(1) + q(2) + q(4)));
}

// Uniform within the joint limits, shrunk by 1% so no sample sits on a limit.
Joints random_q(std::mt19937& rng, const RobotModel& m) {
  Joints q;
  for (int j = 0; j < 6; ++j) {
    const auto& limit = m.limits[static_cast<std::size_t>(j)];
    std::uniform_real_distribution<double> dist(0.99 * limit.lower_rad, 0.99 * limit.upper_rad);
    q(j) = dist(rng);
  }
  return q;
}

double max_wrapped_difference(const Joints& a, const Joints& b) {
  double worst = 0.0;
  for (int j = 0; j < 6; ++j) worst = std::max(worst, std::abs(wrap_to_pi(a(j) - b(j))));
  return worst;
}

// The default start the workcell and the station share: within the limits, and its flange where
// default_start_X_W6 says (1e-9: IK round-off), for a base placed away from W's origin too.
TEST(DefaultStart, PutsTheFlangeDownAtTheDefaultPointWithinTheLimits) {
  robot::RobotModel m = puma();
  m.X_WB.translation() = Vector3(0.2, -0.1, 0.75);
  const robot::Joints q = robot::default_start_configuration(m);
  EXPECT_FALSE(robot::check_joint_limits(m, q, 0.0).has_value());
  const Pose X_W6 = m.X_WB * robot::flange_pose(m, q);
  EXPECT_LT((X_W6.matrix() - robot::default_start_X_W6(m).matrix()).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_TRUE(X_W6.translation().isApprox(m.X_WB * robot::default_start_p_BoFo_B(), 1e-9));
}

TEST(ForwardKinematics, QzPutsTheFlangeAtA2PlusA3MinusD3D1PlusD4WithIdentityRotation) {
  const RobotModel& m = puma();
  const Pose X_B6 = flange_pose(m, m.configuration("qz"));
  const Vector3 expected(m.dh[1].a_m + m.dh[2].a_m, -m.dh[2].d_m, m.dh[0].d_m + m.dh[3].d_m);
  // Only round-off separates the matrix product from the hand formula.
  EXPECT_LT((X_B6.translation() - expected).norm(), 1e-12);
  // By hand with the file's numbers: (0.4318 + 0.0203, -0.15005, 0.67183 + 0.4318).
  EXPECT_LT((X_B6.translation() - Vector3(0.4521, -0.15005, 1.10363)).norm(), 1e-12);
  // alpha is pi/2 to 13 digits in the file, so the rotation is the identity to ~1e-13.
  EXPECT_LT((X_B6.linear() - Matrix3::Identity()).norm(), 1e-12);
}

TEST(ForwardKinematics, QzPlacesEveryLinkFrameWhereTheDhChainPutsIt) {
  const RobotModel& m = puma();
  const FkResult fk = forward_kinematics(m, m.configuration("qz"));
  const double d1 = m.dh[0].d_m, a2 = m.dh[1].a_m, d3 = m.dh[2].d_m, a3 = m.dh[2].a_m;
  const double d4 = m.dh[3].d_m;
  const std::array<Vector3, 6> origins = {Vector3(0, 0, d1),           Vector3(a2, 0, d1),
                                          Vector3(a2 + a3, -d3, d1),    Vector3(a2 + a3, -d3, d1 + d4),
                                          Vector3(a2 + a3, -d3, d1 + d4), Vector3(a2 + a3, -d3, d1 + d4)};
  // z axes: z0 rotated by Rx(pi/2) gives z1 = -y0; z2 = z1; Rx(-pi/2) brings z3 back to z0, ...
  const std::array<Vector3, 6> z_axes = {-Vector3::UnitY(), -Vector3::UnitY(), Vector3::UnitZ(),
                                         -Vector3::UnitY(), Vector3::UnitZ(),  Vector3::UnitZ()};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_LT((fk.X_BL[i].translation() - origins[i]).norm(), 1e-12) << "frame " << i + 1;
    EXPECT_LT((fk.X_BL[i].linear().col(2) - z_axes[i]).norm(), 1e-12) << "frame " << i + 1;
  }
}

TEST(ForwardKinematics, NamedConfigurationsMatchTheHandDerivedClosedForm) {
  const RobotModel& m = puma();
  for (const auto& named : m.named_configurations) {
    const Pose X_B6 = flange_pose(m, named.q);
    // Round-off only: both sides evaluate the same trigonometry.
    EXPECT_LT((X_B6.translation() - hand_flange_position(m, named.q)).norm(), 1e-12) << named.name;
    EXPECT_LT((X_B6.linear() - hand_flange_rotation_q4_q6_zero(named.q)).norm(), 1e-12)
        << named.name;
  }
}

TEST(ForwardKinematics, QrStandsTheArmUprightAndQnPointsTheToolForward) {
  const RobotModel& m = puma();
  const double d1 = m.dh[0].d_m, a2 = m.dh[1].a_m, d3 = m.dh[2].d_m, a3 = m.dh[2].a_m;
  const double d4 = m.dh[3].d_m;
  // The file writes pi/2 as 1.570796 (error 3.3e-7 rad); over a2 + d4 that moves the flange by
  // at most ~3e-7 m, so 1e-6 m is the tolerance for the exact-angle values.
  const Pose X_qr = flange_pose(m, m.configuration("qr"));
  EXPECT_LT((X_qr.translation() - Vector3(a3, -d3, d1 + a2 + d4)).norm(), 1e-6);
  EXPECT_LT((X_qr.linear() - Matrix3::Identity()).norm(), 1e-6);
  // qn = (0, pi/4, pi, 0, pi/4, 0): c2 = s2 = 1/sqrt2, c23 = s23 = -1/sqrt2, and
  // q2 + q3 + q5 = 3pi/2, so R = Ry(-3pi/2) = Ry(pi/2): the approach z6 is +x0.
  const double h = std::sqrt(0.5);
  const Pose X_qn = flange_pose(m, m.configuration("qn"));
  EXPECT_LT((X_qn.translation() - Vector3(h * (a2 - a3 + d4), -d3, d1 + h * (a2 - a3 - d4))).norm(),
            1e-6);
  EXPECT_LT((X_qn.linear().col(2) - Vector3::UnitX()).norm(), 1e-6);
  EXPECT_LT((X_qn.translation() - Vector3(0.5963031, -0.15005, 0.6574757)).norm(), 1e-6);
}

TEST(ForwardKinematics, ToolFrameComposesOnTheFlange) {
  RobotModel m = puma();
  m.X_6T = geometry::make_pose(rot_z(0.3), Vector3(0.01, -0.02, 0.15));
  const Joints q = m.configuration("qn");
  const FkResult fk = forward_kinematics(m, q);
  EXPECT_TRUE(fk.X_BT.isApprox(fk.X_B6() * m.X_6T, 1e-14));
  EXPECT_TRUE(tool_pose(m, q).isApprox(fk.X_BT, 1e-14));
  // The tool point 0.15 m along the approach (+x0 at qn) lies ahead of the flange.
  EXPECT_NEAR(fk.X_BT.translation().x() - fk.X_B6().translation().x(), 0.15, 1e-6);
}

TEST(Branches, NamedConfigurationsHaveTheExpectedBranchCodes) {
  const RobotModel& m = puma();
  // qz: upper arm forward, forearm straight up: the elbow lies below the shoulder-wrist line.
  EXPECT_EQ(branch_of(m, m.configuration("qz")), "rdn");
  // qn: upper arm 45 deg up, forearm pointing forward-down: elbow up.
  EXPECT_EQ(branch_of(m, m.configuration("qn")), "run");
  Joints q = m.configuration("qn");
  q(0) += kPi;  // turning the waist by pi and mirroring the arm makes it a left arm
  q(1) = kPi - q(1);
  q(2) = -q(2) - 2 * std::atan2(m.dh[3].d_m, m.dh[2].a_m);
  EXPECT_EQ(branch_of(m, q).substr(0, 2), "lu");
  EXPECT_TRUE(is_valid_branch("ldf"));
  EXPECT_FALSE(is_valid_branch("lxf"));
  EXPECT_FALSE(is_valid_branch("lu"));
}

TEST(InverseKinematics, AllEightBranchesReproduceThePoseOverRandomConfigurations) {
  const RobotModel& m = puma();
  std::mt19937 rng(20261214);
  int tested = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Joints q = random_q(rng, m);
    const SingularityMeasure near = singularity_measure(m, q);
    // Away from singularities (where a branch letter is ambiguous and acos/atan2 lose digits).
    if (near.shoulder < 1e-3 || near.elbow < 1e-3 || near.wrist < 1e-3) continue;
    ++tested;
    const Pose X_B6 = flange_pose(m, q);
    const IkResult ik = inverse_kinematics(m, X_B6);
    ASSERT_TRUE(ik.reachable()) << ik.message;
    ASSERT_EQ(ik.solutions.size(), 8u);
    std::set<std::string> codes;
    for (const auto& solution : ik.solutions) {
      codes.insert(solution.branch);
      const Pose X = flange_pose(m, solution.q);
      // 1e-9 m / 1e-9 rad: closed form, the residual is round-off (~1e-15) amplified by the
      // conditioning of acos/atan2 away from singularities.
      EXPECT_LT(geometry::translation_distance(X, X_B6), 1e-9) << solution.branch;
      EXPECT_LT((X.linear() - X_B6.linear()).norm(), 1e-9) << solution.branch;
      EXPECT_EQ(branch_of(m, solution.q), solution.branch);
      EXPECT_EQ(solution.within_limits, !check_joint_limits(m, solution.q, 1e-12).has_value());
    }
    EXPECT_EQ(codes.size(), 8u);
    // The solution on q's own branch is q itself (up to 2 pi on each joint).
    const IkSolution* own = ik.find(branch_of(m, q));
    ASSERT_NE(own, nullptr);
    EXPECT_LT(max_wrapped_difference(own->q, q), 1e-8) << branch_of(m, q);
  }
  EXPECT_GT(tested, 400);  // the filter must not hide the test
}

TEST(InverseKinematics, RoundTripHoldsWithJointOffsetsAndAFlangeOffsetD6) {
  RobotModel m = puma();
  m.dh[1].offset_rad = 0.3;
  m.dh[4].offset_rad = -0.2;
  m.dh[5].d_m = 0.05;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Joints q = random_q(rng, m);
    const SingularityMeasure near = singularity_measure(m, q);
    if (near.shoulder < 1e-3 || near.elbow < 1e-3 || near.wrist < 1e-3) continue;
    const Pose X_B6 = flange_pose(m, q);
    const IkResult ik = inverse_kinematics(m, X_B6);
    ASSERT_TRUE(ik.reachable());
    for (const auto& solution : ik.solutions) {
      EXPECT_LT(geometry::translation_distance(flange_pose(m, solution.q), X_B6), 1e-9);
      EXPECT_LT((flange_pose(m, solution.q).linear() - X_B6.linear()).norm(), 1e-9);
    }
    EXPECT_LT(max_wrapped_difference(ik.find(branch_of(m, q))->q, q), 1e-8);
  }
}

TEST(InverseKinematics, ToolTargetsAreSolvedThroughTheToolTransform) {
  RobotModel m = puma();
  m.X_6T = geometry::make_pose(rot_y(0.2), Vector3(0.0, 0.03, 0.12));
  const Joints q = (Joints() << 0.2, -0.4, 0.3, 0.5, 0.6, -0.7).finished();
  const IkResult ik = inverse_kinematics_tool(m, tool_pose(m, q));
  const IkSolution* own = ik.find(branch_of(m, q));
  ASSERT_NE(own, nullptr);
  EXPECT_LT(max_wrapped_difference(own->q, q), 1e-9);
}

TEST(InverseKinematics, ABranchFilterReturnsOnlyThatBranch) {
  const RobotModel& m = puma();
  IkOptions options;
  options.branch = "ldf";
  const IkResult ik = inverse_kinematics(m, flange_pose(m, m.configuration("qn")), options);
  ASSERT_EQ(ik.solutions.size(), 1u);
  EXPECT_EQ(ik.solutions[0].branch, "ldf");
  options.branch = "xyz";
  EXPECT_THROW(inverse_kinematics(m, Pose::Identity(), options), std::invalid_argument);
}

TEST(InverseKinematics, TheReferencePicksTheTwoPiShiftOfTheWristNearestIt) {
  const RobotModel& m = puma();
  // Joint 4 and 6 range over +-266 deg: q4 = 4 rad and q4 = 4 - 2 pi give the same pose.
  const Joints q = (Joints() << 0.1, -0.3, 0.4, 4.0, 0.5, -4.2).finished();
  const Pose X_B6 = flange_pose(m, q);
  const IkResult plain = inverse_kinematics(m, X_B6);
  const IkSolution* wrapped = plain.find(branch_of(m, q));
  EXPECT_NEAR(wrapped->q(3), 4.0 - 2 * kPi, 1e-9);  // default: wrapped to (-pi, pi]
  EXPECT_NEAR(wrapped->q(5), -4.2 + 2 * kPi, 1e-9);
  IkOptions options;
  options.reference = q;
  const IkResult near = inverse_kinematics(m, X_B6, options);
  EXPECT_LT((near.find(branch_of(m, q))->q - q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(InverseKinematics, AtTheWristSingularityQ4KeepsTheReferenceAndQ6TakesTheRest) {
  const RobotModel& m = puma();
  const Joints q = (Joints() << 0.1, -0.3, 0.4, 0.7, 0.0, 0.2).finished();
  IkOptions options;
  options.reference = q;
  const IkResult ik = inverse_kinematics(m, flange_pose(m, q), options);
  const IkSolution* n = ik.find(branch_of(m, q));
  ASSERT_NE(n, nullptr);
  EXPECT_LT((n->q - q).cwiseAbs().maxCoeff(), 1e-9);
  for (const auto& solution : ik.solutions) {
    EXPECT_LT(geometry::translation_distance(flange_pose(m, solution.q), flange_pose(m, q)), 1e-9);
  }
}

TEST(InverseKinematics, UnreachableTargetsSayWhichBoundary) {
  const RobotModel& m = puma();
  const IkResult far = inverse_kinematics(m, geometry::make_pose(Matrix3::Identity(), {1.5, 0, 1}));
  EXPECT_EQ(far.reach, Reach::kBeyondReach);
  EXPECT_TRUE(far.solutions.empty());
  EXPECT_NE(far.message.find("beyond the reach 0.8641 m"), std::string::npos) << far.message;
  const IkResult axis = inverse_kinematics(m, geometry::make_pose(Matrix3::Identity(), {0.05, 0, 1}));
  EXPECT_EQ(axis.reach, Reach::kInsideShoulderOffset);
  EXPECT_NE(axis.message.find("0.0500 m from the joint 1 axis, inside the shoulder offset 0.15"),
            std::string::npos)
      << axis.message;
}

TEST(InverseKinematics, AModelWithoutThePumaStructureIsRefused) {
  RobotModel m = puma();
  m.dh[3].alpha_rad = 0.0;
  EXPECT_NE(check_ik_structure(m).find("alpha_4"), std::string::npos);
  EXPECT_THROW(inverse_kinematics(m, Pose::Identity()), std::invalid_argument);
}

// Central differences: truncation O(h^2) ~ 1e-12 and round-off ~ eps / h ~ 1e-10 for h = 1e-6.
void expect_jacobian_matches_finite_differences(const RobotModel& m, const Joints& q,
                                                JacobianPoint point) {
  const Matrix6 J = jacobian(m, q, point);
  const double h = 1e-6;
  const auto pose = [&](const Joints& qq) {
    return point == JacobianPoint::kTool ? tool_pose(m, qq) : flange_pose(m, qq);
  };
  for (int i = 0; i < 6; ++i) {
    Joints plus = q, minus = q;
    plus(i) += h;
    minus(i) -= h;
    const Pose Xp = pose(plus), Xm = pose(minus);
    const Vector3 v = (Xp.translation() - Xm.translation()) / (2 * h);
    const Eigen::AngleAxisd delta(Xp.linear() * Xm.linear().transpose());
    const Vector3 w = delta.angle() * delta.axis() / (2 * h);
    EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-8) << "column " << i;
    EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-8) << "column " << i;
  }
}

TEST(Jacobian, MatchesCentralFiniteDifferencesAtTheFlangeAndTheTool) {
  RobotModel m = puma();
  m.X_6T = geometry::make_pose(rot_y(0.4), Vector3(0.02, -0.01, 0.2));
  std::mt19937 rng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const Joints q = random_q(rng, m);
    expect_jacobian_matches_finite_differences(m, q, JacobianPoint::kFlange);
    expect_jacobian_matches_finite_differences(m, q, JacobianPoint::kTool);
  }
}

TEST(Singularity, ManipulabilityVanishesWithTheWristStraight) {
  const RobotModel& m = puma();
  const Joints q = (Joints() << 0.3, -0.5, 0.6, 0.4, 0.0, -0.2).finished();
  const SingularityMeasure s = singularity_measure(m, q);
  // Columns 4 and 6 coincide exactly ([0; z3]), so only round-off remains.
  EXPECT_LT(s.manipulability, 1e-14);
  EXPECT_LT(s.min_singular_value, 1e-14);
  EXPECT_EQ(s.nearest, "wrist");
  EXPECT_LT(s.wrist, 1e-15);
}

TEST(Singularity, ManipulabilityVanishesAtFullStretch) {
  const RobotModel& m = puma();
  const double beta = std::atan2(m.dh[3].d_m, m.dh[2].a_m);
  const Joints q = (Joints() << 0.3, 0.2, -beta, 0.4, 0.8, -0.2).finished();
  const SingularityMeasure s = singularity_measure(m, q);
  // The wrist centre's 3x3 block loses rank (upper arm and forearm aligned): round-off only.
  EXPECT_LT(s.manipulability, 1e-14);
  EXPECT_LT(s.min_singular_value, 1e-14);
  EXPECT_EQ(s.nearest, "elbow");
}

TEST(Singularity, ManipulabilityVanishesWithTheWristCentreOnTheShoulderCylinder) {
  const RobotModel& m = puma();
  const double offset = m.dh[1].d_m + m.dh[2].d_m;
  // Wrist centre at distance d3 from the joint 1 axis: r = 0 for both arms.
  const Pose X_B6 = geometry::make_pose(rot_y(1.0), Vector3(0.0, -offset, m.dh[0].d_m + 0.5));
  const IkResult ik = inverse_kinematics(m, X_B6);
  ASSERT_TRUE(ik.reachable());
  const SingularityMeasure s = singularity_measure(m, ik.solutions[0].q);
  EXPECT_LT(s.manipulability, 1e-12);
  EXPECT_EQ(s.nearest, "shoulder");
}

TEST(Singularity, ADextrousConfigurationIsFarFromEverySingularity) {
  const RobotModel& m = puma();
  const Joints q = (Joints() << 0.0, -0.6, 0.9, 0.0, 0.9, 0.0).finished();
  const SingularityMeasure s = singularity_measure(m, q);
  EXPECT_GT(s.manipulability, 1e-3);
  EXPECT_GT(s.min_singular_value, 1e-2);
  EXPECT_EQ(s.nearest, "");
  EXPECT_GT(s.condition_number, 1.0);
  const SingularityMeasure cheap = singularity_proximity(m, q);
  EXPECT_EQ(cheap.shoulder, s.shoulder);
  EXPECT_EQ(cheap.elbow, s.elbow);
  EXPECT_EQ(cheap.wrist, s.wrist);
}

}  // namespace
}  // namespace teleprog::robot
