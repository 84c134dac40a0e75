#include "common/robot/geometry.h"

#include "common/robot/kinematics.h"
#include "tests/common/robot/test_model.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace teleprog::robot {
namespace {

using geometry::Vector3;
using testing::puma;

// Every vertex lies on or behind every face plane (outward normals), every face is planar and
// has at least 3 vertices, and every vertex is used: the faces bound a convex solid.
void expect_convex_and_outward(const ConvexPolyhedron& p) {
  ASSERT_GE(p.vertices.size(), 4u) << p.name;
  std::vector<bool> used(p.vertices.size(), false);
  for (const auto& face : p.faces) {
    ASSERT_GE(face.size(), 3u) << p.name;
    Vector3 normal = Vector3::Zero();
    for (std::size_t i = 0; i < face.size(); ++i) {
      normal += p.vertices[face[i]].cross(p.vertices[face[(i + 1) % face.size()]]);
      used[face[i]] = true;
    }
    ASSERT_GT(normal.norm(), 1e-9) << p.name;
    normal.normalize();
    const Vector3& origin = p.vertices[face[0]];
    for (int index : face) {
      EXPECT_NEAR(normal.dot(p.vertices[index] - origin), 0.0, 1e-12) << p.name << " face not planar";
    }
    for (const auto& v : p.vertices) {
      // 1e-12 m: vertices on the plane differ from it by round-off only.
      EXPECT_LE(normal.dot(v - origin), 1e-12) << p.name << " vertex in front of a face";
    }
  }
  EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](bool u) { return u; })) << p.name;
}

double min_coordinate(const ConvexPolyhedron& p, int axis) {
  double value = 1e9;
  for (const auto& v : p.vertices) value = std::min(value, v(axis));
  return value;
}
double max_coordinate(const ConvexPolyhedron& p, int axis) {
  double value = -1e9;
  for (const auto& v : p.vertices) value = std::max(value, v(axis));
  return value;
}

TEST(LinkGeometry, EveryPartOfEveryLinkIsAConvexPolyhedronWithOutwardFaces) {
  const auto links = puma_link_geometry(puma());
  ASSERT_EQ(links.size(), 7u);
  for (std::size_t i = 0; i < links.size(); ++i) {
    EXPECT_EQ(links[i].link, static_cast<int>(i));
    EXPECT_FALSE(links[i].parts.empty()) << links[i].name;
    for (const auto& part : links[i].parts) expect_convex_and_outward(part);
  }
}

TEST(LinkGeometry, LinksCoverTheSegmentsBetweenTheirJointAxes) {
  const RobotModel& m = puma();
  const auto links = puma_link_geometry(m);
  const auto in_any = [](const LinkGeometry& link, const Vector3& p) {
    for (const auto& part : link.parts) {
      if (contains(part, p)) return true;
    }
    return false;
  };
  const double a2 = m.dh[1].a_m, d3 = m.dh[2].d_m, d4 = m.dh[3].d_m;
  // Upper arm (frame 2): from the shoulder (x2 = -a2) to the elbow (x2 = 0), beside the forearm.
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    EXPECT_TRUE(in_any(links[2], Vector3(-a2 * s, 0.0, d3 + 0.1))) << s;
  }
  // Forearm (frame 3): along z3 from the elbow towards the wrist.
  for (double z : {0.0, 0.1, 0.2, d4 - 0.11}) EXPECT_TRUE(in_any(links[3], Vector3(0, 0, z))) << z;
  // The wrist centre is inside the link 5 hub; the shoulder inside the link 1 hub.
  EXPECT_TRUE(in_any(links[5], Vector3::Zero()));
  EXPECT_TRUE(in_any(links[1], Vector3::Zero()));
  // The pedestal stands on the floor of B and stops below the shoulder.
  EXPECT_NEAR(min_coordinate(links[0].parts[0], 2), 0.0, 1e-12);
  EXPECT_LT(max_coordinate(links[0].parts[0], 2), m.dh[0].d_m);
}

TEST(LinkGeometry, UpperArmAndForearmDoNotOverlapAtQz) {
  // They sit side by side (upper arm further out along the joint 3 axis), so the forearm's
  // largest extent along z2 is below the upper arm's smallest.
  const RobotModel& m = puma();
  const auto links = puma_link_geometry(m);
  const FkResult fk = forward_kinematics(m, m.configuration("qz"));
  const geometry::Pose X_23 = fk.X_BL[1].inverse() * fk.X_BL[2];
  double forearm_max_z2 = -1e9;
  for (const auto& part : links[3].parts) {
    forearm_max_z2 = std::max(forearm_max_z2, max_coordinate(transformed(part, X_23), 2));
  }
  EXPECT_LT(forearm_max_z2, min_coordinate(links[2].parts[0], 2));
}

TEST(Gripper, ThePadsAreTheOpeningApartAndThePalmSitsOnTheFlange) {
  const auto links = puma_link_geometry(puma());
  for (double opening : {0.0, 0.03, 0.08}) {
    const GripperGeometry g = parallel_jaw_gripper(opening);
    expect_convex_and_outward(g.palm);
    expect_convex_and_outward(g.finger_left);
    expect_convex_and_outward(g.finger_right);
    EXPECT_NEAR(min_coordinate(g.finger_left, 1) - max_coordinate(g.finger_right, 1), opening, 1e-12);
    EXPECT_NEAR(min_coordinate(g.palm, 2), max_coordinate(links[6].parts[0], 2), 1e-12);
    EXPECT_NEAR(min_coordinate(g.finger_left, 2), max_coordinate(g.palm, 2), 1e-12);
    EXPECT_NEAR(max_coordinate(g.finger_left, 2), g.X_6Tip.translation().z(), 1e-12);
    EXPECT_TRUE(contains(g.palm, Vector3(0, 0, g.X_6G.translation().z() - 0.05)));
    EXPECT_LT(g.X_6G.translation().z(), g.X_6Tip.translation().z());
  }
}

TEST(Gripper, AnOpeningOutsideItsRangeIsRejectedWithTheValue) {
  try {
    parallel_jaw_gripper(0.09);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gripper opening 0.090000 m outside [0, 0.080000] m"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(parallel_jaw_gripper(-0.001), std::invalid_argument);
}

TEST(Polyhedra, PrismsRejectConcaveOrClockwisePolygonsAndEmptyHeights) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<Eigen::Vector2d> clockwise(square.rbegin(), square.rend());
  EXPECT_THROW(make_prism("cw", clockwise, 0, 1), std::invalid_argument);
  const std::vector<Eigen::Vector2d> dart = {{0, 0}, {2, 0}, {1, 0.2}, {1, 2}};
  EXPECT_THROW(make_prism("dart", dart, 0, 1), std::invalid_argument);
  EXPECT_THROW(make_prism("flat", square, 1, 1), std::invalid_argument);
}

TEST(Polyhedra, ABoxContainsItsCentreButNotAPointBeyondAFace) {
  const ConvexPolyhedron box = make_box("b", Vector3(0.1, 0.2, 0.3),
                                        geometry::make_pose(geometry::Matrix3::Identity(), {1, 0, 0}));
  expect_convex_and_outward(box);
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.faces.size(), 6u);
  EXPECT_TRUE(contains(box, Vector3(1, 0, 0)));
  EXPECT_TRUE(contains(box, Vector3(1.1, 0.2, 0.3)));  // a corner
  EXPECT_FALSE(contains(box, Vector3(1.1001, 0, 0)));
}

TEST(Polyhedra, ConvexHull2dDropsInteriorAndCollinearPointsCounterClockwise) {
  const auto hull = convex_hull_2d({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}});
  ASSERT_EQ(hull.size(), 4u);
  double area2 = 0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto& a = hull[i];
    const auto& b = hull[(i + 1) % hull.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_NEAR(area2, 8.0, 1e-12);  // positive: counter-clockwise, twice the 2x2 area
}

}  // namespace
}  // namespace teleprog::robot
