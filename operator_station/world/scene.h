#pragma once
// The operator's model of the workcell (seed §5.1, §4.7): rigid polyhedral objects built from the
// `scene:` part of a scenario file. Schema: docs/scene_schema.md. The file is read by the one
// scene loader both sites share (common/scenario: scenario::parse_scene); this unit builds the
// station's boundary representations from its objects and checks what only a B-rep can (closed,
// manifold, outward, declared-convex shapes that are, pieces that cover the shape).
//
//   const world::Scene scene = world::build_scene(scenario.objects, scenario.wanted, scenario.unwanted);

#include "common/config/config.h"
#include "common/scenario/scenario.h"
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

/// The B-rep scene of the common loader's objects and collision lists. @throws config::Error
/// "FILE:LINE:COL: FIELD: reason" at the object's field for open or non-manifold meshes, inward
/// normals, degenerate faces, convex shapes with points inside the hull, shapes declared convex
/// that are not, non-convex pieces and pieces that do not cover the shape.
Scene build_scene(const std::vector<scenario::Object>& objects, const std::vector<NamePair>& wanted,
                  const std::vector<NamePair>& unwanted);

/// Parses a scenario's `scene:` node (scenario::parse_scene) and builds it. Mesh file paths are
/// relative to `base_dir` (normally the scenario file's folder). @throws config::Error
/// "FILE:LINE:COL: FIELD: reason" for every invalid input (unknown shape types or keys, NaN or
/// infinite numbers, duplicate names, and everything build_scene checks).
Scene load_scene(const config::Node& scene, const std::string& base_dir);

/// Loads a scenario file's `scene:` part (the rest of the file is not checked).
/// @throws config::Error as above.
Scene load_scene_file(const std::string& scenario_path);

}  // namespace teleprog::world
