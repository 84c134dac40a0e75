#pragma once
// The operator's model of the workcell (seed §5.1, §4.7): rigid polyhedral objects loaded from the
// `scene:` part of a scenario file. Schema: docs/scene_schema.md.

#include "common/config/config.h"
#include "operator_station/world/polyhedron.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace teleprog::world {

struct Object {
  std::string name;
  Pose X_WO = Pose::Identity();  ///< object frame O in the world W
  Polyhedron shape;              ///< boundary representation in O (contact features)
  std::vector<Polyhedron> pieces;  ///< convex decomposition in O ({shape} when shape is convex)
  bool fixed = true;     ///< never moves (table, wall)
  bool movable = false;  ///< can be grasped and carried
  bool pushable = false;  ///< can be pushed (seed §6.4)
  double friction = 0.5;  ///< Coulomb coefficient, dimensionless
  std::optional<double> mass_kg;
};

using NamePair = std::pair<std::string, std::string>;

struct Scene {
  std::vector<Object> objects;
  std::vector<NamePair> wanted;    ///< §5.6 wanted collision list (MO, environment)
  std::vector<NamePair> unwanted;  ///< §5.6 unwanted collision list
  const Object* find(const std::string& name) const;
};

/// Builds the scene from a scenario's `scene:` node. Mesh file paths are relative to
/// `base_dir` (normally the scenario file's folder). @throws config::Error
/// "FILE:LINE:COL: FIELD: reason" for every invalid input (unknown shape types or keys, NaN or
/// infinite numbers, open or non-manifold meshes, inward normals, degenerate faces, shapes
/// declared convex that are not, non-convex pieces, duplicate names).
Scene load_scene(const config::Node& scene, const std::string& base_dir);

/// Loads a scenario file and its `scene:` part. @throws config::Error as above.
Scene load_scene_file(const std::string& scenario_path);

/// Pose from {xyz_m: [x, y, z], rpy_rad: [rx, ry, rz]} (Paul RPY, both optional).
Pose parse_pose(const config::Node& node);

}  // namespace teleprog::world
