#include "common/scenario/scenario.h"

#include "common/robot/kinematics.h"
#include "common/robot/limits.h"

#include "common/geometry/convex_decomposition.h"
#include "common/geometry/mesh_check.h"
#include "common/geometry/mesh_file.h"
#include "common/geometry/rpy.h"

#include <algorithm>
#include <fstream>
#include <set>
#include <stdexcept>

namespace teleprog::scenario {
namespace {

using geometry::Vector3;

std::vector<std::vector<int>> parse_faces(const config::Node& faces, std::size_t vertex_count) {
  if (!faces.is_sequence()) faces.fail("expected a list of vertex index lists");
  std::vector<std::vector<int>> loops;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const config::Node f = faces.at(i);
    if (!f.is_sequence() || f.size() < 3) f.fail("expected a list of at least 3 vertex indices");
    std::vector<int> loop;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int index = f.at(k).as<int>();
      if (index < 0 || static_cast<std::size_t>(index) >= vertex_count) {
        f.at(k).fail("vertex index " + std::to_string(index) + " out of range [0, " +
                     std::to_string(vertex_count) + ")");
      }
      loop.push_back(index);
    }
    loops.push_back(loop);
  }
  return loops;
}

// The mesh file (OBJ or STL, common/geometry/mesh_file.h: the same reader as the station's) into
// the shape's vertices and faces. Errors are located at the `file` node.
void read_mesh(const config::Node& at, const std::string& path, double scale, Shape& shape) {
  geometry::MeshData mesh;
  try {
    mesh = geometry::read_mesh_file(path, scale);
  } catch (const geometry::MeshFileError& e) {
    at.fail(e.what());
  }
  shape.vertices_m = std::move(mesh.vertices_m);
  shape.faces = std::move(mesh.faces);
  if (shape.vertices_m.size() < 4) at.fail("mesh file '" + path + "' has fewer than 4 vertices");
}

}  // namespace

std::string task_flags_error(bool fixed, bool movable, bool pushable) {
  return fixed && (movable || pushable) ? "an object cannot be fixed and movable or pushable" : "";
}

std::string pair_error(const std::string& first, const std::string& second) {
  return first == second ? "a pair needs two different objects" : "";
}

namespace {

std::vector<std::pair<std::string, std::string>> parse_pairs(const config::Node& root,
                                                             const std::string& key) {
  std::vector<std::pair<std::string, std::string>> pairs;
  if (!root.has(key)) return pairs;
  const config::Node list = root[key];
  if (!list.is_sequence()) list.fail("expected a list of [object, object] pairs");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const config::Node p = list.at(i);
    if (!p.is_sequence() || p.size() != 2) p.fail("expected a pair [object, object]");
    std::pair<std::string, std::string> pair{p.at(0).as<std::string>(), p.at(1).as<std::string>()};
    if (const std::string why = pair_error(pair.first, pair.second); !why.empty()) p.fail(why);
    pairs.push_back(pair);
  }
  return pairs;
}

double positive(const config::Node& node, const std::string& key, double fallback) {
  if (!node.has(key)) return fallback;
  const double value = node.required<double>(key);
  if (value <= 0) node[key].fail("must be positive, found " + std::to_string(value));
  return value;
}

double non_negative(const config::Node& node, const std::string& key, double fallback) {
  if (!node.has(key)) return fallback;
  const double value = node.required<double>(key);
  if (value < 0) node[key].fail("must be >= 0, found " + std::to_string(value));
  return value;
}

Vector3 positive3(const config::Node& node, const std::string& key, const Vector3& fallback) {
  if (!node.has(key)) return fallback;
  const Vector3 value = node.required<Vector3>(key);
  if (value.minCoeff() <= 0) node[key].fail("every component must be positive");
  return value;
}

Vector3 non_negative3(const config::Node& node, const std::string& key, const Vector3& fallback) {
  if (!node.has(key)) return fallback;
  const Vector3 value = node.required<Vector3>(key);
  if (value.minCoeff() < 0) node[key].fail("every component must be >= 0");
  return value;
}

}  // namespace

std::vector<Vector3> Shape::vertices_in_object() const {
  std::vector<Vector3> local;
  if (type == ShapeType::kBox) {
    const Vector3 h = 0.5 * size_m;
    for (int i = 0; i < 8; ++i) {
      local.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    }
  } else {
    local = vertices_m;
  }
  for (auto& v : local) v = X_OS * v;
  return local;
}

std::vector<Shape> Object::convex_parts() const {
  return pieces.empty() ? std::vector<Shape>{shape} : pieces;
}

geometry::Pose PoseOffset::apply(const geometry::Pose& X_WO_model) const {
  geometry::Pose X = X_WO_model;
  X.linear() = geometry::rpy_to_matrix(drpy_rad) * X_WO_model.linear();
  X.translation() = X_WO_model.translation() + dxyz_m;
  return X;
}

double SymbolicForces::value(const std::string& symbol) const {
  if (symbol == "F_slide") return F_slide_N;
  if (symbol == "F_push") return F_push_N;
  if (symbol == "F_contact") return F_contact_N;
  if (symbol == "F_stick") return F_stick_N;
  throw std::out_of_range("unknown symbolic force '" + symbol +
                          "' (expected F_slide, F_push, F_contact or F_stick)");
}

geometry::Pose parse_pose(const config::Node& node) {
  node.check_keys({"xyz_m", "rpy_rad"});
  const Vector3 xyz = node.optional<Vector3>("xyz_m", Vector3::Zero());
  const Vector3 rpy = node.optional<Vector3>("rpy_rad", Vector3::Zero());
  return geometry::make_pose_rpy(xyz, rpy);
}

Shape parse_shape(const config::Node& node, const std::string& base_dir) {
  const std::string type = node.required<std::string>("type");
  Shape shape;
  if (type == "box") {
    node.check_keys({"type", "size_m", "pose"});
    shape.type = ShapeType::kBox;
    shape.size_m = node.required<Vector3>("size_m");
    if (shape.size_m.minCoeff() <= 0) node["size_m"].fail("box sides must be positive");
    shape.convex = true;
  } else if (type == "convex") {
    node.check_keys({"type", "vertices_m", "pose"});
    shape.type = ShapeType::kConvex;
    shape.vertices_m = node["vertices_m"].as<std::vector<Vector3>>();
    if (shape.vertices_m.size() < 4) node["vertices_m"].fail("a convex shape needs at least 4 vertices");
    shape.convex = true;
  } else if (type == "mesh") {
    node.check_keys({"type", "file", "scale", "vertices_m", "faces", "convex", "pose"});
    shape.type = ShapeType::kMesh;
    shape.convex = node.optional<bool>("convex", false);
    if (node.has("file") == node.has("vertices_m")) {
      node.fail("a mesh needs either 'file' (OBJ or STL) or 'vertices_m' with 'faces'");
    }
    if (node.has("file")) {
      const std::string file = node.required<std::string>("file");
      shape.scale = node.optional<double>("scale", 1.0);
      if (shape.scale <= 0) node["scale"].fail("scale must be positive");
      if (!geometry::mesh_format_from_path(file)) {
        node["file"].fail("unsupported mesh format '" + geometry::mesh_file_extension(file) +
                          "' (expected Wavefront .obj or STL .stl)");
      }
      shape.mesh_file = config::resolve_path(base_dir, file);
      read_mesh(node["file"], shape.mesh_file, shape.scale, shape);
    } else {
      shape.vertices_m = node["vertices_m"].as<std::vector<Vector3>>();
      if (shape.vertices_m.size() < 4) node["vertices_m"].fail("a mesh needs at least 4 vertices");
      shape.faces = parse_faces(node["faces"], shape.vertices_m.size());
    }
  } else {
    node["type"].fail("unknown shape type '" + type + "' (expected box, convex or mesh)");
  }
  if (node.has("pose")) shape.X_OS = parse_pose(node["pose"]);
  shape.node = node;
  return shape;
}

// The exact convex decomposition of a mesh given without `pieces:` (a convex mesh not declared
// convex gives its single piece).
std::vector<Shape> decompose(const Shape& shape, const config::Node& node) {
  // A broken mesh is named precisely (the face, edge or vertex) before a decomposition trips over it.
  try {
    geometry::check_closed_mesh(shape.vertices_m, shape.faces);
  } catch (const geometry::MeshError& e) {
    if (shape.mesh_file.empty()) node.fail(e.what());
    node["file"].fail(geometry::mesh_file_error(shape.mesh_file, e.what()));
  }
  std::vector<Shape> pieces;
  try {
    for (auto& piece : geometry::convex_decomposition(shape.vertices_m, shape.faces)) {
      Shape s;
      s.type = ShapeType::kConvex;
      s.vertices_m = std::move(piece.vertices);
      s.convex = true;
      s.X_OS = shape.X_OS;
      pieces.push_back(std::move(s));
    }
  } catch (const geometry::ConvexDecompositionError& e) {
    node.fail(geometry::decomposition_failure(e.what()));
  }
  return pieces;
}

Object parse_object(const config::Node& o, const std::string& base_dir) {
  o.check_keys({"name", "shape", "pieces", "pose", "fixed", "movable", "pushable", "friction",
                "mass_kg"});
  Object obj;
  obj.line = o.line();
  obj.node = o;
  obj.name = o.required<std::string>("name");
  if (obj.name.empty()) o["name"].fail("empty object name");
  obj.X_WO = o.has("pose") ? parse_pose(o["pose"]) : geometry::Pose::Identity();
  obj.shape = parse_shape(o["shape"], base_dir);
  if (o.has("pieces")) {
    const config::Node pieces = o["pieces"];
    if (!pieces.is_sequence() || pieces.size() == 0) {
      pieces.fail("expected a non-empty list of convex pieces");
    }
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      Shape piece = parse_shape(pieces.at(k), base_dir);
      if (!piece.convex) pieces.at(k).fail("a piece of a convex decomposition must be convex");
      obj.pieces.push_back(std::move(piece));
    }
    obj.pieces_given = true;
  } else if (!obj.shape.convex) {
    obj.pieces = decompose(obj.shape, o["shape"]);
  }
  obj.fixed = o.optional<bool>("fixed", true);
  obj.movable = o.optional<bool>("movable", false);
  obj.pushable = o.optional<bool>("pushable", false);
  if (!o.has("fixed") && (obj.movable || obj.pushable)) obj.fixed = false;
  if (const std::string why = task_flags_error(obj.fixed, obj.movable, obj.pushable); !why.empty()) {
    o["fixed"].fail(why);
  }
  obj.friction = o.optional<double>("friction", 0.5);
  if (obj.friction < 0) o["friction"].fail("friction must be >= 0");
  if (o.has("mass_kg")) {
    obj.mass_kg = o.required<double>("mass_kg");
    if (*obj.mass_kg <= 0) o["mass_kg"].fail("mass must be positive");
  }
  return obj;
}

Truth parse_truth(const config::Node& node, const std::string& base_dir) {
  node.check_keys({"offsets", "extra_objects", "absent"});
  Truth truth;
  if (node.has("offsets")) {
    const config::Node list = node["offsets"];
    if (!list.is_sequence()) list.fail("expected a list of {object, dxyz_m, drpy_rad}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const config::Node e = list.at(i);
      e.check_keys({"object", "dxyz_m", "drpy_rad"});
      PoseOffset off;
      off.object = e.required<std::string>("object");
      off.dxyz_m = e.optional<Vector3>("dxyz_m", Vector3::Zero());
      off.drpy_rad = e.optional<Vector3>("drpy_rad", Vector3::Zero());
      truth.offsets.push_back(off);
    }
  }
  if (node.has("extra_objects")) {
    const config::Node list = node["extra_objects"];
    if (!list.is_sequence()) list.fail("expected a list of objects");
    for (std::size_t i = 0; i < list.size(); ++i) {
      truth.extra_objects.push_back(parse_object(list.at(i), base_dir));
    }
  }
  if (node.has("absent")) {
    const config::Node list = node["absent"];
    if (!list.is_sequence()) list.fail("expected a list of object names");
    for (std::size_t i = 0; i < list.size(); ++i) truth.absent.push_back(list.at(i).as<std::string>());
  }
  return truth;
}

const char* fault_kind_name(FaultKind kind) {
  return kind == FaultKind::kGuardNotMet ? "guard_not_met" : "unexpected_contact";
}

std::vector<FaultKind> parse_fault_kinds(const config::Node& list) {
  if (!list.is_sequence() || list.size() == 0) list.fail("expected a non-empty list of guard_not_met, unexpected_contact");
  std::vector<FaultKind> kinds;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string name = list.at(i).as<std::string>();
    FaultKind kind = FaultKind::kGuardNotMet;
    if (name == "unexpected_contact") {
      kind = FaultKind::kUnexpectedContact;
    } else if (name != "guard_not_met") {
      list.at(i).fail("unknown fault kind '" + name + "' (expected guard_not_met or unexpected_contact)");
    }
    if (std::find(kinds.begin(), kinds.end(), kind) != kinds.end()) list.at(i).fail("'" + name + "' is listed twice");
    kinds.push_back(kind);
  }
  return kinds;
}

FaultParams parse_faults(const config::Node& node) {
  node.check_keys({"probability", "seed", "kinds"});
  FaultParams f;
  f.probability = config::optional_probability(node, "probability", f.probability);
  f.seed = node.optional<std::uint64_t>("seed", f.seed);
  if (node.has("kinds")) f.kinds = parse_fault_kinds(node["kinds"]);
  return f;
}

WorkcellParams parse_workcell(const config::Node& node) {
  node.check_keys({"forces_N", "safety", "wrist", "sensor", "gripper", "rates_hz", "motion", "faults"});
  WorkcellParams p;
  if (node.has("forces_N")) {
    const config::Node f = node["forces_N"];
    f.check_keys({"F_slide", "F_push", "F_contact", "F_stick"});
    p.forces.F_slide_N = positive(f, "F_slide", p.forces.F_slide_N);
    p.forces.F_push_N = positive(f, "F_push", p.forces.F_push_N);
    p.forces.F_contact_N = positive(f, "F_contact", p.forces.F_contact_N);
    p.forces.F_stick_N = positive(f, "F_stick", p.forces.F_stick_N);
  }
  if (node.has("safety")) {
    const config::Node s = node["safety"];
    s.check_keys({"max_force_N", "max_torque_Nm", "free_motion_force_N", "comply_force_N",
                  "dynamic_force_rate_N_per_s", "max_wrist_deflection_m",
                  "max_wrist_deflection_rad"});
    auto& l = p.safety;
    l.max_force_N = positive(s, "max_force_N", l.max_force_N);
    l.max_torque_Nm = positive(s, "max_torque_Nm", l.max_torque_Nm);
    l.free_motion_force_N = positive(s, "free_motion_force_N", l.free_motion_force_N);
    l.comply_force_N = positive(s, "comply_force_N", l.comply_force_N);
    l.dynamic_force_rate_N_per_s = positive(s, "dynamic_force_rate_N_per_s", l.dynamic_force_rate_N_per_s);
    l.max_wrist_deflection_m = positive(s, "max_wrist_deflection_m", l.max_wrist_deflection_m);
    l.max_wrist_deflection_rad = positive(s, "max_wrist_deflection_rad", l.max_wrist_deflection_rad);
    if (l.free_motion_force_N > l.max_force_N) {
      s["free_motion_force_N"].fail("must not exceed max_force_N (" + std::to_string(l.max_force_N) + ")");
    }
  }
  if (node.has("wrist")) {
    const config::Node w = node["wrist"];
    w.check_keys({"stiffness_N_per_m", "stiffness_Nm_per_rad", "damping_Ns_per_m",
                  "damping_Nms_per_rad", "sensor_pose"});
    auto& x = p.wrist;
    x.stiffness_N_per_m = positive3(w, "stiffness_N_per_m", x.stiffness_N_per_m);
    x.stiffness_Nm_per_rad = positive3(w, "stiffness_Nm_per_rad", x.stiffness_Nm_per_rad);
    x.damping_Ns_per_m = non_negative3(w, "damping_Ns_per_m", x.damping_Ns_per_m);
    x.damping_Nms_per_rad = non_negative3(w, "damping_Nms_per_rad", x.damping_Nms_per_rad);
    if (w.has("sensor_pose")) x.X_ES = parse_pose(w["sensor_pose"]);
  }
  if (node.has("sensor")) {
    const config::Node s = node["sensor"];
    s.check_keys({"force_noise_std_N", "torque_noise_std_Nm", "seed"});
    p.sensor.force_noise_std_N = non_negative(s, "force_noise_std_N", p.sensor.force_noise_std_N);
    p.sensor.torque_noise_std_Nm = non_negative(s, "torque_noise_std_Nm", p.sensor.torque_noise_std_Nm);
    p.sensor.seed = s.optional<std::uint64_t>("seed", p.sensor.seed);
  }
  if (node.has("gripper")) {
    const config::Node g = node["gripper"];
    g.check_keys({"max_opening_m", "squeeze_force_N", "grasp_force_N", "palm_mass_kg",
                  "finger_mass_kg", "finger_speed_m_per_s"});
    auto& x = p.gripper;
    x.max_opening_m = positive(g, "max_opening_m", x.max_opening_m);
    x.squeeze_force_N = positive(g, "squeeze_force_N", x.squeeze_force_N);
    x.grasp_force_N = positive(g, "grasp_force_N", x.grasp_force_N);
    x.palm_mass_kg = positive(g, "palm_mass_kg", x.palm_mass_kg);
    x.finger_mass_kg = positive(g, "finger_mass_kg", x.finger_mass_kg);
    x.finger_speed_m_per_s = positive(g, "finger_speed_m_per_s", x.finger_speed_m_per_s);
    if (x.grasp_force_N > x.squeeze_force_N) {
      g["grasp_force_N"].fail("must not exceed squeeze_force_N (" + std::to_string(x.squeeze_force_N) + ")");
    }
  }
  if (node.has("rates_hz")) {
    const config::Node r = node["rates_hz"];
    r.check_keys({"physics", "servo", "cartesian"});
    p.rates.physics_hz = positive(r, "physics", p.rates.physics_hz);
    p.rates.servo_hz = positive(r, "servo", p.rates.servo_hz);
    p.rates.cartesian_hz = positive(r, "cartesian", p.rates.cartesian_hz);
    if (p.rates.servo_hz < 500) {
      r["servo"].fail("the joint servo must run at >= 500 Hz (seed §10.1), found " +
                      std::to_string(p.rates.servo_hz));
    }
    if (p.rates.servo_hz > p.rates.physics_hz) {
      r["servo"].fail("must not exceed the physics rate (" + std::to_string(p.rates.physics_hz) + " Hz)");
    }
    if (p.rates.cartesian_hz > p.rates.servo_hz) {
      r["cartesian"].fail("must not exceed the servo rate (" + std::to_string(p.rates.servo_hz) + " Hz)");
    }
  }
  if (node.has("motion")) {
    const config::Node m = node["motion"];
    m.check_keys({"max_speed_m_per_s", "max_accel_m_per_s2", "max_rot_speed_rad_per_s",
                  "max_rot_accel_rad_per_s2", "max_guard_m", "max_guard_rad"});
    auto& x = p.motion;
    x.max_speed_m_per_s = positive(m, "max_speed_m_per_s", x.max_speed_m_per_s);
    x.max_accel_m_per_s2 = positive(m, "max_accel_m_per_s2", x.max_accel_m_per_s2);
    x.max_rot_speed_rad_per_s = positive(m, "max_rot_speed_rad_per_s", x.max_rot_speed_rad_per_s);
    x.max_rot_accel_rad_per_s2 = positive(m, "max_rot_accel_rad_per_s2", x.max_rot_accel_rad_per_s2);
    x.max_guard_m = positive(m, "max_guard_m", x.max_guard_m);
    x.max_guard_rad = positive(m, "max_guard_rad", x.max_guard_rad);
  }
  if (node.has("faults")) p.faults = parse_faults(node["faults"]);
  return p;
}

const Object* Scenario::find(const std::string& name) const {
  for (const auto& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

std::vector<Object> Scenario::true_objects() const {
  std::vector<Object> result;
  for (const auto& o : objects) {
    bool absent = false;
    for (const auto& a : truth.absent) absent = absent || a == o.name;
    if (absent) continue;
    Object t = o;
    for (const auto& off : truth.offsets) {
      if (off.object == o.name) t.X_WO = off.apply(t.X_WO);
    }
    result.push_back(std::move(t));
  }
  for (const auto& e : truth.extra_objects) result.push_back(e);
  return result;
}

namespace {
robot::RobotModel load_robot_file(const config::Node& at, const std::string& base_dir) {
  const std::string file = config::resolve_path(base_dir, at.as<std::string>());
  std::ifstream probe(file);
  if (!probe) at.fail("cannot read robot file '" + file + "'");
  return robot::load_robot_model(file);
}
}  // namespace

RobotSection parse_robot_section(const config::Node& robot, const std::string& base_dir,
                                 double max_gripper_opening_m) {
  RobotSection s;
  config::Node placement = robot;
  bool has_placement = false;
  if (!robot.is_map()) {
    s.model = load_robot_file(robot, base_dir);  // form 1
  } else if (robot.has("file")) {                // form 2
    robot.check_keys({"file", "base_pose", "initial_configuration", "gripper_opening_m"});
    s.model = load_robot_file(robot["file"], base_dir);
    has_placement = true;
    if (robot.has("base_pose")) s.model.X_WB = parse_pose(robot["base_pose"]);
  } else {  // form 3
    s.model = robot::robot_model_from_node(robot);
  }
  const std::string structure = robot::check_ik_structure(s.model);
  if (!structure.empty()) robot.fail("the virtual slave needs a PUMA-structured arm: " + structure);

  s.initial_configuration = s.model.has_configuration("qz") ? "qz" : "";
  s.q0 = s.model.has_configuration("qz") ? s.model.configuration("qz") : robot::Joints::Zero();
  if (has_placement && placement.has("initial_configuration")) {
    const config::Node c = placement["initial_configuration"];
    if (c.is_sequence()) {
      const std::vector<double> v = c.as<std::vector<double>>();
      if (v.size() != robot::kJointCount) {
        c.fail("expected 6 joint angles [rad] or a configuration name, found " +
               std::to_string(v.size()) + " values");
      }
      for (int i = 0; i < robot::kJointCount; ++i) s.q0(i) = v[static_cast<std::size_t>(i)];
      s.initial_configuration.clear();
    } else {
      const std::string name = c.as<std::string>();
      if (!s.model.has_configuration(name)) {
        std::string known;
        for (const auto& n : s.model.named_configurations) known += (known.empty() ? "" : ", ") + n.name;
        c.fail("unknown configuration '" + name + "' (the robot names: " + known + ")");
      }
      s.q0 = s.model.configuration(name);
      s.initial_configuration = name;
    }
    s.initial_given = true;
    if (const auto v = robot::check_joint_limits(s.model, s.q0, 1e-12)) {
      c.fail("initial configuration outside the joint limits: " + v->message);
    }
  } else if (const auto v = robot::check_joint_limits(s.model, s.q0, 1e-12)) {
    robot.fail("the default configuration is outside the joint limits: " + v->message);
  }
  if (has_placement && placement.has("gripper_opening_m")) {
    const config::Node g = placement["gripper_opening_m"];
    const double w = g.as<double>();
    if (!(w >= 0 && w <= max_gripper_opening_m)) {
      g.fail("gripper opening " + std::to_string(w) + " m outside [0, " +
             std::to_string(max_gripper_opening_m) + "] m");
    }
    s.gripper_opening_m = w;
  }
  return s;
}

SceneSection parse_scene(const config::Node& scene, const std::string& base_dir) {
  scene.check_keys({"objects", "wanted", "unwanted"});
  SceneSection out;
  const config::Node objects = scene["objects"];
  if (!objects.is_sequence()) objects.fail("expected a list of objects");
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    Object obj = parse_object(objects.at(i), base_dir);
    if (!names.insert(obj.name).second) objects.at(i)["name"].fail("duplicate object name '" + obj.name + "'");
    out.objects.push_back(std::move(obj));
  }
  out.wanted = parse_pairs(scene, "wanted");
  out.unwanted = parse_pairs(scene, "unwanted");
  return out;
}

Scenario scenario_from_node(const config::Node& root, const std::string& base_dir) {
  root.check_keys({"name", "description", "robot", "scene", "truth", "workcell", "task", "plan",
                   "program", "station", "success"});
  Scenario s;
  s.source = root.file();
  s.base_dir = base_dir;
  const config::Node robot = root["robot"];
  if (robot.is_map() && !robot.has("file")) {
    s.robot_inline = robot;
  } else {
    s.robot_file = config::resolve_path(base_dir, (robot.is_map() ? robot["file"] : robot).as<std::string>());
  }
  SceneSection scene = parse_scene(root["scene"], base_dir);
  s.objects = std::move(scene.objects);
  s.wanted = std::move(scene.wanted);
  s.unwanted = std::move(scene.unwanted);
  std::set<std::string> names;
  for (const auto& o : s.objects) names.insert(o.name);
  if (root.has("truth")) {
    const config::Node t = root["truth"];
    s.truth = parse_truth(t, base_dir);
    for (std::size_t i = 0; i < s.truth.offsets.size(); ++i) {
      if (!names.count(s.truth.offsets[i].object)) {
        t["offsets"].at(i)["object"].fail("no modelled object named '" + s.truth.offsets[i].object + "'");
      }
    }
    for (std::size_t i = 0; i < s.truth.absent.size(); ++i) {
      if (!names.count(s.truth.absent[i])) {
        t["absent"].at(i).fail("no modelled object named '" + s.truth.absent[i] + "'");
      }
    }
    std::set<std::string> all = names;
    for (std::size_t i = 0; i < s.truth.extra_objects.size(); ++i) {
      if (!all.insert(s.truth.extra_objects[i].name).second) {
        t["extra_objects"].at(i)["name"].fail("duplicate object name '" + s.truth.extra_objects[i].name + "'");
      }
    }
  }
  if (root.has("workcell")) s.workcell = parse_workcell(root["workcell"]);
  s.robot = parse_robot_section(robot, base_dir, s.workcell.gripper.max_opening_m);
  if (root.has("task")) s.task = root["task"];
  if (root.has("plan")) s.plan = root["plan"];
  if (root.has("program")) {
    const config::Node p = root["program"];
    if (s.plan) p.fail("a scenario has a plan: (a live operator) or names a program:, not both");
    const std::string file = p.as<std::string>();
    if (file.empty()) p.fail("empty program path");
    s.program = config::resolve_path(base_dir, file);
  }
  if (root.has("station")) s.station = root["station"];
  return s;
}

Scenario load_scenario(const std::string& path) {
  const config::Document doc = config::load_file(path);
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return scenario_from_node(doc.root(), dir);
}

}  // namespace teleprog::scenario
