// Exact convex decomposition of closed meshes (common/geometry/convex_decomposition.h): the
// pieces partition the solid (checked against an independent point-in-solid test at seeded
// random points), merge to the few pieces a person would draw, and bad meshes are refused.
#include "common/geometry/convex_decomposition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace teleprog::geometry {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

struct Mesh {
  std::vector<Vector3> v;
  std::vector<std::vector<int>> f;
};

// A right prism over `poly` (counter-clockwise in xy) from z = 0 to z = h, faces outward.
Mesh prism(const Polygon& poly, double h) {
  Mesh m;
  const int n = static_cast<int>(poly.size());
  for (const auto& p : poly) m.v.emplace_back(p.x(), p.y(), 0.0);
  for (const auto& p : poly) m.v.emplace_back(p.x(), p.y(), h);
  std::vector<int> bottom, top;
  for (int i = 0; i < n; ++i) bottom.push_back(n - 1 - i), top.push_back(n + i);
  m.f = {bottom, top};
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.f.push_back({i, j, n + j, n + i});
  }
  return m;
}

bool inside_polygon(const Polygon& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

// Seeded random points in the bounding box: a point inside the solid lies in exactly one piece
// (in one when the planes are loosened by 1e-9, in at most one when tightened by 1e-9), a point
// outside in none. The 1e-9 slack is the decomposition's tolerance at these sizes.
template <class Inside>
void expect_partition(const std::vector<ConvexPiece>& pieces, const Vector3& lo, const Vector3& hi,
                      Inside inside) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int in_count = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vector3 p = lo + Vector3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
    int loose = 0, strict = 0;
    for (const auto& piece : pieces) {
      loose += piece.contains(p, 1e-9) ? 1 : 0;
      strict += piece.contains(p, -1e-9) ? 1 : 0;
    }
    if (inside(p)) {
      ++in_count;
      EXPECT_GE(loose, 1) << p.transpose();
      EXPECT_LE(strict, 1) << p.transpose();
    } else {
      EXPECT_EQ(strict, 0) << p.transpose();
    }
  }
  EXPECT_GT(in_count, 400);  // the sample does probe the solid
}

double total_volume(const std::vector<ConvexPiece>& pieces) {
  double v = 0;
  for (const auto& p : pieces) v += p.volume;
  return v;
}

void expect_prism_decomposes(const Polygon& poly, double h, std::size_t expected_pieces) {
  const Mesh m = prism(poly, h);
  const auto pieces = convex_decomposition(m.v, m.f);
  EXPECT_EQ(pieces.size(), expected_pieces);
  EXPECT_NEAR(total_volume(pieces), mesh_volume(m.v, m.f), 1e-12 * mesh_volume(m.v, m.f));
  Vector3 lo = Vector3::Constant(1e9), hi = -lo;
  for (const auto& p : m.v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  expect_partition(pieces, lo, hi, [&](const Vector3& p) {
    return p.z() > 0 && p.z() < h && inside_polygon(poly, p.head<2>());
  });
}

TEST(ConvexDecomposition, AConvexMeshIsOnePiece) {
  expect_prism_decomposes({{0, 0}, {0.1, 0}, {0.1, 0.05}, {0, 0.05}}, 0.02, 1);
  expect_prism_decomposes({{0, 0}, {0.1, 0}, {0.12, 0.05}, {0.05, 0.09}, {-0.02, 0.04}}, 0.03, 1);
}

TEST(ConvexDecompositionPrisms, AnLBracketIsTwoPieces) {
  expect_prism_decomposes({{0, 0}, {0.1, 0}, {0.1, 0.01}, {0.01, 0.01}, {0.01, 0.1}, {0, 0.1}}, 0.02, 2);
}

TEST(ConvexDecompositionPrisms, AUChannelIsThreePieces) {
  expect_prism_decomposes({{0, 0}, {0.03, 0}, {0.03, 0.03}, {0.02, 0.03}, {0.02, 0.01}, {0.01, 0.01},
                           {0.01, 0.03}, {0, 0.03}},
                          0.05, 3);
}

TEST(ConvexDecompositionPrisms, AVGrooveBlockIsTwoPieces) {
  expect_prism_decomposes({{0, 0}, {0.04, 0}, {0.04, 0.02}, {0.03, 0.02}, {0.02, 0.01}, {0.01, 0.02},
                           {0, 0.02}},
                          0.03, 2);
}

TEST(ConvexDecompositionPrisms, AStarIsCutIntoConvexPiecesThatCoverItExactly) {
  Polygon star;
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 == 0 ? 0.05 : 0.02, a = 2 * 3.14159265358979323846 * i / 10;
    star.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  const Mesh m = prism(star, 0.01);
  const auto pieces = convex_decomposition(m.v, m.f);
  EXPECT_GE(pieces.size(), 3u);  // at least ceil(5 reflex corners / 2) + 1
  EXPECT_LE(pieces.size(), 10u);
  EXPECT_NEAR(total_volume(pieces), mesh_volume(m.v, m.f), 1e-12 * mesh_volume(m.v, m.f));
  expect_partition(pieces, Vector3(-0.05, -0.05, 0), Vector3(0.05, 0.05, 0.01), [&](const Vector3& p) {
    return p.z() > 0 && p.z() < 0.01 && inside_polygon(star, p.head<2>());
  });
}

// The boundary of a union of unit voxels (filled(i, j, k) on an n^3 grid), one outward square
// per voxel face that borders an empty voxel.
template <class Filled>
Mesh voxels(int n, Filled filled) {
  Mesh m;
  auto vid = [&](int i, int j, int k) { return (i * (n + 1) + j) * (n + 1) + k; };
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) m.v.emplace_back(i, j, k);
  auto full = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < n && j < n && k < n && filled(i, j, k);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        if (!full(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = 0; side < 2; ++side) {
            int c[3] = {i, j, k};
            c[axis] += side == 0 ? -1 : 1;
            if (full(c[0], c[1], c[2])) continue;
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            std::vector<int> quad;
            for (const auto& [du, dw] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
              int p[3] = {i, j, k};
              p[axis] += side;
              p[u] += du;
              p[w] += dw;
              quad.push_back(vid(p[0], p[1], p[2]));
            }
            if (side == 0) std::reverse(quad.begin(), quad.end());  // u x w = +axis
            m.f.push_back(quad);
          }
        }
      }
  return m;
}

TEST(ConvexDecomposition, ACubeWithACornerCutOutIsAtMostThreePieces) {
  // [0, 2]^3 without [1, 2]^3: three reflex edges meeting at (1, 1, 1), 24 coplanar squares.
  const Mesh m = voxels(2, [](int i, int j, int k) { return !(i == 1 && j == 1 && k == 1); });
  ASSERT_NEAR(mesh_volume(m.v, m.f), 7.0, 1e-12);
  const auto pieces = convex_decomposition(m.v, m.f);
  EXPECT_LE(pieces.size(), 3u);
  EXPECT_GE(pieces.size(), 2u);
  EXPECT_NEAR(total_volume(pieces), 7.0, 1e-9);
  expect_partition(pieces, Vector3::Zero(), Vector3::Constant(2), [](const Vector3& p) {
    return !(p.x() > 1 && p.y() > 1 && p.z() > 1);
  });
}

TEST(ConvexDecomposition, AVoxelStaircaseIsCoveredExactly) {
  // Steps of a 4^3 grid (k <= 3 - i): 4 boxes; coplanar voxel faces merge back into them.
  const Mesh m = voxels(4, [](int i, int, int k) { return k <= 3 - i; });
  const auto pieces = convex_decomposition(m.v, m.f);
  EXPECT_EQ(pieces.size(), 4u);
  EXPECT_NEAR(total_volume(pieces), 40.0, 1e-9);
  expect_partition(pieces, Vector3::Zero(), Vector3::Constant(4), [](const Vector3& p) {
    return p.z() < 4 - std::floor(p.x());
  });
}

TEST(ConvexDecomposition, AnOpenMeshIsRefusedAsNotClosed) {
  Mesh m = prism({{0, 0}, {0.1, 0}, {0.1, 0.01}, {0.01, 0.01}, {0.01, 0.1}, {0, 0.1}}, 0.02);
  m.f.pop_back();  // one side face missing
  try {
    convex_decomposition(m.v, m.f);
    FAIL() << "expected ConvexDecompositionError";
  } catch (const ConvexDecompositionError& e) {
    EXPECT_NE(std::string(e.what()).find("not closed and consistently oriented"), std::string::npos)
        << e.what();
  }
}

TEST(ConvexDecomposition, AnInsideOutMeshIsRefusedNamingBothVolumes) {
  Mesh m = prism({{0, 0}, {0.1, 0}, {0.1, 0.01}, {0.01, 0.01}, {0.01, 0.1}, {0, 0.1}}, 0.02);
  for (auto& f : m.f) std::reverse(f.begin(), f.end());
  try {
    convex_decomposition(m.v, m.f);
    FAIL() << "expected ConvexDecompositionError";
  } catch (const ConvexDecompositionError& e) {
    EXPECT_NE(std::string(e.what()).find("but the mesh encloses -"), std::string::npos) << e.what();
  }
}

TEST(ConvexDecomposition, AMeshNeedingMoreCellsThanAllowedIsRefusedNamingTheLimit) {
  const Mesh m = prism({{0, 0}, {0.03, 0}, {0.03, 0.03}, {0.02, 0.03}, {0.02, 0.01}, {0.01, 0.01},
                        {0.01, 0.03}, {0, 0.03}},
                       0.05);
  ConvexDecompositionOptions o;
  o.max_cells = 2;
  try {
    convex_decomposition(m.v, m.f, o);
    FAIL() << "expected ConvexDecompositionError";
  } catch (const ConvexDecompositionError& e) {
    EXPECT_NE(std::string(e.what()).find("needs more than 2 cells"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleprog::geometry
