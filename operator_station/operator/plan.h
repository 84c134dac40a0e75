#pragma once
// The `plan:` part of a scenario file (schema: docs/plan_schema.md): the scripted operator's
// parameters (speeds, input rate, seeded hand tremor) and its list of steps (move_to, approach,
// mode, slide, pivot, push, grasp, release, insert) with their until-conditions.
//
// Frames: every direction, axis and pose in a plan is in the world frame W; target poses are of
// the wrist E (X_WE) or of the held object (X_WO). Units: SI, radians (Paul RPY).

#include "common/config/config.h"
#include "common/geometry/pose.h"
#include "operator_station/filter/filter.h"
#include "operator_station/master/operator_io.h"
#include "operator_station/world/contact.h"
#include "operator_station/world/scene.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::scripted {

using geometry::Pose;
using geometry::Vector3;

/// Where a plan element came from, for error messages ("FILE:LINE:COL: FIELD").
struct Location {
  std::string file;
  int line = 0, column = 0;
  std::string field;  ///< dotted path, e.g. "plan.steps[2]"
  std::string str() const;
  static Location of(const config::Node& node);
};

/// The operator's parameters (`plan.operator`).
struct OperatorParams {
  double speed_m_per_s = 0.05;      ///< cruise speed of the commanded slave wrist (W) [m/s]
  double speed_rad_per_s = 0.3;     ///< cruise angular speed [rad/s]
  double ramp_time_s = 0.3;         ///< time from rest to cruise speed (trapezoid; 0: steps)
  double input_rate_hz = 30.0;      ///< how often the hand produces a new reading
  double press_speed_m_per_s = 0.03;  ///< while sliding: speed pressed into the contact normals
  double tremor_amplitude_m = 5e-4;   ///< rms hand-position tremor per axis, in H [m]
  double tremor_amplitude_rad = 0.0;  ///< rms hand-rotation tremor per axis [rad]
  double tremor_low_hz = 8.0;         ///< tremor band
  double tremor_high_hz = 12.0;
  std::uint64_t seed = 1;             ///< tremor seed
  double timeout_s = 30.0;            ///< default step timeout
  /// Defaults of pose_reached (move_to goals, slide/push distances, pivot angles).
  double position_tolerance_m = 1e-3;
  double orientation_tolerance_rad = 1e-2;
};

enum class Action : std::uint8_t { move_to, approach, mode, slide, pivot, push, grasp, release, insert };
const char* to_string(Action a);

/// The condition that completes a step (besides the action's own goal), and its timeout.
/// A contact condition holds when one contact of the last world step matches both contact_with
/// (either body of the pair) and contact_type, each when given. When only contact_type is given,
/// contacts whose (pair, type) already existed at the step's start do not count.
struct Until {
  std::optional<std::string> contact_with;
  std::optional<world::ContactType> contact_type;
  bool pose_reached = false;  ///< move_to: always true
  double position_tolerance_m = 1e-3;
  double orientation_tolerance_rad = 1e-2;
  double timeout_s = 30.0;    ///< the step fails when not complete after this long
  bool has_contact_condition() const { return contact_with.has_value() || contact_type.has_value(); }
  Location where_contact_with;  ///< for check_plan messages
};

enum class TargetFrame : std::uint8_t { wrist, held };

/// A move_to goal: `pose` in W, or `offset_m` (in W) from the origin of object `relative_to`
/// with an optional orientation `rpy_rad` (default: keep the orientation at the step's start).
struct MoveTarget {
  TargetFrame frame = TargetFrame::wrist;
  std::optional<std::string> relative_to;
  Location where_relative_to;
  Pose X_W_target = Pose::Identity();  ///< when relative_to is empty
  Vector3 offset_m_W = Vector3::Zero();
  std::optional<Vector3> rpy_rad;      ///< when relative_to is given
};

/// A request for the autonomous insertion procedure (seed §8 high-level operations).
using InsertRequest = master::InsertRequest;

struct Step {
  Action action = Action::move_to;
  Location where;
  std::string label;  ///< optional name for logs

  MoveTarget target;                   ///< move_to
  Vector3 direction_W = Vector3::UnitX();  ///< approach, slide, push (unit)
  std::optional<double> distance_m;    ///< slide, push: completes when travelled
  std::optional<double> max_distance_m;  ///< approach, slide, push: fails when exceeded
  Vector3 axis_W = Vector3::UnitZ();   ///< pivot (unit)
  std::optional<double> angle_rad;     ///< pivot: completes when turned (> 0)
  std::optional<double> max_angle_rad;   ///< pivot: fails when exceeded
  /// `mode` action: the selection. Other actions: the mode selected at the step's start
  /// (`in_mode`, or slide/pivot implied by those actions).
  std::optional<filter::Mode> mode;
  std::string object;                  ///< grasp
  Location where_object;               ///< of the grasp object name (check_plan messages)
  InsertRequest insert;                ///< insert
  Until until;
  std::optional<double> speed_m_per_s, speed_rad_per_s;  ///< per-step overrides
};

struct Plan {
  OperatorParams op;
  std::vector<Step> steps;
  Location where;
};

/// Builds the plan from a scenario's `plan:` node. @throws config::Error
/// "FILE:LINE:COL: FIELD: reason" for unknown keys or actions, steps with none or two actions,
/// wrong types, non-finite or out-of-range numbers, zero directions, unknown mode or contact-type
/// names, slide/push without a distance or a contact condition, pivot without an angle or a
/// contact condition, approach without a contact condition.
Plan load_plan(const config::Node& plan);
/// Loads a scenario file and its `plan:` part. @throws config::Error as above.
Plan load_plan_file(const std::string& scenario_path);

/// Checks the object names of a plan against the operator's model: contact_with and relative_to
/// must name scene objects, grasp a movable one. @throws config::Error at the offending field.
void check_plan(const Plan& plan, const world::Scene& scene);

/// True for the actions that continue a contact (slide, pivot, push): they cannot start without
/// one, so a retry after a rollback (seed §4.9) that leaves the contact open restarts earlier.
bool needs_contact(Action action);
/// The step a retry of step `index` restarts from when its contact is gone after a rollback: the
/// last approach before it, or -1 when there is none (retry `index` itself then).
/// @throws std::out_of_range when index is not a step of the plan.
int restart_fallback(const Plan& plan, int index);

/// "free" (= free_general), "free_general", ..., "push_align"; nullopt when unknown.
std::optional<filter::Mode> parse_mode(const std::string& name);
/// world::to_string(ContactType) names ("face/face", "edge/edge (crossing)", ...); also
/// "edge/edge-crossing" and "edge/edge-parallel". nullopt when unknown.
std::optional<world::ContactType> parse_contact_type(const std::string& name);

}  // namespace teleprog::scripted
