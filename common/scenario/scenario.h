#pragma once
// A scenario file (docs/architecture.md §7) as plain description structs, for the remote workcell:
// the robot file, the operator's *model* of the objects (`scene:`, schema docs/scene_schema.md,
// the same field names as operator_station/world/scene.cpp), the remote *truth* (pose offsets of
// modelled objects, objects the model lacks, modelled objects that are absent), and the
// `workcell:` parameters (symbolic force values of App. B.5, safety limits, compliant wrist,
// sensor noise, rates). `task:` and `plan:` are kept as raw config nodes for later readers.
//
// These structs only describe; they build no B-rep (the station does that from the same file) and
// check only what the workcell needs (positive sizes, finite numbers, known keys, index ranges).
// Frames: W world, O object, S shape (a shape's own `pose` inside O). Units: SI, radians.
//
//   scenario.yaml
//     robot: ../configs/robots/puma560.yaml      # path relative to the scenario file, or an
//                                                # inline robot map (common/robot schema)
//     scene:  {objects: [...], wanted: [...], unwanted: [...]}
//     truth:
//       offsets:  [{object: block, dxyz_m: [0.01, 0, 0], drpy_rad: [0, 0, 0.05]}]
//       extra_objects: [ ...same schema as scene objects... ]
//       absent: [name, ...]
//     workcell: {forces_N: {...}, safety: {...}, wrist: {...}, sensor: {...}, gripper: {...},
//                rates_hz: {...}, motion: {...}, faults: {...}}
//     task: ...   plan: ...   station: ...       # raw
//     program: table_touch.tp                    # a written teleprogram (instead of a plan)

#include "common/config/config.h"
#include "common/robot/geometry.h"
#include "common/robot/robot_model.h"
#include "common/geometry/pose.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace teleprog::scenario {

enum class ShapeType { kBox, kConvex, kMesh };

/// One shape as the file gives it, in the object frame O. For kBox: size_m (full side lengths,
/// centred on the shape frame). For kConvex: vertices_m (the hull of the points). For kMesh:
/// vertices_m and faces (from the inline lists or read from the .obj / .stl file, scaled; STL
/// corners welded into shared vertices, one triangle per facet), convex flag.
/// X_OS is the shape's `pose` inside the object (identity when absent); vertices are NOT
/// pre-transformed by it.
struct Shape {
  ShapeType type = ShapeType::kBox;
  geometry::Vector3 size_m = geometry::Vector3::Zero();
  std::vector<geometry::Vector3> vertices_m;
  std::vector<std::vector<int>> faces;
  std::string mesh_file;  ///< resolved path of the .obj or .stl ("" when inline or not a mesh)
  double scale = 1.0;
  bool convex = false;    ///< true for box and convex; the mesh's `convex` flag otherwise
  geometry::Pose X_OS = geometry::Pose::Identity();
  /// Where the file gives it, for the errors of builders that check more (the station's B-rep).
  std::optional<config::Node> node;

  /// Vertices in the object frame O (box corners for kBox), X_OS applied.
  std::vector<geometry::Vector3> vertices_in_object() const;
};

/// One object of `scene.objects` (or `truth.extra_objects`).
struct Object {
  std::string name;
  geometry::Pose X_WO = geometry::Pose::Identity();
  Shape shape;
  std::vector<Shape> pieces;  ///< convex decomposition; empty means {shape}
  bool fixed = true;
  bool movable = false;
  bool pushable = false;
  double friction = 0.5;      ///< Coulomb coefficient
  std::optional<double> mass_kg;
  int line = 0;               ///< line in the file (for later messages)
  std::optional<config::Node> node;  ///< where the file gives it (for later messages)
  bool pieces_given = false;  ///< `pieces` came from the file (else decomposed here, or none)

  /// The convex parts the physics uses: `pieces`, or {shape} when there are none.
  std::vector<Shape> convex_parts() const;
};

/// The truth's displacement of one modelled object, in world axes about the object origin:
///   p_true = p_model + dxyz_m,  R_true = RPYtoM(drpy_rad) * R_model   (Paul RPY).
struct PoseOffset {
  std::string object;
  geometry::Vector3 dxyz_m = geometry::Vector3::Zero();
  geometry::Vector3 drpy_rad = geometry::Vector3::Zero();
  geometry::Pose apply(const geometry::Pose& X_WO_model) const;
};

struct Truth {
  std::vector<PoseOffset> offsets;
  std::vector<Object> extra_objects;
  std::vector<std::string> absent;  ///< modelled objects that do not exist at the remote site
};

/// App. B.5 symbolic forces: the magnitude [N] the workcell uses for each symbol.
struct SymbolicForces {
  double F_slide_N = 10.0;
  double F_push_N = 15.0;
  double F_contact_N = 5.0;
  double F_stick_N = 10.0;
  /// The value of a symbol name ("F_slide", ...). @throws std::out_of_range naming it.
  double value(const std::string& symbol) const;
};

/// Low-level safety limits (always active, App. B.2 "low-level safety force guards").
struct SafetyLimits {
  double max_force_N = 60.0;        ///< |f| at the sensor beyond which the motion stops
  double max_torque_Nm = 6.0;       ///< |tau| at the sensor
  double free_motion_force_N = 8.0; ///< |f| during a free-space Move: an unexpected obstacle
  double comply_force_N = 100.0;    ///< above this (or if dynamic) comply instead of holding
  double dynamic_force_rate_N_per_s = 2000.0;  ///< |df/dt| above which a force counts as dynamic
  double max_wrist_deflection_m = 0.01;        ///< wrist deflection limit (§10.1)
  double max_wrist_deflection_rad = 0.1;
};

/// The compliant wrist between flange and tool (§10.1, Xu & Paul 1989): diagonal spring-damper in
/// the flange frame at the sensor origin.
struct WristParams {
  geometry::Vector3 stiffness_N_per_m{5000.0, 5000.0, 5000.0};
  geometry::Vector3 stiffness_Nm_per_rad{50.0, 50.0, 50.0};
  geometry::Vector3 damping_Ns_per_m{40.0, 40.0, 40.0};
  geometry::Vector3 damping_Nms_per_rad{0.2, 0.2, 0.2};
  /// Sensor/spring frame S in the flange E; default: on the flange axis at the gripper's mounting
  /// face (the palm's back face, 56.25 mm out, robot/geometry.h GripperParams::palm_offset_m).
  geometry::Pose X_ES = geometry::make_pose(geometry::Matrix3::Identity(),
                                            geometry::Vector3(0, 0, robot::GripperParams{}.palm_offset_m));
};

struct SensorParams {
  double force_noise_std_N = 0.05;
  double torque_noise_std_Nm = 0.002;
  std::uint64_t seed = 1;
};

struct GripperParams {
  double max_opening_m = robot::GripperParams{}.max_opening_m;
  double squeeze_force_N = 40.0;   ///< finger motor force limit
  double grasp_force_N = 5.0;      ///< squeeze (each finger) above which a grasp is detected
  double palm_mass_kg = 0.6;
  double finger_mass_kg = 0.05;
  double finger_speed_m_per_s = 0.05;
};

struct Rates {
  double physics_hz = 1000.0;
  double servo_hz = 1000.0;      ///< joint PD + gravity loop (§10.1: >= 500 Hz)
  double cartesian_hz = 1000.0;  ///< hybrid controller
};

/// Default motion limits and guarded-motion tolerances (App. B.2 Time 0, B.5 Tolerances).
struct MotionDefaults {
  double max_speed_m_per_s = 0.1;
  double max_accel_m_per_s2 = 0.5;
  double max_rot_speed_rad_per_s = 0.5;
  double max_rot_accel_rad_per_s2 = 2.0;
  double max_guard_m = 0.02;    ///< extra travel allowed past the commanded displacement
  double max_guard_rad = 0.1;
};

/// Kinds of injected errors (FaultParams).
enum class FaultKind : std::uint8_t {
  kGuardNotMet,        ///< the motion runs to its end, then fails as a guard that never fired
  kUnexpectedContact,  ///< the motion stops part way, as on an obstacle (a safety hold)
};
/// "guard_not_met" or "unexpected_contact".
const char* fault_kind_name(FaultKind kind);

/// Injected errors (experiments on seed §4.10 Eq. 3, docs/experiments.md): every elementary motion
/// the workcell starts (Move, Slide, Pivot; not the primitives of an autonomous Insert) fails
/// with `probability`, independently, as one of `kinds` drawn uniformly. Seeded: the same seed
/// and the same motions give the same faults. With guard_not_met alone every motion still runs
/// to its end, and n, the motions per error (the failing one included), is 1 / p on average:
/// p = 1 makes every motion an error, the seed's n = 1 (move-and-wait's round trip per motion).
/// An unexpected contact stops a motion short, so its redo is a motion of its own.
struct FaultParams {
  double probability = 0.0;  ///< per motion, in [0, 1]; 0: no injection
  std::uint64_t seed = 1;
  std::vector<FaultKind> kinds{FaultKind::kGuardNotMet, FaultKind::kUnexpectedContact};
};

struct WorkcellParams {
  SymbolicForces forces;
  SafetyLimits safety;
  WristParams wrist;
  SensorParams sensor;
  GripperParams gripper;
  Rates rates;
  MotionDefaults motion;
  FaultParams faults;
};

/// The scenario's `robot:` section (docs/scene_schema.md), shared by both sites so the virtual
/// slave and the real arm start alike: a robot file path; or {file, base_pose,
/// initial_configuration, gripper_opening_m}; or an inline robot model.
struct RobotSection {
  robot::RobotModel model;  ///< model.X_WB is the base pose in W
  robot::Joints q0 = robot::Joints::Zero();
  std::string initial_configuration;  ///< the name used, or "" when given as angles
  bool initial_given = false;         ///< initial_configuration was stated in the file
  std::optional<double> gripper_opening_m;
};

/// Parses `robot:` (any of the three forms). Relative paths resolve against base_dir. Defaults:
/// base from the robot file, configuration "qz" when the model names it (else all zeros).
/// @throws config::Error "FILE:LINE:COL: robot.FIELD: reason" (unknown keys, unreadable file,
/// unknown configuration name, wrong count, non-finite value, configuration outside the joint
/// limits naming the joint, opening not in [0, max_gripper_opening_m]).
RobotSection parse_robot_section(const config::Node& robot, const std::string& base_dir,
                                 double max_gripper_opening_m);

/// The `scene:` section: the operator's model (schema docs/scene_schema.md).
struct SceneSection {
  std::vector<Object> objects;
  std::vector<std::pair<std::string, std::string>> wanted, unwanted;  ///< §5.6 collision lists
};

/// Parses a `scene:` node; a concave shape given without `pieces` gets its exact convex
/// decomposition (Object::pieces), after its mesh passed geometry::check_closed_mesh.
/// @throws config::Error at the field (unknown keys, no objects list, empty or duplicate names,
/// bad shapes or pairs, a broken mesh naming its face, edge or vertex, a failed decomposition).
SceneSection parse_scene(const config::Node& scene, const std::string& base_dir);

/// The scene's task-information rules (§4.7), shared by the file's loader and the station's
/// on-line task dialogue: "" when an object's flags are consistent, else the reason (an object
/// cannot be fixed and movable or pushable).
std::string task_flags_error(bool fixed, bool movable, bool pushable);
/// "" when [first, second] is a valid collision-list pair, else the reason (two different objects).
std::string pair_error(const std::string& first, const std::string& second);

struct Scenario {
  std::string source;    ///< the file it came from
  std::string base_dir;  ///< its folder (relative paths resolve against it)
  std::string robot_file;  ///< resolved robot file path ("" when the robot is inline)
  std::optional<config::Node> robot_inline;
  RobotSection robot;     ///< the parsed `robot:` section
  std::vector<Object> objects;  ///< the operator's model (`scene.objects`)
  std::vector<std::pair<std::string, std::string>> wanted, unwanted;
  Truth truth;
  WorkcellParams workcell;
  std::optional<config::Node> task;  ///< raw, for the interpreter / supervisor
  std::optional<config::Node> plan;  ///< raw, for scripted runs
  /// The written teleprogram a run of the scenario sends when it has no plan (`program:`, a
  /// path relative to the scenario's folder, resolved); never together with a plan.
  std::optional<std::string> program;
  std::optional<config::Node> station;  ///< raw, the station loop's parameters (master/loop_config.h)

  const Object* find(const std::string& name) const;
  /// The objects as they really are at the remote site: model poses with truth offsets applied,
  /// absent ones removed, extra objects appended.
  std::vector<Object> true_objects() const;
};

/// Loads a scenario file. @throws config::Error "FILE:LINE:COL: FIELD: MESSAGE" for any missing,
/// unknown or invalid field (unknown shape type, non-positive size, NaN, duplicate names, an
/// offset or `absent` naming no modelled object, a mesh file that is not .obj/.stl or cannot be
/// read: "...shape.file: part.stl:12: expected 'endloop', found 'vertex'", ...).
Scenario load_scenario(const std::string& path);
/// The same from parsed YAML; `base_dir` resolves relative paths.
Scenario scenario_from_node(const config::Node& root, const std::string& base_dir);

/// Individual sections (exposed for tests and for other loaders).
Object parse_object(const config::Node& node, const std::string& base_dir);
Shape parse_shape(const config::Node& node, const std::string& base_dir);
geometry::Pose parse_pose(const config::Node& node);  ///< {xyz_m, rpy_rad}, both optional
Truth parse_truth(const config::Node& node, const std::string& base_dir);
WorkcellParams parse_workcell(const config::Node& node);
/// `workcell.faults`: {probability: p in [0, 1], seed, kinds: [guard_not_met, unexpected_contact]}.
/// @throws config::Error at the field (p out of range, an unknown or repeated kind, no kind).
FaultParams parse_faults(const config::Node& node);
/// A list of fault kind names. @throws config::Error at the entry (unknown, repeated) or the list (empty).
std::vector<FaultKind> parse_fault_kinds(const config::Node& list);

}  // namespace teleprog::scenario
