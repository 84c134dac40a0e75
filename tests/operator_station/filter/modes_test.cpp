// Seed §6 equations on worked cases (Eq. 12-29), frames of App. A.
#include "operator_station/filter/filter.h"

#include "common/geometry/rpy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace teleprog::filter {
namespace {

using world::ContactType;

constexpr double kDeg = M_PI / 180.0;
// Results are sums of a few products of unit vectors and millimetre inputs: 1e-12 m covers
// double rounding with a wide margin.
constexpr double kTol = 1e-12;

Constraint constraint(const Vector3& n, const Vector3& p, ContactType type = ContactType::face_face,
                      const Vector3& e = Vector3::Zero(), int object2 = 1) {
  Constraint c;
  c.n_W = n.normalized();
  c.p_EoC_W = p;
  c.e_W = e;
  c.type = type;
  c.object1 = 0;
  c.object2 = object2;
  return c;
}

// Rotation vector of RPY parameters (exact, via the matrix).
Vector3 rotvec(const Vector3& rpy) {
  const Eigen::AngleAxisd aa(geometry::rpy_to_matrix(rpy));
  return aa.angle() * aa.axis();
}

// Displacement of the contact point p (from the wrist) under a wrist displacement in W.
Vector3 point_motion(const Displacement& d_W, const Vector3& p) {
  return d_W.t + geometry::rpy_to_matrix(d_W.r) * p - p;
}

TEST(FreeModes, KeepTheParametersTheModeNames) {
  const Displacement d{Vector3(1, 2, 3), Vector3(0.1, 0.2, 0.3)};
  EXPECT_EQ(free_general(d).t, d.t);
  EXPECT_EQ(free_general(d).r, d.r);
  EXPECT_TRUE(free_freeze_position(d).t.isZero(0));
  EXPECT_EQ(free_freeze_position(d).r, d.r);
  EXPECT_EQ(free_freeze_orientation(d).t, d.t);
  EXPECT_TRUE(free_freeze_orientation(d).r.isZero(0));
}

TEST(SlideSingle, RemovesTheComponentIntoTheConstraintAndTheRotation) {
  bool breaking = true;
  const Displacement out =
      slide_single({Vector3(1e-3, 2e-3, -3e-3), Vector3(0.01, 0, 0)}, Vector3::UnitZ(), 2e-4, &breaking);
  EXPECT_NEAR((out.t - Vector3(1e-3, 2e-3, 0)).norm(), 0, kTol);
  EXPECT_TRUE(out.r.isZero(0));  // Eq. 12: orientation fixed
  EXPECT_FALSE(breaking);
}

TEST(SlideSingle, SurfaceTensionKeepsContactUnderASmallPull) {
  bool breaking = true;
  const Vector3 n = Vector3(1, 1, 1).normalized();
  const Vector3 tangent = Vector3(1, -1, 0).normalized() * 1e-3;
  const Displacement out = slide_single({tangent + 1.9e-4 * n, Vector3::Zero()}, n, 2e-4, &breaking);
  EXPECT_NEAR(out.t.dot(n), 0, kTol);
  EXPECT_NEAR((out.t - tangent).norm(), 0, kTol);
  EXPECT_FALSE(breaking);
}

TEST(SlideSingle, ADecisivePullBreaksTheContact) {
  bool breaking = false;
  const Vector3 t(1e-3, 0, 2.0e-4);  // exactly ε along n: Eq. 13's "otherwise"
  const Displacement out = slide_single({t, Vector3(0, 0, 0.1)}, Vector3::UnitZ(), 2e-4, &breaking);
  EXPECT_EQ(out.t, t);
  EXPECT_TRUE(out.r.isZero(0));
  EXPECT_TRUE(breaking);
}

TEST(SlideSingle, NeverMovesIntoTheConstraintForRandomCommands) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1e-3);
  for (int i = 0; i < 2000; ++i) {
    const Vector3 n = Vector3(g(rng), g(rng), g(rng)).normalized();
    const Displacement out = slide_single({Vector3(g(rng), g(rng), g(rng)), Vector3::Zero()}, n, 2e-4);
    EXPECT_GE(out.t.dot(n), -kTol);
    // Either on the surface or leaving it decisively.
    const double tn = out.t.dot(n);
    EXPECT_TRUE(std::abs(tn) <= kTol || tn >= 2e-4);
  }
}

TEST(Lambda, ZeroesConstrainedAndSmallAwayComponentsOnly) {
  const Vector3 n_tilde(0, 0.6, -0.8);
  const Vector3 t(5e-4, 1e-3, 1e-4);
  EXPECT_EQ(lambda(t, n_tilde, 0, 2e-4, 1e-9), 5e-4);  // ñ_x = 0: unconstrained
  EXPECT_EQ(lambda(t, n_tilde, 1, 2e-4, 1e-9), 0.0);   // along ñ_y > 0: into the constraint
  EXPECT_EQ(lambda(t, n_tilde, 2, 2e-4, 1e-9), 0.0);   // away by 1e-4 < ε: surface tension
  EXPECT_EQ(lambda(Vector3(0, 0, 3e-4), n_tilde, 2, 2e-4, 1e-9), 3e-4);  // away by more than ε
}

TEST(Procedure1, FilteringFrameFollowsStepThree) {
  // Table (n = z) and a wall facing -x; command mostly into the wall: the wall is primary.
  const ConstraintSet c = {constraint(Vector3::UnitZ(), Vector3(0, 0, -0.15)),
                           constraint(-Vector3::UnitX(), Vector3(0.05, 0, -0.1))};
  int primary = -1;
  const Matrix3 R = sliding_filter_frame(Vector3(1e-3, 1e-3, -1e-4), c, 1e-9, &primary);
  EXPECT_EQ(primary, 1);
  EXPECT_NEAR((R.col(2) - Vector3::UnitX()).norm(), 0, kTol);  // ñp = +x
  EXPECT_NEAR((R.col(1) - Vector3::UnitY()).norm(), 0, kTol);  // (ñp x ñj)* = x x -z = y
  EXPECT_NEAR((R.col(0) + Vector3::UnitZ()).norm(), 0, kTol);  // ((ñp x ñj) x ñp)* = -z
  EXPECT_NEAR((R.transpose() * R - Matrix3::Identity()).norm(), 0, kTol);
  EXPECT_NEAR(R.determinant(), 1.0, kTol);
}

TEST(Procedure1, SlidesAlongTheCornerOfTwoOrthogonalConstraints) {
  const ConstraintSet c = {constraint(Vector3::UnitZ(), Vector3(0, 0, -0.15)),
                           constraint(-Vector3::UnitX(), Vector3(0.05, 0, -0.1))};
  std::vector<char> breaking;
  const Displacement out = slide_multi({Vector3(1e-3, 1e-3, -1e-4), Vector3(0.1, 0, 0)}, c, 2e-4, 1e-9, &breaking);
  EXPECT_NEAR((out.t - Vector3(0, 1e-3, 0)).norm(), 0, kTol);
  EXPECT_TRUE(out.r.isZero(0));
  EXPECT_EQ(breaking, std::vector<char>({0, 0}));
  // Away from the wall along the table: the wall breaks, the table holds.
  const Displacement away = slide_multi({Vector3(-1e-3, 0, 1e-4), Vector3::Zero()}, c, 2e-4, 1e-9, &breaking);
  EXPECT_NEAR((away.t - Vector3(-1e-3, 0, 0)).norm(), 0, kTol);
  EXPECT_EQ(breaking, std::vector<char>({0, 1}));
}

TEST(Procedure1, TwoNonOrthogonalConstraintsKeepTheGrooveDirectionAndADecisivePull) {
  // V-groove: faces tilted ±30° about y; constraint normals point up and inwards.
  const double a = 30 * kDeg;
  const ConstraintSet c = {constraint(Vector3(std::sin(a), 0, std::cos(a)), Vector3(-0.02, 0, -0.1)),
                           constraint(Vector3(-std::sin(a), 0, std::cos(a)), Vector3(0.02, 0, -0.1))};
  // Hand computation (see Procedure 1): ñ1 = (-s, 0, -c) ties with ñ2 for t = (0, 0, T), so
  // p = 1, y_F = (ñ1 x ñ2)* = -y, x_F = (c, 0, -s); t_F = (-sT, 0, -cT), ñ1_F = (0, 0, 1),
  // ñ2_F = (2sc, 0, c² - s²): every component moves away by more than ε, so t' = t.
  const Displacement up = slide_multi({Vector3(0, 0, 1e-3), Vector3::Zero()}, c, 2e-4, 1e-9);
  EXPECT_NEAR((up.t - Vector3(0, 0, 1e-3)).norm(), 0, kTol);
  // Along the groove: untouched. Down into it: nothing.
  const Displacement along = slide_multi({Vector3(0, 1e-3, -1e-3), Vector3::Zero()}, c, 2e-4, 1e-9);
  EXPECT_NEAR((along.t - Vector3(0, 1e-3, 0)).norm(), 0, kTol);
  // A small pull up (below ε on the filtering axes) stays in the groove.
  const Displacement small = slide_multi({Vector3(0, 1e-3, 1e-4), Vector3::Zero()}, c, 2e-4, 1e-9);
  EXPECT_NEAR((small.t - Vector3(0, 1e-3, 0)).norm(), 0, kTol);
}

TEST(Procedure1, NeverMovesIntoAnyOfTwoOrThreeNonOrthogonalConstraints) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  int moved = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int k = 2 + trial % 2;
    ConstraintSet c;
    // Normals in a common half-space (a physically possible multi-contact: all push MO "up").
    for (int i = 0; i < k; ++i) {
      Vector3 n(g(rng), g(rng), std::abs(g(rng)) + 0.3);
      c.push_back(constraint(n, Vector3(g(rng), g(rng), -1).normalized() * 0.1));
    }
    const Vector3 t = Vector3(g(rng), g(rng), g(rng)) * 1e-3;
    std::vector<char> breaking;
    const Displacement out = slide_multi({t, Vector3(g(rng), 0, 0)}, c, 2e-4, 1e-9, &breaking);
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_GE(out.t.dot(c[i].n_W), -kTol) << "trial " << trial << " constraint " << i;
      EXPECT_EQ(breaking[i] != 0, out.t.dot(c[i].n_W) > 1e-9);
    }
    EXPECT_TRUE(out.r.isZero(0));
    if (!out.t.isZero(0)) ++moved;
  }
  EXPECT_GT(moved, 300);  // the filter is not trivially zero
}

TEST(Procedure1, ThreeConstraintsOfAnInsideCornerLeaveOnlyDecisiveRetreats) {
  // Table, wall facing -x, wall facing -y: pushing into the corner gives nothing; sliding out
  // along the table's diagonal (away from both walls) is kept; a small lift is dropped.
  const ConstraintSet c = {constraint(Vector3::UnitZ(), Vector3(0, 0, -0.15)),
                           constraint(-Vector3::UnitX(), Vector3(0.05, 0, -0.1)),
                           constraint(-Vector3(0.2, 1, 0).normalized(), Vector3(0, 0.05, -0.1))};
  EXPECT_TRUE(slide_multi({Vector3(1e-3, 1e-3, -1e-3), Vector3::Zero()}, c, 2e-4, 1e-9).t.isZero(kTol));
  const Displacement out = slide_multi({Vector3(-1e-3, -1e-3, 1e-4), Vector3::Zero()}, c, 2e-4, 1e-9);
  for (const auto& ci : c) EXPECT_GE(out.t.dot(ci.n_W), -kTol);
  EXPECT_NEAR(out.t.z(), 0, kTol);
  EXPECT_LT(out.t.x(), -5e-4);
}

TEST(TangentialFrame, IsEquation15AndRightHanded) {
  const Vector3 p(0.05, 0.02, -0.1), n = Vector3::UnitZ();
  const Matrix3 R = tangential_frame(p, n);
  EXPECT_NEAR((R.col(0) - (p.cross(n)).cross(p).normalized()).norm(), 0, kTol);
  EXPECT_NEAR((R.col(1) - (-p.cross(n)).normalized()).norm(), 0, kTol);
  EXPECT_NEAR((R.col(2) + p.normalized()).norm(), 0, kTol);
  EXPECT_NEAR(R.determinant(), 1.0, kTol);
  // Footnote 13: n || p still gives a rotation with z = -p*.
  const Matrix3 D = tangential_frame(Vector3(0, 0, -0.1), n);
  EXPECT_NEAR(D.determinant(), 1.0, kTol);
  EXPECT_NEAR((D.col(2) - Vector3::UnitZ()).norm(), 0, kTol);
}

TEST(ContactRotation, IsEquation18AndNeedsTheTranslationBelowTheTangentPlane) {
  const Vector3 p(0.0, 0.05, -0.1);
  const Matrix3 R = tangential_frame(p, Vector3::UnitZ());
  const double L = p.norm();
  // A wrist translation along x_T by 1 mm: Δθ_y = 1e-3 / |p| (Eq. 16).
  const Vector3 r1 = contact_rotation({R.col(0) * 1e-3, Vector3::Zero()}, p, R, 1.0);
  EXPECT_NEAR((r1 - Vector3(0, 1e-3 / L, 0)).norm(), 0, kTol);
  // Along y_T: Δθ_x = -t_y/|p|.
  const Vector3 r2 = contact_rotation({R.col(1) * 1e-3, Vector3::Zero()}, p, R, 1.0);
  EXPECT_NEAR((r2 - Vector3(-1e-3 / L, 0, 0)).norm(), 0, kTol);
  // A wrist rotation about z_T passes through; about x_T it does not (a).
  const Vector3 r_about_z = geometry::matrix_to_rpy(
      Eigen::AngleAxisd(0.01, R.col(2)).toRotationMatrix());
  const Vector3 r3 = contact_rotation({Vector3::Zero(), r_about_z}, p, R, 1.0);
  EXPECT_NEAR((r3 - Vector3(0, 0, 0.01)).norm(), 0, 1e-12);
  // Eq. 17: pulling the wrist away from the contact point (t.p < 0) does not pivot.
  const Vector3 r4 = contact_rotation({R.col(0) * 1e-3 - p.normalized() * 1e-4, Vector3::Zero()}, p, R, 1.0);
  EXPECT_TRUE(r4.isZero(0));
  // Footnote 15 clamp.
  const Vector3 r5 = contact_rotation({R.col(0) * 1.0, Vector3::Zero()}, p, R, 0.1);
  EXPECT_EQ(r5.y(), 0.1);
}

TEST(Upsilon, IsABidirectionalThreshold) {
  EXPECT_EQ(upsilon(0.002, 0.003), 0.0);
  EXPECT_EQ(upsilon(-0.002, 0.003), 0.0);
  EXPECT_EQ(upsilon(0.003, 0.003), 0.003);
  EXPECT_EQ(upsilon(-0.01, 0.003), -0.01);
}

// A wrist translation (tangent to the sphere about the contact point) whose Eq. 18 contact
// rotation is the small rotation vector w (w's component about -p must come from r instead).
Displacement wrist_command_for(const Vector3& w_C_wanted, const Vector3& p, const Vector3& n) {
  const Matrix3 R = tangential_frame(p, n);
  const double L = p.norm();
  const Vector3 t_T(w_C_wanted.y() * L, -w_C_wanted.x() * L, 0);
  const Vector3 r_T(0, 0, w_C_wanted.z());
  return {R * t_T, geometry::map_rpy(R.transpose(), r_T)};
}

TEST(PivotSingle, PointContactKeepsEveryRotationAndTheContactPointFixed) {
  FilterParams fp;
  const Constraint c = constraint(Vector3::UnitZ(), Vector3(0.05, 0.05, -0.15), ContactType::vertex_face);
  const Displacement d = wrist_command_for(Vector3(0.001, -0.002, 0.0015), c.p_EoC_W, c.n_W);
  bool ok = false;
  const Displacement out = pivot_single(d, c, fp, &ok);
  ASSERT_TRUE(ok);
  EXPECT_NEAR(point_motion(out, c.p_EoC_W).norm(), 0, 1e-15);  // the contact point is stuck
  // Every rotation survives: the wrist's rotation equals R_BC * w_C (to second order).
  const Matrix3 R = tangential_frame(c.p_EoC_W, c.n_W);
  // RPY parameters equal the rotation vector to first order; the BCH term ½|θ1||θ2| ~ 2e-6.
  EXPECT_NEAR((rotvec(out.r) - R * Vector3(0.001, -0.002, 0.0015)).norm(), 0, 5e-6);
}

TEST(PivotSingle, LineContactDropsSmallRotationsAboutETimesN) {
  FilterParams fp;
  fp.pivot_threshold_rad = 3e-3;
  const Vector3 e = Vector3::UnitY(), n = Vector3::UnitZ();
  const Constraint c = constraint(n, Vector3(0.05, 0.01, -0.15), ContactType::edge_face, e);
  const Vector3 exn = e.cross(n);
  const Matrix3 R = tangential_frame(c.p_EoC_W, n);
  // Wanted rotation in W: small about e x n (dropped), decisive about e, some about n.
  const Vector3 w_W = 2e-3 * exn + 8e-3 * e + 5e-3 * n;
  const Displacement d = wrist_command_for(R.transpose() * w_W, c.p_EoC_W, n);
  const Displacement out = pivot_single(d, c, fp);
  // The filtered rotation seen in the Eq. 19 frame {e x n, e, n}, built here independently.
  Matrix3 R_BF;
  R_BF << exn, e, n;
  const Vector3 r_F = geometry::map_rpy(R_BF, out.r);
  EXPECT_NEAR(r_F.x(), 0, 1e-12);  // Υ dropped it exactly
  // Kept parts: RPY vs rotation vector differ by the BCH term ½·8e-3·5e-3 = 2e-5.
  EXPECT_NEAR(r_F.y(), 8e-3, 5e-5);
  EXPECT_NEAR(r_F.z(), 5e-3, 5e-5);
  EXPECT_NEAR(point_motion(out, c.p_EoC_W).norm(), 0, 1e-15);
  // A decisive rotation about e x n is kept: the operator can break the line contact.
  const Displacement d2 = wrist_command_for(R.transpose() * (6e-3 * exn), c.p_EoC_W, n);
  EXPECT_NEAR(rotvec(pivot_single(d2, c, fp).r).dot(exn), 6e-3, 1e-5);  // RPY vs rotation vector, O(θ²)
}

TEST(PivotSingle, PlaneContactKeepsOnlyTheRotationAboutN) {
  FilterParams fp;
  const Vector3 n = Vector3(0, 0.3, 1).normalized();
  const Constraint c = constraint(n, Vector3(0.03, -0.02, -0.15), ContactType::face_face);
  const Matrix3 R = tangential_frame(c.p_EoC_W, n);
  const Vector3 a = n.unitOrthogonal(), b = n.cross(a);
  const Vector3 w_W = 1.5e-3 * a - 1.5e-3 * b + 0.02 * n;  // in-plane part |.| = 2.1e-3 < ξ on any axis
  const Displacement out = pivot_single(wrist_command_for(R.transpose() * w_W, c.p_EoC_W, n), c, fp);
  // Seen in the Eq. 22 frame (built here independently) only the z (n) rotation remains.
  Vector3 y = c.p_EoC_W.cross(n).normalized();
  Matrix3 R_BF;
  R_BF << y.cross(n).normalized(), y, n;
  const Vector3 r_F = geometry::map_rpy(R_BF, out.r);
  EXPECT_NEAR(r_F.x(), 0, 1e-12);
  EXPECT_NEAR(r_F.y(), 0, 1e-12);
  EXPECT_NEAR(r_F.z(), 0.02, 1e-4);  // BCH terms of the 2-3 mrad inputs with 20 mrad
  EXPECT_NEAR(rotvec(out.r).cross(n).norm(), 0, 1e-12);
  EXPECT_NEAR(point_motion(out, c.p_EoC_W).norm(), 0, 1e-15);
}

TEST(PivotSingle, ADecisiveTiltOfAPlaneContactTurnsAboutThePatchEdgeThatStaysDown) {
  // §5.7 Figure 5: a 10 cm block lies face/face on the table (n = z), the wrist 0.15 m above
  // the face's centre. Tilting it decisively about +y must turn it about the patch edge that
  // stays down: about the centroid, +y moves the +x corners down (y x x = -z), so the pivot is
  // the +x edge and every other corner lifts.
  FilterParams fp;
  Constraint c = constraint(Vector3::UnitZ(), Vector3(0, 0, -0.15), ContactType::face_face);
  const double h = 0.05;
  c.patch_EoP_W.size = 4;
  c.patch_EoP_W.corners = {Vector3(-h, -h, -0.15), Vector3(h, -h, -0.15), Vector3(h, h, -0.15),
                           Vector3(-h, h, -0.15), Vector3::Zero(), Vector3::Zero(), Vector3::Zero(),
                           Vector3::Zero()};
  const Matrix3 R = tangential_frame(c.p_EoC_W, c.n_W);
  const double tilt = 0.01;  // > ξ = 3 mrad per step: decisive
  const Displacement out = pivot_single(wrist_command_for(R.transpose() * (tilt * Vector3::UnitY()), c.p_EoC_W, c.n_W), c, fp);
  EXPECT_NEAR(rotvec(out.r).dot(Vector3::UnitY()), tilt, 1e-5);
  EXPECT_EQ(tilt_pivot(c, Vector3::UnitY()), Vector3(h, 0, -0.15));
  for (int i = 0; i < 4; ++i) {
    const Vector3& x = c.patch_EoP_W.corners[static_cast<std::size_t>(i)];
    const Vector3 m = point_motion(out, x);
    if (x.x() > 0) {
      EXPECT_NEAR(m.norm(), 0, 1e-12) << "corner " << i << " of the pivot edge stays put";
    } else {
      EXPECT_NEAR(m.z(), 2 * h * std::sin(tilt), 1e-6) << "corner " << i << " lifts by the edge's lever";
    }
  }
  // The other way the -x edge is the pivot; a rotation about n keeps the centroid.
  EXPECT_EQ(tilt_pivot(c, -Vector3::UnitY()), Vector3(-h, 0, -0.15));
  EXPECT_EQ(tilt_pivot(c, Vector3::UnitZ()), c.p_EoC_W);
  // Without a patch (a contact built by hand) the seed's centroid rule holds.
  c.patch_EoP_W.size = 0;
  const Displacement centroid = pivot_single(wrist_command_for(R.transpose() * (tilt * Vector3::UnitY()), c.p_EoC_W, c.n_W), c, fp);
  EXPECT_NEAR(point_motion(centroid, c.p_EoC_W).norm(), 0, 1e-15);
}

TEST(PivotTwo, KeepsOnlyTheRotationAboutTheSecondaryNormal) {
  FilterParams fp;
  // Table face/face (secondary) and a vertical wall edge against the wall (line primary, e || ns).
  const Vector3 ns = Vector3::UnitZ();
  const ConstraintSet c = {
      constraint(ns, Vector3(0, 0, -0.15), ContactType::face_face),
      constraint(-Vector3::UnitX(), Vector3(0.058, -0.04, -0.1), ContactType::edge_face, Vector3::UnitZ(), 2)};
  EXPECT_EQ(two_contact_primary(c, fp.parallel_tolerance_rad), 1);
  const Matrix3 R = tangential_frame(c[1].p_EoC_W, c[1].n_W);
  const Vector3 w_W(4e-3, -3e-3, -6e-3);
  bool ok = false;
  const Displacement out = pivot_two(wrist_command_for(R.transpose() * w_W, c[1].p_EoC_W, c[1].n_W), c, fp, &ok);
  ASSERT_TRUE(ok);
  const Vector3 w_out = rotvec(out.r);
  EXPECT_NEAR(w_out.cross(ns).norm(), 0, 1e-12);
  EXPECT_NEAR(w_out.dot(ns), -6e-3, 3e-5);  // BCH terms ½·4e-3·6e-3 of the RPY inputs
  EXPECT_NEAR(point_motion(out, c[1].p_EoC_W).norm(), 0, 1e-15);  // primary point fixed
  EXPECT_NEAR(point_motion(out, c[0].p_EoC_W).dot(ns), 0, 1e-15);  // stays on the table plane
}

TEST(PivotTwo, RefusesWhenTheSection639ConditionsFail) {
  FilterParams fp;
  const Constraint table = constraint(Vector3::UnitZ(), Vector3(0, 0, -0.15), ContactType::face_face);
  const char* why = "";
  // Edge not parallel to ns.
  ConstraintSet c = {table, constraint(-Vector3::UnitX(), Vector3(0.05, 0, -0.1), ContactType::edge_face,
                                       Vector3::UnitY())};
  EXPECT_EQ(two_contact_primary(c, fp.parallel_tolerance_rad, &why), -1);
  EXPECT_NE(std::string(why).find("parallel"), std::string::npos);
  bool ok = true;
  EXPECT_TRUE(pivot_two({Vector3(1e-3, 0, 0), Vector3::Zero()}, c, fp, &ok).t.isZero(0));
  EXPECT_FALSE(ok);
  // No face/face.
  c = {constraint(Vector3::UnitZ(), Vector3(0, 0, -0.1), ContactType::vertex_face),
       constraint(-Vector3::UnitX(), Vector3(0.05, 0, -0.1), ContactType::vertex_face)};
  EXPECT_EQ(two_contact_primary(c, fp.parallel_tolerance_rad, &why), -1);
  // Both face/face.
  c = {table, constraint(-Vector3::UnitX(), Vector3(0.05, 0, -0.1), ContactType::face_face)};
  EXPECT_EQ(two_contact_primary(c, fp.parallel_tolerance_rad, &why), -1);
  // Three constraints.
  c = {table, table, table};
  EXPECT_EQ(two_contact_primary(c, fp.parallel_tolerance_rad, &why), -1);
}

class PushTest : public ::testing::Test {
 protected:
  FilterParams fp;
  // Pusher on the -x side of the pushed object: n_p = -x; support normal +z; μ = 0.5.
  PushGeometry g{-Vector3::UnitX(), Vector3::UnitZ(), 0.5};
  Displacement push(const Vector3& t, bool* ok = nullptr) {
    return push_single({t, Vector3(0.1, 0.2, 0.3)}, g, fp, ok);
  }
};

TEST_F(PushTest, PushingFrameIsEquation26) {
  const Matrix3 R = normal_pair_frame(g.n_p_W, g.n_s_W);
  EXPECT_NEAR((R.col(0) - Vector3::UnitX()).norm(), 0, kTol);  // sliding direction d_s
  EXPECT_NEAR((R.col(1) - Vector3::UnitY()).norm(), 0, kTol);
  EXPECT_NEAR((R.col(2) - Vector3::UnitZ()).norm(), 0, kTol);
}

TEST_F(PushTest, MovesAlongTheSlidingDirectionOutsideTheFrictionConeAndBelow) {
  bool ok = false;
  // θ = atan2(1, 0.1) ≈ 84° in (φ = 26.6°, 90°): moves by P t_x along d_s; y and r dropped.
  const Displacement out = push(Vector3(1e-3, 4e-4, -1e-4), &ok);
  EXPECT_TRUE(ok);
  EXPECT_NEAR((out.t - Vector3(1e-3, 0, 0)).norm(), 0, kTol);
  EXPECT_TRUE(out.r.isZero(0));
}

TEST_F(PushTest, DoesNotMoveUnderAnyOtherConditionOfEquation29) {
  EXPECT_TRUE(push(Vector3(0.3e-3, 0, -1e-3)).t.isZero(0));   // θ ≈ 16.7° < φ: inside the cone
  EXPECT_TRUE(push(Vector3(1e-3, 0, 0)).t.isZero(0));         // θ = 90°: not below
  EXPECT_TRUE(push(Vector3(1e-3, 0, 1e-4)).t.isZero(0));      // above the sliding plane
  EXPECT_TRUE(push(Vector3(-1e-3, 0, -1e-4)).t.isZero(0));    // backwards (pull)
  // Just outside the cone moves, just inside does not.
  const double phi = std::atan(0.5);
  auto dir = [](double theta) -> Vector3 { return Vector3(std::sin(theta), 0, -std::cos(theta)) * 1e-3; };
  EXPECT_FALSE(push(dir(phi + 1e-6)).t.isZero(0));
  EXPECT_TRUE(push(dir(phi - 1e-6)).t.isZero(0));
  // A larger μ widens the cone.
  g.mu = 10.0;
  EXPECT_TRUE(push(Vector3(1e-3, 0, -1e-4)).t.isZero(0));
}

TEST_F(PushTest, RefusesPushingContactsTooCloseToTheSupportPlane) {
  bool ok = true;
  g.n_p_W = Vector3(-0.3, 0, 1).normalized();  // α ≈ 16.7° <= α_min = φ ≈ 26.6° (Eq. 27)
  EXPECT_TRUE(push(Vector3(1e-3, 0, -1e-4), &ok).t.isZero(0));
  EXPECT_FALSE(ok);
  fp.alpha_min_rad = 10 * kDeg;  // an explicit α_min lets it through
  push(Vector3(1e-3, 0, -1e-4), &ok);
  EXPECT_TRUE(ok);
}

TEST_F(PushTest, SeveralContactsSlideThePushedObjectAlongAWall) {
  // The pushed object meets a wall at +x turned 45° (normal towards it (-1, -1, 0)/√2):
  // the push continues along the line n_s x n_wall.
  const ConstraintSet others = {constraint(-Vector3(1, 1, 0).normalized(), Vector3(0.1, 0, -0.1))};
  bool ok = false;
  const Displacement out = push_multi({Vector3(1e-3, 0, -1e-4), Vector3::Zero()}, g, others, fp, &ok);
  EXPECT_TRUE(ok);
  const Vector3 line = Vector3::UnitZ().cross(others[0].n_W).normalized();
  EXPECT_NEAR(out.t.cross(line).norm(), 0, kTol);
  EXPECT_NEAR(std::abs(out.t.dot(line)), 1e-3 / std::sqrt(2.0), kTol);
  EXPECT_GE(out.t.dot(others[0].n_W), -kTol);
  // A wall square to the push blocks it completely.
  const ConstraintSet square = {constraint(-Vector3::UnitX(), Vector3(0.1, 0, -0.1))};
  EXPECT_TRUE(push_multi({Vector3(1e-3, 0, -1e-4), Vector3::Zero()}, g, square, fp).t.isZero(kTol));
}

TEST(FrameConversion, EndEffectorToWorldAndBackIsExact) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0, 0.3);
  for (int i = 0; i < 100; ++i) {
    const Matrix3 R = geometry::rpy_to_matrix(Vector3(g(rng), g(rng), g(rng)));
    const Displacement d_E{Vector3(g(rng), g(rng), g(rng)), Vector3(g(rng), g(rng), g(rng))};
    const Displacement d_W = to_world(d_E, R);
    // Same end pose: X_WE * to_pose(d_E) == [RPYtoM(r_W) R, p + t_W].
    Pose X = Pose::Identity();
    X.linear() = R;
    const Pose a = geometry::apply(X, d_E);
    EXPECT_NEAR((a.translation() - d_W.t).norm(), 0, 1e-12);
    EXPECT_NEAR((a.linear() - geometry::rpy_to_matrix(d_W.r) * R).norm(), 0, 1e-12);
    const Displacement back = to_end_effector(d_W, R);
    EXPECT_NEAR((back.t - d_E.t).norm(), 0, 1e-12);
    EXPECT_NEAR((geometry::rpy_to_matrix(back.r) - geometry::rpy_to_matrix(d_E.r)).norm(), 0, 1e-12);
  }
}

TEST(FilterStep, FreezeAndContactModesWithoutConstraintsGiveNoMotion) {
  FilterInput in;
  in.delta_E = {Vector3(1e-3, 0, 0), Vector3(0, 0, 0.01)};
  in.mode = Mode::freeze;
  EXPECT_EQ(filter_step(in).status, FilterStatus::frozen);
  EXPECT_TRUE(filter_step(in).filtered.is_zero());
  in.mode = Mode::slide;
  EXPECT_EQ(filter_step(in).status, FilterStatus::no_constraint);
  in.mode = Mode::pivot;
  EXPECT_EQ(filter_step(in).status, FilterStatus::no_constraint);
  in.delta_E.t.x() = NAN;
  in.mode = Mode::free_general;
  EXPECT_EQ(filter_step(in).status, FilterStatus::invalid_input);
  EXPECT_TRUE(filter_step(in).filtered.is_zero());
}

TEST(FilterStep, SlideWorksInTheEndEffectorFrame) {
  // E rotated 90° about x: E's y axis is W's z. A command along +y_E pushes into the table.
  FilterInput in;
  in.X_WE = geometry::make_pose_rpy(Vector3(0, 0, 0.2), Vector3(M_PI / 2, 0, 0));
  in.constraints = {constraint(Vector3::UnitZ(), Vector3(0, 0, -0.15))};
  in.mode = Mode::slide;
  in.delta_E = {Vector3(1e-3, -1e-3, 0), Vector3(0.01, 0, 0)};
  const FilterOutput out = filter_step(in);
  EXPECT_EQ(out.status, FilterStatus::ok);
  EXPECT_NEAR((out.filtered_W.t - Vector3(1e-3, 0, 0)).norm(), 0, kTol);
  EXPECT_NEAR((out.filtered.t - Vector3(1e-3, 0, 0)).norm(), 0, kTol);
  EXPECT_TRUE(out.filtered.r.isZero(kTol));
}

TEST(FilterStep, ReportsADecisivePushAgainstAPushableFaceAndADecisivePull) {
  FilterInput in;
  in.X_WE = Pose::Identity();
  in.constraints = {constraint(-Vector3::UnitX(), Vector3(0.05, 0, 0), ContactType::face_face, Vector3::Zero(), 7)};
  in.mode = Mode::freeze;
  in.delta_E = {Vector3(2e-3, 0, 0), Vector3::Zero()};
  EXPECT_TRUE(filter_step(in).events.empty());  // object 7 is not pushable
  in.pushable_objects = {7};
  FilterOutput out = filter_step(in);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].kind, FilterEventKind::push_enter_request);
  EXPECT_EQ(out.events[0].index, 0);
  in.delta_E.t.x() = 0.5e-3;  // below push_enter_m: not decisive
  EXPECT_TRUE(filter_step(in).events.empty());
  in.mode = Mode::push;
  in.push.active = true;
  in.push.n_p_W = -Vector3::UnitX();
  in.delta_E.t = Vector3(-2e-3, 0, 0);
  out = filter_step(in);
  ASSERT_EQ(out.events.size(), 1u);
  EXPECT_EQ(out.events[0].kind, FilterEventKind::push_exit_request);
  EXPECT_TRUE(out.filtered.is_zero());
}

}  // namespace
}  // namespace teleprog::filter
