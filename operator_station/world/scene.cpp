#include "operator_station/world/scene.h"

#include "common/geometry/convex_decomposition.h"
#include "common/geometry/mesh_file.h"

#include <optional>

namespace teleprog::world {
namespace {

// A B-rep error located at the shape's node (or at `key` of it) when the loader gave one.
[[noreturn]] void fail_at(const std::optional<config::Node>& node, const std::string& key, const std::string& message) {
  if (!node) throw config::Error("", 0, 0, "", message);
  if (!key.empty() && node->has(key)) (*node)[key].fail(message);
  node->fail(message);
}

std::string concavity(const Polyhedron& shape) {
  for (const auto& e : shape.edges()) {
    if (e.convexity == Convexity::concave) {
      return " (edge " + std::to_string(e.v0) + "-" + std::to_string(e.v1) + " is concave)";
    }
  }
  return " (a vertex lies outside a face plane)";
}

Polyhedron mesh_brep(const scenario::Shape& s) {
  if (s.mesh_file.empty()) return Polyhedron::from_mesh(s.vertices_m, s.faces);
  try {
    return Polyhedron::from_mesh(s.vertices_m, s.faces);
  } catch (const PolyhedronError& e) {
    fail_at(s.node, "file", geometry::mesh_file_error(s.mesh_file, e.what()));
  }
}

/// The shape's B-rep in the object frame (its `pose` applied).
Polyhedron brep_of(const scenario::Shape& s) {
  Polyhedron shape;
  try {
    switch (s.type) {
      case scenario::ShapeType::kBox: shape = Polyhedron::box(s.size_m); break;
      case scenario::ShapeType::kConvex: shape = Polyhedron::convex_hull(s.vertices_m, true); break;
      case scenario::ShapeType::kMesh: shape = mesh_brep(s); break;
    }
  } catch (const PolyhedronError& e) {
    fail_at(s.node, "", e.what());
  }
  if (s.type == scenario::ShapeType::kMesh && s.convex && !shape.is_convex()) {
    fail_at(s.node, "convex", "the mesh is declared convex but is not" + concavity(shape));
  }
  return s.X_OS.isApprox(Pose::Identity(), 0.0) ? shape : shape.transformed(s.X_OS);
}

// The exact convex decomposition of the B-rep of a concave shape given without `pieces:`.
std::vector<Polyhedron> decompose(const Polyhedron& shape, const std::optional<config::Node>& node) {
  std::vector<std::vector<int>> loops;
  for (const auto& f : shape.faces()) loops.push_back(f.loop);
  std::vector<Polyhedron> pieces;
  try {
    for (const auto& piece : geometry::convex_decomposition(shape.vertices(), loops)) {
      pieces.push_back(Polyhedron::convex_hull(piece.vertices, false));
    }
  } catch (const std::exception& e) {  // ConvexDecompositionError, PolyhedronError
    fail_at(node, "", geometry::decomposition_failure(e.what()));
  }
  return pieces;
}

/// The convex pieces: the file's (each checked), the common loader's decomposition of a concave
/// shape (or the B-rep's, when the loader left it), or the shape itself.
std::vector<Polyhedron> pieces_of(const scenario::Object& o, const Polyhedron& shape) {
  std::vector<Polyhedron> pieces;
  if (o.pieces.empty()) return shape.is_convex() ? std::vector<Polyhedron>{shape} : decompose(shape, o.shape.node);
  double volume_m3 = 0;
  for (const auto& p : o.pieces) {
    Polyhedron piece = o.pieces_given ? brep_of(p) : Polyhedron::convex_hull(p.vertices_in_object(), false);
    if (!piece.is_convex()) fail_at(p.node, "", "a piece of a convex decomposition must be convex");
    volume_m3 += piece.volume_m3();
    pieces.push_back(std::move(piece));
  }
  if (o.pieces_given && volume_m3 < 0.99 * shape.volume_m3()) {
    fail_at(o.node, "pieces",
            "the pieces cover only " + std::to_string(volume_m3) + " m^3 of the shape's " +
                std::to_string(shape.volume_m3()) + " m^3");
  }
  return pieces;
}

Object object_of(const scenario::Object& o) {
  Object obj;
  obj.name = o.name;
  obj.X_WO = o.X_WO;
  obj.shape = brep_of(o.shape);
  obj.pieces = pieces_of(o, obj.shape);
  obj.fixed = o.fixed;
  obj.movable = o.movable;
  obj.pushable = o.pushable;
  obj.friction = o.friction;
  obj.mass_kg = o.mass_kg;
  return obj;
}

}  // namespace

const Object* Scene::find(const std::string& name) const {
  for (const auto& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

Scene build_scene(const std::vector<scenario::Object>& objects, const std::vector<NamePair>& wanted,
                  const std::vector<NamePair>& unwanted) {
  Scene scene;
  for (const auto& o : objects) scene.objects.push_back(object_of(o));
  scene.wanted = wanted;
  scene.unwanted = unwanted;
  return scene;
}

Scene load_scene(const config::Node& root, const std::string& base_dir) {
  const scenario::SceneSection s = scenario::parse_scene(root, base_dir);
  return build_scene(s.objects, s.wanted, s.unwanted);
}

Scene load_scene_file(const std::string& path) {
  const config::Document doc = config::load_file(path);
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return load_scene(doc.root()["scene"], dir);
}

}  // namespace teleprog::world
