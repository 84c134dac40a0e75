#pragma once
// Scenes shared by the world and virtual-slave benchmarks (tests/operator_station/world/world_bench.cpp,
// tests/operator_station/slave/slave_bench.cpp).

#include "test_shapes.h"

#include <algorithm>
#include <random>
#include <string>

namespace teleprog::world::test {

/// 30 random convex objects (hulls of 500 points, ~0.04 m) on a 6 x 5 grid with 0.25 m spacing,
/// each resting on z = 0 (its lowest vertex), plus a movable 60 mm cube "block" resting on obj0's
/// top 0.1 mm above it (vertex/face: obj0 is round). Returns the scene and, in *X_block, the
/// block's pose. Seeded: the same scene every run.
inline Scene random_object_field(Pose* X_block, unsigned seed = 2026) {
  std::mt19937 rng(seed);
  Scene s;
  for (int i = 0; i < 30; ++i) {
    const Polyhedron P = random_convex(rng, 500, 0.04);
    const double x = 0.25 * (i % 6), y = 0.25 * (i / 6);
    double zmin = 1e9;
    for (const auto& v : P.vertices()) zmin = std::min(zmin, v.z());
    s.objects.push_back(object("obj" + std::to_string(i), P, make({x, y, -zmin})));
  }
  const Object& o0 = s.objects[0];
  double top = -1e9;
  for (const auto& v : o0.shape.vertices()) top = std::max(top, (o0.X_WO * v).z());
  Pose X = make({o0.X_WO.translation().x(), o0.X_WO.translation().y(), top + 0.03 + 1e-3});
  const Polyhedron cube = Polyhedron::box({0.06, 0.06, 0.06});
  X.translation().z() -= exact_convex_distance(cube, X, o0.shape, o0.X_WO).distance_m - 1e-4;
  s.objects.push_back(object("block", cube, X, false));
  *X_block = X;
  return s;
}

}  // namespace teleprog::world::test
