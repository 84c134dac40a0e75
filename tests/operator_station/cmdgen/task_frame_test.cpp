#include "operator_station/cmdgen/task_frame.h"

#include "tests/operator_station/cmdgen/cmdgen_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace teleprog::cmdgen {
namespace {

using testing::make_contact;
using world::ContactType;
using world::FeatureType;

// Frames are built from unit vectors by cross products: 1e-12 covers double rounding.
constexpr double kTol = 1e-12;
// The robot base's axes are W's (the contacts below are in B = W's axes).
const Matrix3 kR_BW = Matrix3::Identity();

void expect_right_handed_orthonormal(const TaskFrame& f) {
  EXPECT_NEAR((f.R_BT.transpose() * f.R_BT - Matrix3::Identity()).norm(), 0.0, kTol);
  EXPECT_NEAR(f.R_BT.determinant(), 1.0, kTol);
  EXPECT_NEAR((f.n_y().cross(f.n_z()) - f.n_x()).norm(), 0.0, kTol);  // n_x = n_y x n_z
}

TEST(TaskFrame, EdgeContactHasOriginAtTheCentroidZAlongTheNormalAndYAlongTheEdge) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 50; ++k) {
    const Vector3 n = Vector3(n01(rng), n01(rng), n01(rng)).normalized();
    Vector3 e = n.cross(Vector3(n01(rng), n01(rng), n01(rng))).normalized();
    const Vector3 p(n01(rng), n01(rng), n01(rng));
    const auto c = make_contact(FeatureType::edge, 1, FeatureType::face, 0, ContactType::edge_face,
                                p, n, e);
    const TaskFrame f = contact_task_frame(c, kR_BW);
    EXPECT_NEAR((f.p_BoTo_B - p).norm(), 0.0, kTol);
    EXPECT_NEAR((f.n_z() - n).norm(), 0.0, kTol);
    EXPECT_NEAR((f.n_y() - e).norm(), 0.0, 1e-9);
    expect_right_handed_orthonormal(f);
  }
}

TEST(TaskFrame, EdgeNotQuiteInTheContactPlaneIsProjectedOntoIt) {
  // An edge/face contact within the §5.5 upgrade tolerance: e is 0.01 rad off the plane.
  const Vector3 e(std::cos(0.01), 0.0, std::sin(0.01));
  const auto c = make_contact(FeatureType::edge, 1, FeatureType::face, 0, ContactType::edge_face,
                              Vector3::Zero(), Vector3::UnitZ(), e);
  const TaskFrame f = contact_task_frame(c, kR_BW);
  EXPECT_NEAR((f.n_y() - Vector3::UnitX()).norm(), 0.0, kTol);
  EXPECT_NEAR((f.n_x() - (-Vector3::UnitY())).norm(), 0.0, kTol);  // x = y cross z
  expect_right_handed_orthonormal(f);
}

TEST(TaskFrame, ContactWithoutEdgeTakesWorldYInThePlaneOrTheHint) {
  const Vector3 n = Vector3(0.0, -0.3, 1.0).normalized();  // a tilted face
  const auto c = make_contact(FeatureType::vertex, 0, FeatureType::face, 0,
                              ContactType::vertex_face, Vector3(1, 2, 3), n);
  const TaskFrame f = contact_task_frame(c, kR_BW);
  const Vector3 y_expected = (Vector3::UnitY() - n.y() * n).normalized();
  EXPECT_NEAR((f.n_y() - y_expected).norm(), 0.0, kTol);
  expect_right_handed_orthonormal(f);
  // A hint (e.g. the edge a pivot brings down) wins over the default.
  const TaskFrame h = contact_task_frame(c, kR_BW, Vector3(1.0, 0.0, 0.0));
  EXPECT_NEAR(h.n_y().dot(n), 0.0, kTol);
  EXPECT_GT(h.n_y().x(), 0.99);
  expect_right_handed_orthonormal(h);
  // A wall facing -y (W's y is its normal): the in-plane direction is W's z.
  const auto wall = make_contact(FeatureType::vertex, 0, FeatureType::face, 0,
                                 ContactType::vertex_face, Vector3::Zero(), -Vector3::UnitY());
  EXPECT_NEAR((contact_task_frame(wall, kR_BW).n_y() - Vector3::UnitZ()).norm(), 0.0, kTol);
}

TEST(TaskFrame, MissingNormalIsRejectedNamingTheContact) {
  auto c = make_contact(FeatureType::vertex, 0, FeatureType::face, 0, ContactType::vertex_face,
                        Vector3::Zero(), Vector3::Zero());
  try {
    contact_task_frame(c, kR_BW);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertex/face"), std::string::npos) << e.what();
  }
  EXPECT_THROW(task_frame({}, false, kR_BW), std::invalid_argument);
}

TEST(TaskFrame, SeveralContactsUseTheHighestOrderOneAndTheCreaseAsY) {
  // A vertex/face on a wall facing -x plus a face/face on the table: the table (plane) is
  // primary; y runs along the crease, x points into the wall.
  const auto wall = make_contact(FeatureType::vertex, 0, FeatureType::face, 0,
                                 ContactType::vertex_face, Vector3(0.5, 0, 0.05), -Vector3::UnitX(),
                                 Vector3::Zero(), 3);
  const auto table = make_contact(FeatureType::face, 2, FeatureType::face, 0,
                                  ContactType::face_face, Vector3(0.4, 0, 0), Vector3::UnitZ());
  const std::vector<Contact> both{wall, table};
  EXPECT_EQ(primary_contact(both, false, kR_BW), 1);
  const TaskFrame f = task_frame(both, false, kR_BW);
  EXPECT_NEAR((f.p_BoTo_B - table.p_B).norm(), 0.0, kTol);
  EXPECT_NEAR((f.n_z() - Vector3::UnitZ()).norm(), 0.0, kTol);
  EXPECT_NEAR((f.n_y() - Vector3::UnitY()).norm(), 0.0, kTol);
  EXPECT_NEAR((f.n_x() - Vector3::UnitX()).norm(), 0.0, kTol);
  // In pivot mode the pivot point (lowest order, §6.3.9) is primary.
  EXPECT_EQ(primary_contact(both, true, kR_BW), 0);
  // The selection keeps both contacts while sliding: x and z force controlled, pushing into the
  // wall (+x) and the table (-z).
  const Compliance c = compliance(both, 1, f, false);
  EXPECT_EQ(c.force, (std::array<bool, 6>{true, false, true, true, true, false}));
  EXPECT_DOUBLE_EQ(c.preload_coef[0], 1.0);
  EXPECT_DOUBLE_EQ(c.preload_coef[2], -1.0);
  EXPECT_EQ(c.contact_axis, (std::vector<int>{0, 2}));
}

TEST(TaskFrame, TiesGoToThePreviousPrimaryThenToTheSupportingSurface) {
  const auto wall = make_contact(FeatureType::face, 1, FeatureType::face, 0,
                                 ContactType::face_face, Vector3::Zero(), -Vector3::UnitX());
  const auto table = make_contact(FeatureType::face, 2, FeatureType::face, 0,
                                  ContactType::face_face, Vector3::Zero(), Vector3::UnitZ());
  EXPECT_EQ(primary_contact({wall, table}, false, kR_BW), 1);
  EXPECT_EQ(primary_contact({wall, table}, false, kR_BW, key_of(wall)), 0);
}

TEST(TaskFrame, SelectionFollowsTheContactClassOfSection83) {
  const TaskFrame f;
  auto sel = [&](ContactType type, FeatureType a, FeatureType b) {
    return compliance({make_contact(a, 0, b, 0, type, Vector3::Zero(), Vector3::UnitZ(),
                                    Vector3::UnitY())},
                      0, f, false)
        .force;
  };
  using A = std::array<bool, 6>;
  EXPECT_EQ(sel(ContactType::vertex_face, FeatureType::vertex, FeatureType::face),
            (A{false, false, true, false, false, false}));
  EXPECT_EQ(sel(ContactType::edge_face, FeatureType::edge, FeatureType::face),
            (A{false, false, true, true, false, false}));
  EXPECT_EQ(sel(ContactType::face_face, FeatureType::face, FeatureType::face),
            (A{false, false, true, true, true, false}));
}

TEST(TaskFrame, PushingFrameIsEquation26) {
  // Pushing contact normal from the pushed object towards MO (-y, MO behind it), table below.
  const TaskFrame f = pushing_frame(Vector3(0, 0.1, 0.02), -Vector3::UnitY(), Vector3::UnitZ());
  EXPECT_NEAR((f.n_x() - Vector3::UnitY()).norm(), 0.0, kTol);  // the sliding direction
  EXPECT_NEAR((f.n_z() - Vector3::UnitZ()).norm(), 0.0, kTol);
  const Vector3 np = -Vector3::UnitY(), ns = Vector3::UnitZ();
  EXPECT_NEAR((f.n_x() - np.cross(ns).cross(ns).normalized()).norm(), 0.0, kTol);
  EXPECT_NEAR((f.n_y() - np.cross(ns).normalized()).norm(), 0.0, kTol);
  expect_right_handed_orthonormal(f);
  EXPECT_THROW(pushing_frame(Vector3::Zero(), Vector3::UnitZ(), Vector3::UnitZ()),
               std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::cmdgen
