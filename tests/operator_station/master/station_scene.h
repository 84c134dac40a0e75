#pragma once
// Scenes shared by the station tests and the benchmark: a 0.1 m cube held at E above a table,
// a wall at x = wall_x_m, optional pushable block and clutter.

#include "common/geometry/rpy.h"
#include "operator_station/world/world.h"

#include <random>
#include <string>
#include <vector>

namespace teleprog::station_test {

using geometry::Pose;
using geometry::Vector3;

inline world::Object box_object(const std::string& name, const Vector3& size, const Pose& X_WO,
                                bool fixed) {
  world::Object o;
  o.name = name;
  o.X_WO = X_WO;
  o.shape = world::Polyhedron::box(size);
  o.pieces = {o.shape};
  o.fixed = fixed;
  o.movable = !fixed;
  return o;
}

inline Pose at(const Vector3& p, double yaw_rad = 0.0) {
  return geometry::make_pose_rpy(p, Vector3(0, 0, yaw_rad));
}

struct CornerSceneOptions {
  double yaw_rad = 0.0;         ///< yaw of the held cube (and of E)
  Vector3 box_center_W = Vector3(0.0, 0.0, 0.10);
  double wall_x_m = 0.30;       ///< the wall's face towards the cube
  bool second_wall = false;     ///< a wall at y = +0.30 too (three-constraint corner)
  int clutter = 0;              ///< extra fixed boxes far from the working area
  unsigned seed = 1;
};

/// The held cube is body "mo"; E sits 0.1 m above its centre, same orientation.
inline world::World make_corner_world(const CornerSceneOptions& o = {}) {
  world::Scene scene;
  scene.objects.push_back(box_object("table", Vector3(2.0, 2.0, 0.1), at(Vector3(0, 0, -0.05)), true));
  scene.objects.push_back(
      box_object("wall", Vector3(0.1, 2.0, 0.6), at(Vector3(o.wall_x_m + 0.05, 0, 0.3)), true));
  if (o.second_wall) {
    scene.objects.push_back(
        box_object("wall_y", Vector3(2.0, 0.1, 0.6), at(Vector3(0, o.wall_x_m + 0.05, 0.3)), true));
  }
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int i = 0; i < o.clutter; ++i) {
    // Clutter on the table's far half (x < -0.3), where the tests never go.
    const Vector3 c(-0.35 - 0.55 * (0.5 + 0.5 * u(rng)), u(rng), 0.05);
    scene.objects.push_back(box_object("clutter" + std::to_string(i), Vector3(0.05, 0.05, 0.1),
                                       at(c, u(rng)), true));
  }
  scene.objects.push_back(box_object("mo", Vector3(0.1, 0.1, 0.1), at(o.box_center_W, o.yaw_rad), false));
  world::WorldParams params;
  const Pose X_WE = at(o.box_center_W + Vector3(0, 0, 0.1), o.yaw_rad);
  world::World w(std::move(scene), params, X_WE);
  w.grasp("mo");
  return w;
}

}  // namespace teleprog::station_test
