#include "common/geometry/mesh_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace teleprog::geometry {
namespace {

const std::vector<Vector3> kCube = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
const std::vector<std::vector<int>> kCubeFaces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                                  {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

std::string error_of(const std::vector<Vector3>& v, const std::vector<std::vector<int>>& f) {
  try {
    check_closed_mesh(v, f);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MeshCheck, AUnitCubeIsClosedOutwardWithUnitVolume) {
  const ClosedMesh m = check_closed_mesh(kCube, kCubeFaces);
  EXPECT_NEAR(m.volume_m3, 1.0, 1e-12);
  ASSERT_EQ(m.normals.size(), 6u);
  EXPECT_NEAR(m.normals[0].z(), -1.0, 1e-12);  // the bottom face looks down
  EXPECT_NEAR(m.tolerance_m, 1e-9 * std::sqrt(3.0), 1e-18);
}

TEST(MeshCheck, EachBrokenMeshIsNamedByWhatIsWrong) {
  auto open = kCubeFaces;
  open.pop_back();
  EXPECT_NE(error_of(kCube, open).find("the mesh is not closed"), std::string::npos);
  auto inward = kCubeFaces;
  for (auto& f : inward) std::reverse(f.begin(), f.end());
  EXPECT_NE(error_of(kCube, inward).find("face normals point inward"), std::string::npos);
  auto degenerate = kCubeFaces;
  degenerate.push_back({0, 0, 1});
  EXPECT_NE(error_of(kCube, degenerate).find("face 6 repeats vertex 0 (degenerate face)"), std::string::npos);
  auto doubled = kCubeFaces;
  doubled.push_back(kCubeFaces[0]);
  EXPECT_NE(error_of(kCube, doubled).find("non-manifold mesh or inconsistent face orientation"), std::string::npos);
  auto nan = kCube;
  nan[3].x() = std::nan("");
  EXPECT_EQ(error_of(nan, kCubeFaces), "vertex 3 is not finite");
  EXPECT_EQ(error_of(kCube, {kCubeFaces[0], kCubeFaces[1], kCubeFaces[2]}),
            "a closed polyhedron needs at least 4 faces, got 3");
}

}  // namespace
}  // namespace teleprog::geometry
