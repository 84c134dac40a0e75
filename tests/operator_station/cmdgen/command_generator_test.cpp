#include "operator_station/cmdgen/command_generator.h"

#include "common/geometry/rpy.h"
#include "common/lang/parser.h"
#include "tests/operator_station/cmdgen/cmdgen_test_util.h"
#include "tests/operator_station/cmdgen/scripted_history.h"

#include <gtest/gtest.h>

#include <cmath>

namespace teleprog::cmdgen {
namespace {

using testing::contains_run;
using testing::expect_valid;
using testing::joined;
using testing::lines;
using testing::make_contact;
using testing::make_sample;
using testing::min_jerk;
using testing::rot_x;
using testing::run;
using world::ContactType;
using world::FeatureType;

constexpr double kRate = 30.0;

Matrix3 rot_z(double a) { return Eigen::AngleAxisd(a, Vector3::UnitZ()).toRotationMatrix(); }

// Seed §8.3: an edge of MO lies on the table (edge/face); the operator slides it a distance d
// along the edge. `edge_dir` is the edge direction in W, `edge_mid` its centroid at the start.
std::vector<Sample> edge_slide_history(const Vector3& edge_mid, const Vector3& edge_dir, double d) {
  std::vector<Sample> h;
  const Matrix3 R_WE = rot_z(std::atan2(edge_dir.y(), edge_dir.x()));
  const Vector3 p_CE(0.0, 0.0, 0.15);  // wrist above the edge centroid
  const int n = 30;
  for (int i = 0; i <= n; ++i) {
    const Vector3 mid = edge_mid + d * min_jerk(static_cast<double>(i) / n) * edge_dir;
    h.push_back(make_sample(i / kRate, geometry::make_pose(R_WE, mid + p_CE), MotionMode::kSlide,
                            {make_contact(FeatureType::edge, 3, FeatureType::face, 0,
                                          ContactType::edge_face, mid, Vector3::UnitZ(),
                                          edge_dir)}));
  }
  return h;
}

TEST(SeedExamples, EdgeFaceSlideAlongTheEdgeGivesTheSection83Commands) {
  CommandGenerator gen;
  const auto streams = run(gen, edge_slide_history(Vector3::Zero(), Vector3::UnitY(), 0.05));
  ASSERT_EQ(streams.size(), 1u);
  // The §8.2 frame of the edge/face contact at the edge centroid (W's axes here), then the seed's
  // three commands verbatim.
  EXPECT_EQ(joined(streams[0]),
            "Contact (edge, face)\n"
            "LabelVector (v1, <0, 0, 0>)\n"
            "LabelVector (v2, <1, 0, 0>)\n"
            "LabelVector (v3, <0, 1, 0>)\n"
            "LabelVector (v4, <0, 0, 1>)\n"
            "CreateFrame (tf1:KB; v1:KB; v2:KB; v3:KB, v4:KB)\n"
            "AssignFrame (tf1)\n"
            "AssignMode (P, P, F, F, P, P)\n"
            "Force (<0, 0, -F_slide>, 0)\n"
            "Slide (<0, 0.05, 0>)\n");
  expect_valid(streams);
}

TEST(SeedExamples, EdgeSlideInAnyEdgeDirectionIsASlideAlongTaskFrameY) {
  // The task frame carries the geometry: an edge at 35 degrees, away from W's origin.
  const double a = 35.0 * M_PI / 180.0;
  const Vector3 dir(std::cos(a), std::sin(a), 0.0);
  CommandGenerator gen;
  const auto streams = run(gen, edge_slide_history(Vector3(0.4, -0.2, 0.05), dir, 0.05));
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_TRUE(contains_run(lines(streams[0]), {"AssignMode (P, P, F, F, P, P)",
                                               "Force (<0, 0, -F_slide>, 0)",
                                               "Slide (<0, 0.05, 0>)"}))
      << joined(streams[0]);
  expect_valid(streams);
}

// Seed §8.4.2, Figure 18-a: a vertex p1 of MO on the table, the edge e (length l) from p1 rising
// by theta; the operator pivots about p1 until e lands (vertex/face -> edge/face).
std::vector<Sample> vertex_pivot_history(double l, double theta, const Vector3& p1,
                                         const Vector3& landed_edge_W) {
  std::vector<Sample> h;
  const Matrix3 R0 = rot_x(theta);
  const Vector3 p_VE(0.0, l / 2, 0.12);
  const int n = 30;
  for (int i = 0; i <= n; ++i) {
    const double phi = theta * min_jerk(static_cast<double>(i) / n);
    const Matrix3 R = rot_x(-phi) * R0;
    const bool landed = i == n;
    std::vector<Contact> contacts;
    if (landed) {
      contacts.push_back(make_contact(FeatureType::edge, 0, FeatureType::face, 0,
                                      ContactType::edge_face, p1 + Vector3(0, l / 2, 0),
                                      Vector3::UnitZ(), landed_edge_W));
    } else {
      contacts.push_back(make_contact(FeatureType::vertex, 0, FeatureType::face, 0,
                                      ContactType::vertex_face, p1, Vector3::UnitZ()));
    }
    h.push_back(make_sample(i / kRate, geometry::make_pose(R, p1 + R * p_VE),
                            landed ? MotionMode::kFreeze : MotionMode::kPivot, contacts));
  }
  return h;
}

TEST(SeedExamples, VertexFaceToEdgeFacePivotGivesTheSection842Commands) {
  const double l = 0.04, theta = 0.3;
  CommandGenerator gen;
  const auto streams =
      run(gen, vertex_pivot_history(l, theta, Vector3(0.1, 0.2, 0.0), -Vector3::UnitY()));
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_EQ(streams[0].end, StreamEnd::kContactAdded);
  // Tolerance (App. B.5, factor 2 on eps_p = 2 mm, eps_o = 0.02 rad) before the first guard; the
  // frame {p1; n_x, n_y along the landing edge, n_z = n}; then the seed's four commands.
  EXPECT_EQ(joined(streams[0]),
            "Tolerance (0.002, 0.02; 0.004, 0.04)\n"
            "Contact (vertex, face)\n"
            "LabelVector (v1, <0.1, 0.2, 0>)\n"
            "LabelVector (v2, <1, 0, 0>)\n"
            "LabelVector (v3, <0, 1, 0>)\n"
            "LabelVector (v4, <0, 0, 1>)\n"
            "CreateFrame (tf1:KB; v1:KB; v2:KB; v3:KB, v4:KB)\n"
            "AssignFrame (tf1)\n"
            "AssignMode (P, P, F, P, P, P)\n"
            "Force (<0, 0, -F_stick>, 0)\n"
            "GuardForce (0, <0.04*F_stick, 0, 0>)\n"
            "Pivot (edge, face; 0.04; <-0.3, 0, 0>)\n");
  expect_valid(streams);
}

TEST(ContactChanges, TiltingAFaceOntoOneOfItsEdgesPivotsAboutThatEdgeWithoutAGuard) {
  // §5.7 Figure 5-d/e: a 5 cm block lies face/face on the table (bottom centre at the origin,
  // the wrist 0.17 m above); the operator tips it about its -y bottom edge (rotation about +x).
  // The stream ends in the edge/face contact: it is the start of a pivot about that edge, so the
  // frame sits on the edge, the compliance is the edge/face one and nothing is guarded (no
  // contact lands; about the face's centroid the remote would press half the face in).
  const Vector3 q(0, -0.025, 0);  // the edge's centroid
  const Vector3 p_qE(0, 0.025, 0.17);
  std::vector<Sample> h;
  for (int i = 0; i <= 10; ++i) {
    const double phi = 0.05 * i / 10.0;
    const Matrix3 R = rot_x(phi);
    std::vector<Contact> contacts;
    if (i < 10) {
      contacts.push_back(make_contact(FeatureType::face, 0, FeatureType::face, 0, ContactType::face_face,
                                      Vector3::Zero(), Vector3::UnitZ()));
    } else {
      contacts.push_back(make_contact(FeatureType::edge, 1, FeatureType::face, 0, ContactType::edge_face, q,
                                      Vector3::UnitZ(), Vector3::UnitX()));
    }
    h.push_back(make_sample(i / kRate, geometry::make_pose(R, q + R * p_qE), MotionMode::kPivot, contacts));
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  // The §8.2 edge/face frame {q; e x n, e, n} with e = x: the tilt about +x is a rotation about
  // the frame's y axis.
  EXPECT_EQ(joined(streams[0]),
            "Contact (edge, face)\n"
            "LabelVector (v1, <0, -0.025, 0>)\n"
            "LabelVector (v2, <0, -1, 0>)\n"
            "LabelVector (v3, <1, 0, 0>)\n"
            "LabelVector (v4, <0, 0, 1>)\n"
            "CreateFrame (tf1:KB; v1:KB; v2:KB; v3:KB, v4:KB)\n"
            "AssignFrame (tf1)\n"
            "AssignMode (P, P, F, F, P, P)\n"
            "Force (<0, 0, -F_stick>, 0)\n"
            "Pivot (edge, face; 0.17183; <0, 0.05, 0>)\n");
  expect_valid(streams);
}

TEST(SeedExamples, PivotGuardTorqueIsLTimesFStickForOtherEdgeLengthsAndAngles) {
  // App. C: the jump is f * l whatever l and theta; the Pivot carries l and -theta.
  const double l = 0.065, theta = 0.42;
  CommandGenerator gen;
  const auto streams =
      run(gen, vertex_pivot_history(l, theta, Vector3(-0.3, 0.05, 0.02), Vector3::UnitY()));
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_TRUE(contains_run(lines(streams[0]), {"AssignMode (P, P, F, P, P, P)",
                                               "Force (<0, 0, -F_stick>, 0)",
                                               "GuardForce (0, <0.065*F_stick, 0, 0>)",
                                               "Pivot (edge, face; 0.065; <-0.42, 0, 0>)"}))
      << joined(streams[0]);
  expect_valid(streams);
}

TEST(FreeSpace, StraightMotionBecomesOneMoveWithTimeInTheWristFrame) {
  // 1.5 s straight line with a rotation about z of the wrist, from a rotated start pose.
  const Pose X0 = geometry::make_pose(rot_z(0.5) * rot_x(0.2), Vector3(0.3, 0.1, 0.4));
  const Vector3 dp_W(0.1, -0.05, -0.08);
  const double dyaw = 0.25;
  std::vector<Sample> h;
  const int n = 45;
  for (int i = 0; i <= n; ++i) {
    const double s = min_jerk(static_cast<double>(i) / n);
    Pose X = X0;
    X.linear() = X0.linear() * rot_z(dyaw * s);
    X.translation() = X0.translation() + s * dp_W;
    h.push_back(make_sample(i / kRate, X, MotionMode::kFree));
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  const auto l = lines(streams[0]);
  ASSERT_EQ(l.size(), 4u) << joined(streams[0]);
  EXPECT_EQ(l[0], "AssignFrame (WST)");
  EXPECT_EQ(l[1], "AssignMode (P, P, P, P, P, P)");
  EXPECT_EQ(l[2], "Time (1.5)");
  // Move (p, o) is the seed's Δd in the wrist frame (Eq. 2): p = R_WE0^T dp, o = (0, 0, dyaw).
  const Vector3 p_E = X0.linear().transpose() * dp_W;
  const auto& move = streams[0].commands[3];
  ASSERT_EQ(move.op, lang::Op::kMove);
  ASSERT_EQ(move.args[0].scalars.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    // rounded to 1e-5 m (GeneratorConfig::length_decimals)
    EXPECT_NEAR(move.args[0].scalars[i].coef, p_E(i), 0.5e-5 + 1e-12);
  }
  ASSERT_EQ(move.args[1].scalars.size(), 3u);
  EXPECT_NEAR(move.args[1].scalars[0].coef, 0.0, 1e-12);
  EXPECT_NEAR(move.args[1].scalars[1].coef, 0.0, 1e-12);
  EXPECT_NEAR(move.args[1].scalars[2].coef, dyaw, 1e-12);
  expect_valid(streams);
}

TEST(FreeSpace, CornerOfAnLShapedPathIsKeptAsTwoMovesWhoseTimesAddUp) {
  std::vector<Sample> h;
  const int n = 30;
  for (int i = 0; i <= 2 * n; ++i) {
    const double u = i <= n ? static_cast<double>(i) / n : 1.0;
    const double v = i <= n ? 0.0 : static_cast<double>(i - n) / n;
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(),
                                                          Vector3(0.1 * u, 0.1 * v, 0.3)),
                            MotionMode::kFreeFrozenOrientation));
  }
  GeneratorConfig config;
  config.max_stream_s = 10.0;
  CommandGenerator gen(config);
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  const auto l = lines(streams[0]);
  EXPECT_TRUE(contains_run(l, {"Time (1)", "Move (<0.1, 0, 0>, 0)", "Time (1)",
                               "Move (<0, 0.1, 0>, 0)"}))
      << joined(streams[0]);
  expect_valid(streams);
}

TEST(FreeSpace, RoundingDoesNotAccumulateOverManyMoves) {
  // A zig-zag whose every corner is kept; each increment is rounded to 1e-5 m, but the generator
  // computes each from the nominal pose, so the end point stays within one rounding step.
  std::vector<Sample> h;
  Vector3 p(0.1, 0.1, 0.3);
  double t = 0;
  for (int k = 0; k < 40; ++k) {
    const Vector3 step(0.0123456789, (k % 2 ? 1 : -1) * 0.0098765432, 0.0011111);
    for (int i = 1; i <= 6; ++i) {
      h.push_back(make_sample(t, geometry::make_pose(Matrix3::Identity(), p + step * i / 6.0),
                              MotionMode::kFreeFrozenOrientation));
      t += 1.0 / kRate;
    }
    p += step;
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  std::size_t moves = 0;
  for (const auto& s : streams)
    for (const auto& c : s.commands) moves += c.op == lang::Op::kMove;
  EXPECT_GE(moves, 39u);
  // 0.5e-5 per axis from the last rounding, 3 axes.
  EXPECT_LT((gen.nominal_X_BE().translation() - h.back().X_BE.translation()).norm(),
            std::sqrt(3.0) * 0.5e-5 + 1e-12);
  expect_valid(streams);
}

// A box face descending onto the table (z = 0): face/face contact appears at the last sample.
std::vector<Sample> approach_history(const Vector3& start, const Vector3& contact_point) {
  std::vector<Sample> h;
  const Vector3 p_CE(0.0, 0.0, 0.1);
  const int n = 30;
  for (int i = 0; i <= n; ++i) {
    const double s = min_jerk(static_cast<double>(i) / n);
    const Vector3 c = start + s * (contact_point - start);
    const bool touching = i == n;
    std::vector<Contact> contacts;
    if (touching) {
      contacts.push_back(make_contact(FeatureType::face, 5, FeatureType::face, 0,
                                      ContactType::face_face, contact_point, Vector3::UnitZ()));
    }
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), c + p_CE),
                            touching ? MotionMode::kFreeze : MotionMode::kFree, contacts));
  }
  return h;
}

TEST(GuardedApproach, LastMoveIsGuardedByContactForceInTheNewTaskFrame) {
  CommandGenerator gen;
  const auto streams = run(gen, approach_history(Vector3(0.2, 0.1, 0.08), Vector3(0.2, 0.1, 0.0)));
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_EQ(streams[0].end, StreamEnd::kContactAdded);
  EXPECT_EQ(joined(streams[0]),
            "Tolerance (0.002, 0.02; 0.004, 0.04)\n"
            "AssignFrame (WST)\n"
            "AssignMode (P, P, P, P, P, P)\n"
            "LabelVector (v1, <0.2, 0.1, 0>)\n"
            "LabelVector (v2, <1, 0, 0>)\n"
            "LabelVector (v3, <0, 1, 0>)\n"
            "LabelVector (v4, <0, 0, 1>)\n"
            "CreateFrame (tf1:KB; v1:KB; v2:KB; v3:KB, v4:KB)\n"
            "AssignFrame (tf1)\n"
            "GuardForce (<0, 0, F_contact>, 0)\n"
            "Time (1)\n"
            "Move (<0, 0, -0.08>, 0)\n");
  expect_valid(streams);
}

TEST(GuardedApproach, MoveWithRotationInTheContactFrameTurnsAboutTheWrist) {
  // The approach also turns the wrist by 0.2 rad about z. In the contact frame (axes of W here,
  // origin at the contact) the workcell turns T6 about its own origin and translates it by p in
  // the frame's axes: applying (p, o) so must reach the contact pose.
  auto h = approach_history(Vector3(0.25, 0.05, 0.06), Vector3(0.2, 0.1, 0.0));
  const Pose X0 = h.front().X_BE;
  for (std::size_t i = 0; i < h.size(); ++i)
    h[i].X_BE.linear() = rot_z(0.2 * min_jerk(static_cast<double>(i) / (h.size() - 1)));
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  const auto& move = streams[0].commands.back();
  ASSERT_EQ(move.op, lang::Op::kMove);
  ASSERT_EQ(move.args[0].scalars.size(), 3u);
  ASSERT_EQ(move.args[1].scalars.size(), 3u);
  const Vector3 p(move.args[0].scalars[0].coef, move.args[0].scalars[1].coef,
                  move.args[0].scalars[2].coef);
  const Vector3 o(move.args[1].scalars[0].coef, move.args[1].scalars[1].coef,
                  move.args[1].scalars[2].coef);
  const Vector3 p_end = X0.translation() + p;  // frame axes = W axes
  const Matrix3 R_end = geometry::rpy_to_matrix(o) * X0.linear();
  // 1e-5 rounding per component (length and angle decimals).
  EXPECT_LT((p_end - h.back().X_BE.translation()).norm(), 1e-5);
  EXPECT_LT((R_end - h.back().X_BE.linear()).norm(), 2e-5);
  expect_valid(streams);
}

TEST(GuardedApproach, MaximumGuardedDisplacementFollowsTheModellingTolerance) {
  GeneratorConfig config;
  config.eps_p_m = 0.005;
  config.eps_o_rad = 0.03;
  config.guard_factor = 1.5;
  CommandGenerator gen(config);
  const auto streams = run(gen, approach_history(Vector3(0, 0, 0.05), Vector3::Zero()));
  ASSERT_EQ(streams.size(), 1u);
  ASSERT_EQ(streams[0].commands[0].op, lang::Op::kTolerance);
  const lang::Tolerances expected = lang::tolerances_from_uncertainty(0.005, 0.03, 1.5);
  const auto& args = streams[0].commands[0].args;
  EXPECT_DOUBLE_EQ(args[0].scalars[0].coef, 0.005);
  EXPECT_DOUBLE_EQ(args[1].scalars[0].coef, 0.03);
  EXPECT_DOUBLE_EQ(args[2].scalars[0].coef, expected.max_guard_p_m);
  EXPECT_DOUBLE_EQ(args[3].scalars[0].coef, expected.max_guard_o_rad);
  EXPECT_NEAR(expected.max_guard_p_m, 0.0075, 1e-15);
  expect_valid(streams);
}

TEST(GuardedApproach, TaskFrameOfTheApproachIsReusedByTheContactStream) {
  std::vector<Sample> h = approach_history(Vector3(0.2, 0.1, 0.08), Vector3(0.2, 0.1, 0.0));
  // Then slide the face 5 cm along x.
  const Vector3 c0(0.2, 0.1, 0.0);
  double t = h.back().t_s;
  for (int i = 1; i <= 30; ++i) {
    t += 1.0 / kRate;
    const Vector3 c = c0 + Vector3(0.05 * min_jerk(i / 30.0), 0, 0);
    h.push_back(make_sample(t, geometry::make_pose(Matrix3::Identity(), c + Vector3(0, 0, 0.1)),
                            MotionMode::kSlide,
                            {make_contact(FeatureType::face, 5, FeatureType::face, 0,
                                          ContactType::face_face, c, Vector3::UnitZ())}));
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 2u);
  EXPECT_EQ(joined(streams[1]),
            "Contact (face, face)\n"
            "AssignMode (P, P, F, F, F, P)\n"
            "Force (<0, 0, -F_slide>, 0)\n"
            "Slide (<0.05, 0, 0>)\n");
  expect_valid(streams);
}

TEST(StreamBoundaries, NewStreamsOnContactAddedModeChangeMaxTimeAndContactRemoved) {
  GeneratorConfig config;
  config.max_stream_s = 2.0;
  CommandGenerator gen(config);
  std::vector<Sample> h;
  double t = 0.0;
  auto add = [&](const Vector3& p, MotionMode mode, std::vector<Contact> c) {
    h.push_back(make_sample(t, geometry::make_pose(Matrix3::Identity(), p), mode, std::move(c)));
    t += 1.0 / kRate;
  };
  auto table = [](const Vector3& c) {
    return std::vector<Contact>{make_contact(FeatureType::face, 5, FeatureType::face, 0,
                                                    ContactType::face_face, c, Vector3::UnitZ())};
  };
  const Vector3 off(0, 0, 0.1);  // wrist above the contact face centroid
  // 3 s of free motion down to the table (contact added at t = 3 s).
  for (int i = 0; i <= 90; ++i) {
    const Vector3 c(0.1 * i / 90.0, 0.0, 0.2 * (1.0 - min_jerk(i / 90.0)));
    add(c + off, i == 90 ? MotionMode::kFreeze : MotionMode::kFree, i == 90 ? table(c) : std::vector<Contact>{});
  }
  // 0.5 s freeze, then 1 s slide along y.
  const Vector3 c0(0.1, 0.0, 0.0);
  for (int i = 0; i < 15; ++i) add(c0 + off, MotionMode::kFreeze, table(c0));
  Vector3 c = c0;
  for (int i = 1; i <= 30; ++i) {
    c = c0 + Vector3(0, 0.04 * min_jerk(i / 30.0), 0);
    add(c + off, MotionMode::kSlide, table(c));
  }
  // Pull away decisively (contact removed), 1 s up.
  const Vector3 lift = c + off;
  for (int i = 1; i <= 30; ++i) add(lift + Vector3(0, 0, 0.1 * i / 30.0), MotionMode::kFree, {});

  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 4u);
  // 1: free motion cut at the maximum stream time.
  EXPECT_EQ(streams[0].end, StreamEnd::kMaxTime);
  EXPECT_NEAR(streams[0].t_end_s - streams[0].t_begin_s, 2.0, 1e-9);
  // 2: the rest of the descent, ending in the guarded move into the new contact at t = 3 s.
  EXPECT_EQ(streams[1].end, StreamEnd::kContactAdded);
  EXPECT_NEAR(streams[1].t_end_s, 3.0, 1e-9);
  EXPECT_EQ(streams[1].commands.back().op, lang::Op::kMove);
  EXPECT_EQ(streams[1].commands[streams[1].commands.size() - 3].op, lang::Op::kGuardForce);
  // (the freeze period gives no commands and no stream) 3: the slide, closed when the contact
  // is removed; 4: the departure, which starts from the last contact sample.
  EXPECT_EQ(streams[2].end, StreamEnd::kContactRemoved);
  EXPECT_EQ(streams[2].commands.back().op, lang::Op::kSlide);
  EXPECT_EQ(lang::print(streams[2].commands.back()), "Slide (<0, 0.04, 0>)");
  EXPECT_EQ(streams[3].end, StreamEnd::kFlush);
  EXPECT_NEAR(streams[3].t_begin_s, streams[2].t_end_s, 1e-12);
  EXPECT_TRUE(contains_run(lines(streams[3]), {"AssignFrame (WST)", "AssignMode (P, P, P, P, P, P)",
                                               "Time (1)", "Move (<0, 0, 0.1>, 0)"}))
      << joined(streams[3]);
  // Streams are contiguous in time: each starts where the previous ended.
  for (std::size_t i = 1; i < streams.size(); ++i) {
    if (streams[i - 1].end == StreamEnd::kContactAdded) continue;  // freeze period in between
    EXPECT_NEAR(streams[i].t_begin_s, streams[i - 1].t_end_s, 1e-12) << i;
  }
  expect_valid(streams);
}

TEST(StreamBoundaries, MaximumStreamTimeIsConfigurable) {
  std::vector<Sample> h;
  for (int i = 0; i <= 300; ++i)
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(),
                                                          Vector3(0.001 * i, 0, 0.3)),
                            MotionMode::kFree));
  for (double max_s : {1.0, 2.5, 5.0}) {
    GeneratorConfig config;
    config.max_stream_s = max_s;
    CommandGenerator gen(config);
    const auto streams = run(gen, h);
    ASSERT_EQ(streams.size(), static_cast<std::size_t>(std::ceil(10.0 / max_s - 1e-9))) << max_s;
    for (const auto& s : streams) EXPECT_LE(s.t_end_s - s.t_begin_s, max_s + 1e-9);
    expect_valid(streams);
  }
}

std::vector<Contact> table_and_wall(const Vector3& c_table, bool wall) {
  std::vector<Contact> c{make_contact(FeatureType::face, 5, FeatureType::face, 0,
                                             ContactType::face_face, c_table, Vector3::UnitZ())};
  if (wall) {
    c.push_back(make_contact(FeatureType::face, 2, FeatureType::face, 0, ContactType::face_face,
                             c_table + Vector3(0.02, 0, 0.02), -Vector3::UnitX(), Vector3::Zero(),
                             7));
  }
  return c;
}

TEST(ContactChanges, SlidingIntoAWallIsGuardedByTheForceAlongTheSlide) {
  // Face/face slide along +x until MO's side face meets a wall facing -x (§8.4.1, Fig. 17-a).
  std::vector<Sample> h;
  const int n = 30;
  for (int i = 0; i <= n; ++i) {
    const Vector3 c(0.06 * min_jerk(static_cast<double>(i) / n), 0.0, 0.0);
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), c + Vector3(0, 0, 0.1)),
                            i == n ? MotionMode::kFreeze : MotionMode::kSlide,
                            table_and_wall(c, i == n)));
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_TRUE(contains_run(lines(streams[0]), {"AssignMode (P, P, F, F, F, P)",
                                               "Force (<0, 0, -F_slide>, 0)",
                                               "GuardForce (<-F_slide, 0, 0>, 0)",
                                               "Slide (<0.06, 0, 0>)"}))
      << joined(streams[0]);
  expect_valid(streams);
}

TEST(ContactChanges, SlidingAlongTheWallForceControlsBothContacts) {
  // Two contacts (table + wall): the frame's y is the crease, x points into the wall (docs).
  std::vector<Sample> h;
  for (int i = 0; i <= 30; ++i) {
    const Vector3 c(0.0, -0.05 * min_jerk(i / 30.0), 0.0);
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), c + Vector3(0, 0, 0.1)),
                            MotionMode::kSlide, table_and_wall(c, true)));
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_TRUE(contains_run(lines(streams[0]), {"AssignMode (F, P, F, F, F, P)",
                                               "Force (<F_slide, 0, -F_slide>, 0)",
                                               "Slide (<0, -0.05, 0>)"}))
      << joined(streams[0]);
  expect_valid(streams);
}

TEST(ContactChanges, SlidingOffTheSupportIsGuardedByAccelerationOnTheForceAxis) {
  // An edge slides along a ledge and off its end (Fig. 17-b): no pull away from the face, so the
  // removal is the end of the support, and the last Slide watches z for the drop.
  std::vector<Sample> h;
  for (int i = 0; i <= 30; ++i) {
    const Vector3 c(0.0, 0.05 * min_jerk(i / 30.0), 0.0);
    std::vector<Contact> contacts;
    if (i < 30) contacts.push_back(make_contact(FeatureType::edge, 1, FeatureType::face, 0,
                                                ContactType::edge_face, c, Vector3::UnitZ(),
                                                Vector3::UnitY()));
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), c + Vector3(0, 0, 0.1)),
                            i < 30 ? MotionMode::kSlide : MotionMode::kFree, contacts));
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_EQ(streams[0].end, StreamEnd::kContactRemoved);
  EXPECT_TRUE(contains_run(lines(streams[0]), {"GuardAcceleration (<0, 0, 2>, 0)",
                                               "Slide (<0, 0.05, 0>)"}))
      << joined(streams[0]);
  expect_valid(streams);
}

TEST(ContactChanges, AReleaseThatEndsTheContactsIsNotASlideOff) {
  // The operator slides a held block 5 cm, then releases it in the slide mode: the hand no
  // longer holds what touched the table, so the contacts vanish with no pull. That is the
  // release, not the end of the support: the Slide gets no acceleration guard (it would never
  // fire and the remote would fail the Slide as "guard not met").
  std::vector<Sample> h;
  for (int i = 0; i <= 30; ++i) {
    const Vector3 c(0.05 * min_jerk(i / 30.0), 0.0, 0.0);
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), c + Vector3(0, 0, 0.1)),
                            MotionMode::kSlide,
                            {make_contact(FeatureType::face, 5, FeatureType::face, 0, ContactType::face_face, c,
                                          Vector3::UnitZ())}));
  }
  h.push_back(make_sample(31 / kRate, h.back().X_BE, MotionMode::kSlide, {}));
  h.back().gripper = GripperEvent{GripperEvent::Kind::kRelease, "", ""};
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_GE(streams.size(), 2u);
  for (const auto& g : streams) {
    for (const auto& cmd : g.commands) EXPECT_NE(cmd.op, lang::Op::kGuardAcceleration) << joined(g);
  }
  EXPECT_EQ(lang::print(streams[0].commands.back()), "Slide (<0.05, 0, 0>)");
  EXPECT_EQ(lang::print(streams.back().commands.back()), "Release ()");
  expect_valid(streams);
}

TEST(ContactChanges, PullingAwayFromTheContactIsNotGuardedAndStartsTheNextStream) {
  std::vector<Sample> h;
  const Vector3 c(0, 0, 0);
  for (int i = 0; i <= 10; ++i)
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), Vector3(0.001 * i, 0, 0.1)),
                            MotionMode::kSlide,
                            {make_contact(FeatureType::face, 5, FeatureType::face, 0,
                                          ContactType::face_face, Vector3(0.001 * i, 0, 0), Vector3::UnitZ())}));
  h.push_back(make_sample(11 / kRate, geometry::make_pose(Matrix3::Identity(), Vector3(0.01, 0, 0.105)),
                          MotionMode::kSlide, {}));
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 2u);
  EXPECT_EQ(streams[0].end, StreamEnd::kContactRemoved);
  for (const auto& cmd : streams[0].commands) EXPECT_NE(cmd.op, lang::Op::kGuardAcceleration);
  EXPECT_EQ(lang::print(streams[0].commands.back()), "Slide (<0.01, 0, 0>)");
  EXPECT_EQ(lang::print(streams[1].commands.back()), "Move (<0, 0, 0.005>, 0)");
  expect_valid(streams);
}

TEST(Effector, GraspReleaseAndInsertAreEmittedAtTheirSamples) {
  std::vector<Sample> h;
  for (int i = 0; i <= 30; ++i)
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), Vector3(0, 0, 0.3 - 0.002 * i)),
                            MotionMode::kFree));
  h.back().gripper = GripperEvent{GripperEvent::Kind::kGrasp, "peg.side1", "peg.side2"};
  h.push_back(make_sample(31 / kRate, h.back().X_BE, MotionMode::kFree));
  InsertRequest ins;
  ins.peg = "peg.tip";
  ins.hole = "block.hole1";
  ins.axis_B = -Vector3::UnitZ();
  ins.depth_m = 0.03;
  ins.clearance_m = 0.0001;
  h.back().insert = ins;
  for (int i = 1; i <= 30; ++i)
    h.push_back(make_sample((31 + i) / kRate, geometry::make_pose(Matrix3::Identity(), Vector3(0, 0, 0.2 + 0.002 * i)),
                            MotionMode::kFree));
  h.back().gripper = GripperEvent{GripperEvent::Kind::kRelease, "", ""};
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 3u);
  EXPECT_EQ(streams[0].end, StreamEnd::kGripper);
  EXPECT_EQ(lang::print(streams[0].commands.back()), "Grasp (peg.side1, peg.side2)");
  EXPECT_EQ(streams[1].end, StreamEnd::kProcedure);
  // The axis is given in the task frame in effect (WST, aligned with W here).
  EXPECT_EQ(joined(streams[1]), "Insert (peg.tip, block.hole1; <0, 0, -1>; 0.03, 0.0001; F_push)\n");
  EXPECT_EQ(lang::print(streams[2].commands.back()), "Release ()");
  expect_valid(streams);
}

TEST(Pushing, PushIsAMoveAlongTheSlidingDirectionWithAPushPreload) {
  // MO pushes a block (on the table) along +y; the pushing contact normal points from the block
  // towards MO (-y); the block's support contact is the table (§6.4.1).
  std::vector<Sample> h;
  for (int i = 0; i <= 30; ++i) {
    const double y = 0.04 * min_jerk(i / 30.0);
    Sample s = make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), Vector3(0, y, 0.1)),
                           MotionMode::kPush,
                           {make_contact(FeatureType::face, 0, FeatureType::face, 0,
                                         ContactType::face_face, Vector3(0, y + 0.03, 0),
                                         Vector3::UnitZ())});
    s.push = PushContact{Vector3(0, y, 0.02), -Vector3::UnitY()};
    h.push_back(s);
  }
  CommandGenerator gen;
  const auto streams = run(gen, h);
  ASSERT_EQ(streams.size(), 1u);
  EXPECT_TRUE(contains_run(lines(streams[0]), {"AssignMode (P, P, P, P, P, P)",
                                               "Force (<F_push, 0, 0>, 0)", "Move (<0.04, 0, 0>, 0)"}))
      << joined(streams[0]);
  expect_valid(streams);
}

TEST(Reset, AfterResetTheNextStreamStatesFrameModeAndToleranceAgain) {
  CommandGenerator gen;
  auto h = vertex_pivot_history(0.04, 0.3, Vector3(0.1, 0.2, 0.0), Vector3::UnitY());
  auto first = run(gen, h);
  gen.reset();
  auto second = run(gen, h);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  // Same commands apart from the fresh label names.
  ASSERT_EQ(first[0].commands.size(), second[0].commands.size());
  EXPECT_EQ(lines(first[0]).back(), lines(second[0]).back());
  EXPECT_EQ(second[0].commands[0].op, lang::Op::kTolerance);
}

TEST(ScriptedTask, EveryGeneratedStreamOfTheSlideAndPivotTaskIsValid) {
  for (unsigned seed : {1u, 7u, 42u}) {
    const auto task = testing::slide_and_pivot_history(seed);
    CommandGenerator gen;
    const auto streams = run(gen, task.samples);
    ASSERT_GE(streams.size(), 5u) << seed;
    expect_valid(streams);
    // The pivot ends with the §8.4.2 guard and target (the rotation is split at max time).
    bool pivot_guard = false;
    for (const auto& s : streams)
      pivot_guard = pivot_guard || contains_run(lines(s), {"GuardForce (0, <0.04*F_stick, 0, 0>)"});
    EXPECT_TRUE(pivot_guard) << seed;
    // The whole pivot rotation is commanded: the Pivot angles about x add up to -theta.
    double rx = 0;
    for (const auto& s : streams)
      for (const auto& c : s.commands)
        if (c.op == lang::Op::kPivot && c.args[3].scalars.size() == 3) rx += c.args[3].scalars[0].coef;
    EXPECT_NEAR(rx, -task.pivot_rad, 1e-4) << seed;  // 2 rounding steps of 1e-5 plus noise-free pivot
  }
}

TEST(RemoteState, WhatTheGeneratorBelievesTheRemoteKnowsIsTheLanguagesStateOfWhatItSent) {
  // The generator keeps no rules of its own about labels, frames, mode, preload, tolerances or
  // contact: after any history its view is the validator's state over the emitted program. The
  // history starts with a slide that moves less than the 1e-5 m resolution, whose frame and mode
  // are composed and then dropped (nothing is sent), then runs the scripted task.
  std::vector<Sample> h;
  const Contact vertex = make_contact(FeatureType::vertex, 0, FeatureType::face, 0,
                                      ContactType::vertex_face, Vector3(0.7, 0.1, 0.0),
                                      Vector3::UnitZ());
  for (int i = 0; i < 10; ++i)
    h.push_back(make_sample(i / kRate, geometry::make_pose(Matrix3::Identity(), Vector3(0.7 + 1e-7 * i, 0.1, 0.1)),
                            MotionMode::kSlide, {vertex}));
  for (Sample s : testing::slide_and_pivot_history(42).samples) {
    s.t_s += 1.0;
    h.push_back(s);
  }
  CommandGenerator gen;
  std::vector<GeneratedStream> streams;
  for (std::size_t i = 0; i < h.size(); ++i) {
    for (auto& g : gen.step(h[i])) streams.push_back(std::move(g));
    if (i == 10) {
      EXPECT_TRUE(streams.empty());  // the sub-resolution slide closed and sent nothing
    }
  }
  if (auto g = gen.flush()) streams.push_back(std::move(*g));
  lang::Validator v;
  std::vector<lang::Diagnostic> diagnostics;
  for (const auto& stream : to_program(streams).streams)
    for (const auto& cmd : stream.commands) v.check(cmd, diagnostics);
  EXPECT_TRUE(diagnostics.empty());
  const lang::ValidatorState& mine = gen.remote_language_state();
  const lang::ValidatorState& language = v.state();
  EXPECT_EQ(mine.labels, language.labels);
  EXPECT_EQ(mine.task_frame, language.task_frame);
  EXPECT_EQ(mine.selection, language.selection);
  EXPECT_EQ(mine.mode_assigned, language.mode_assigned);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(mine.preload.value[i].coef, language.preload.value[i].coef);
  EXPECT_EQ(mine.has_tolerances, language.has_tolerances);
  EXPECT_EQ(mine.contact, language.contact);
  EXPECT_EQ(mine.contact_type, language.contact_type);
  EXPECT_GT(mine.labels.size(), 2u);  // frames were sent
  // The dropped stream's labels were never sent, and their names are not reused.
  EXPECT_EQ(language.labels.count("tf1"), 0u);
  EXPECT_EQ(language.labels.count("tf2"), 1u);
}

TEST(Config, InvalidValuesAreRejectedWithTheirName) {
  GeneratorConfig c;
  c.max_stream_s = 0;
  EXPECT_THROW(
      {
        try {
          CommandGenerator g(c);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("max_stream_s"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  GeneratorConfig d;
  d.length_decimals = 12;
  EXPECT_THROW(CommandGenerator{d}, std::invalid_argument);
  GeneratorConfig f;
  f.guard_factor = 0.5;
  EXPECT_THROW(CommandGenerator{f}, std::invalid_argument);
}

TEST(Config, SamplesMustHaveIncreasingTimeAndPushSamplesAPushingContact) {
  CommandGenerator gen;
  gen.step(make_sample(1.0, Pose::Identity(), MotionMode::kFree));
  try {
    gen.step(make_sample(1.0, Pose::Identity(), MotionMode::kFree));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time must increase"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gen.step(make_sample(2.0, Pose::Identity(), MotionMode::kPush)), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::cmdgen
