#include "operator_station/world/scene.h"

#include "common/geometry/convex_decomposition.h"

#include "common/geometry/mesh_file.h"
#include "common/geometry/pose.h"

#include <set>

namespace teleprog::world {
namespace {

struct ShapeSpec {
  Polyhedron shape;
  bool declared_convex = false;  // type convex/box, or mesh with convex: true
};

ShapeSpec parse_shape(const config::Node& node, const std::string& base_dir) {
  const std::string type = node.required<std::string>("type");
  ShapeSpec spec;
  try {
    if (type == "box") {
      node.check_keys({"type", "size_m", "pose"});
      const Vector3 size = node.required<Vector3>("size_m");
      if (size.minCoeff() <= 0) node["size_m"].fail("box sides must be positive");
      spec.shape = Polyhedron::box(size);
      spec.declared_convex = true;
    } else if (type == "convex") {
      node.check_keys({"type", "vertices_m", "pose"});
      spec.shape = Polyhedron::convex_hull(node["vertices_m"].as<std::vector<Vector3>>(), true);
      spec.declared_convex = true;
    } else if (type == "mesh") {
      node.check_keys({"type", "file", "scale", "vertices_m", "faces", "convex", "pose"});
      spec.declared_convex = node.optional<bool>("convex", false);
      if (node.has("file") == node.has("vertices_m")) {
        node.fail("a mesh needs either 'file' (OBJ or STL) or 'vertices_m' with 'faces'");
      }
      if (node.has("file")) {
        const std::string file = node.required<std::string>("file");
        const double scale = node.optional<double>("scale", 1.0);
        if (scale <= 0) node["scale"].fail("scale must be positive");
        if (!geometry::mesh_format_from_path(file)) {
          node["file"].fail("unsupported mesh format '" + geometry::mesh_file_extension(file) +
                            "' (expected Wavefront .obj or STL .stl)");
        }
        try {
          spec.shape = Polyhedron::load_mesh_file(config::resolve_path(base_dir, file), scale);
        } catch (const PolyhedronError& e) {
          node["file"].fail(e.what());
        }
      } else {
        const auto vertices = node["vertices_m"].as<std::vector<Vector3>>();
        const config::Node faces = node["faces"];
        if (!faces.is_sequence()) faces.fail("expected a list of vertex index lists");
        std::vector<std::vector<int>> loops;
        for (std::size_t i = 0; i < faces.size(); ++i) {
          const config::Node f = faces.at(i);
          if (!f.is_sequence()) f.fail("expected a list of vertex indices");
          std::vector<int> loop;
          for (std::size_t k = 0; k < f.size(); ++k) loop.push_back(f.at(k).as<int>());
          loops.push_back(loop);
        }
        spec.shape = Polyhedron::from_mesh(vertices, loops);
      }
      if (spec.declared_convex && !spec.shape.is_convex()) {
        int concave = -1;
        for (std::size_t e = 0; e < spec.shape.edges().size() && concave < 0; ++e) {
          if (spec.shape.edges()[e].convexity == Convexity::concave) concave = static_cast<int>(e);
        }
        node["convex"].fail(
            "the mesh is declared convex but is not" +
            (concave >= 0 ? " (edge " + std::to_string(spec.shape.edges()[concave].v0) + "-" +
                                std::to_string(spec.shape.edges()[concave].v1) + " is concave)"
                          : std::string(" (a vertex lies outside a face plane)")));
      }
    } else {
      node["type"].fail("unknown shape type '" + type + "' (expected box, convex or mesh)");
    }
  } catch (const PolyhedronError& e) {
    node.fail(e.what());
  }
  if (node.has("pose")) spec.shape = spec.shape.transformed(parse_pose(node["pose"]));
  return spec;
}

// The exact convex decomposition of a non-convex shape given without `pieces:`.
std::vector<Polyhedron> decompose(const Polyhedron& shape, const config::Node& node) {
  std::vector<std::vector<int>> loops;
  for (const auto& f : shape.faces()) loops.push_back(f.loop);
  std::vector<Polyhedron> pieces;
  try {
    for (const auto& piece : geometry::convex_decomposition(shape.vertices(), loops)) {
      pieces.push_back(Polyhedron::convex_hull(piece.vertices, false));
    }
  } catch (const std::exception& e) {  // ConvexDecompositionError, PolyhedronError
    node.fail(geometry::decomposition_failure(e.what()));
  }
  return pieces;
}

std::vector<NamePair> parse_pairs(const config::Node& root, const std::string& key) {
  std::vector<NamePair> pairs;
  if (!root.has(key)) return pairs;
  const config::Node list = root[key];
  if (!list.is_sequence()) list.fail("expected a list of [object, object] pairs");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const config::Node p = list.at(i);
    if (!p.is_sequence() || p.size() != 2) p.fail("expected a pair [object, object]");
    NamePair pair{p.at(0).as<std::string>(), p.at(1).as<std::string>()};
    if (pair.first == pair.second) p.fail("a pair needs two different objects");
    pairs.push_back(pair);
  }
  return pairs;
}

}  // namespace

const Object* Scene::find(const std::string& name) const {
  for (const auto& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

Pose parse_pose(const config::Node& node) {
  node.check_keys({"xyz_m", "rpy_rad"});
  const Vector3 xyz = node.optional<Vector3>("xyz_m", Vector3::Zero());
  const Vector3 rpy = node.optional<Vector3>("rpy_rad", Vector3::Zero());
  return geometry::make_pose_rpy(xyz, rpy);
}

Scene load_scene(const config::Node& root, const std::string& base_dir) {
  root.check_keys({"objects", "wanted", "unwanted"});
  Scene scene;
  const config::Node objects = root["objects"];
  if (!objects.is_sequence()) objects.fail("expected a list of objects");
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const config::Node o = objects.at(i);
    o.check_keys({"name", "shape", "pieces", "pose", "fixed", "movable", "pushable", "friction",
                  "mass_kg"});
    Object obj;
    obj.name = o.required<std::string>("name");
    if (obj.name.empty()) o["name"].fail("empty object name");
    if (!names.insert(obj.name).second) o["name"].fail("duplicate object name '" + obj.name + "'");
    obj.X_WO = o.has("pose") ? parse_pose(o["pose"]) : Pose::Identity();
    const ShapeSpec spec = parse_shape(o["shape"], base_dir);
    obj.shape = spec.shape;
    if (o.has("pieces")) {
      const config::Node pieces = o["pieces"];
      if (!pieces.is_sequence() || pieces.size() == 0) pieces.fail("expected a non-empty list of convex pieces");
      double volume = 0;
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const ShapeSpec piece = parse_shape(pieces.at(k), base_dir);
        if (!piece.shape.is_convex()) {
          pieces.at(k).fail("a piece of a convex decomposition must be convex");
        }
        volume += piece.shape.volume_m3();
        obj.pieces.push_back(piece.shape);
      }
      if (volume < 0.99 * obj.shape.volume_m3()) {
        pieces.fail("the pieces cover only " + std::to_string(volume) + " m^3 of the shape's " +
                    std::to_string(obj.shape.volume_m3()) + " m^3");
      }
    } else if (!obj.shape.is_convex()) {
      obj.pieces = decompose(obj.shape, o["shape"]);
    } else {
      obj.pieces.push_back(obj.shape);
    }
    obj.fixed = o.optional<bool>("fixed", true);
    obj.movable = o.optional<bool>("movable", false);
    obj.pushable = o.optional<bool>("pushable", false);
    if (!o.has("fixed") && (obj.movable || obj.pushable)) obj.fixed = false;
    if (obj.fixed && (obj.movable || obj.pushable)) {
      o["fixed"].fail("an object cannot be fixed and movable or pushable");
    }
    obj.friction = o.optional<double>("friction", 0.5);
    if (obj.friction < 0) o["friction"].fail("friction must be >= 0");
    if (o.has("mass_kg")) {
      obj.mass_kg = o.required<double>("mass_kg");
      if (*obj.mass_kg <= 0) o["mass_kg"].fail("mass must be positive");
    }
    scene.objects.push_back(std::move(obj));
  }
  scene.wanted = parse_pairs(root, "wanted");
  scene.unwanted = parse_pairs(root, "unwanted");
  return scene;
}

Scene load_scene_file(const std::string& path) {
  const config::Document doc = config::load_file(path);
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return load_scene(doc.root()["scene"], dir);
}

}  // namespace teleprog::world
