#pragma once
// What passes between an operator and the station every Cartesian cycle, whoever the operator is
// (a scenario's scripted plan, a person at the browser, a SpaceMouse; seed §4.3): the handle
// reading and the discrete actions going in (OperatorInput), and what the operator observes of
// the virtual world coming back (Observation: the predictive display's content, §3.1).
//
//   master::Observation seen;
//   master::observe(world, loop.last_world(), loop.modes().mode(), seen);
//   master::OperatorInput in = my_operator.read(seen);   // handle (f, τ) + events
//
// Frames: W world, E the slave end effector the operator commands (the World's frame
// kEndEffector), O an object's frame, H the handle. Units SI.

#include "common/geometry/pose.h"
#include "operator_station/filter/filter.h"
#include "operator_station/master/source.h"
#include "operator_station/world/contact.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::world {
class World;
struct StepResult;
}  // namespace teleprog::world

namespace teleprog::master {

/// A request for the workcell's autonomous insertion procedure (seed §8 high-level operations):
/// the held object (the peg) goes into `hole`.
struct InsertRequest {
  std::string hole;         ///< feature label of the hole in the shared model, e.g. "fixture_hole"
  double depth_m = 0.0;     ///< insertion depth, > 0
  double clearance_m = 0.0; ///< radial clearance, >= 0
  /// Insertion direction in W (unit or not; the generator normalises). nullopt: along E's z
  /// axis, the direction the gripper's fingers point (z of DH frame 6).
  std::optional<Vector3> axis_W;
};

enum class OperatorEventKind : std::uint8_t { select_mode, grasp, release, insert };
const char* to_string(OperatorEventKind kind);

/// A discrete action of the operator (the handle's buttons, a key, a UI button).
struct OperatorEvent {
  OperatorEventKind kind = OperatorEventKind::select_mode;
  filter::Mode mode = filter::Mode::free_general;  ///< select_mode: the mode asked for
  std::string object;                              ///< grasp: the object between the fingers
  InsertRequest insert;                            ///< insert
};

/// One cycle's input from the operator. Events are applied in order, before the cycle's motion.
struct OperatorInput {
  HandleSample handle;                ///< the handle's reading (f, τ) in H, and its buttons
  std::vector<OperatorEvent> events;
};

/// What the operator sees of the virtual world after a cycle.
struct Observation {
  Pose X_WE = Pose::Identity();       ///< the commanded end effector E in W
  std::string held;                   ///< the World's moving object MO ("" when none)
  std::vector<std::string> body_names;  ///< every body of the World, by body index
  std::vector<Pose> X_WO;               ///< each body's pose in W, by body index
  std::vector<world::Contact> contacts;  ///< wanted contacts (body indices as above)
  world::ConstraintSet constraints;      ///< Eq. 11, one per contact
  filter::Mode mode = filter::Mode::free_general;  ///< the motion mode now

  /// Body index of `name`, or -1.
  int find_body(const std::string& name) const;
  /// The pose of body `name`. @throws std::out_of_range naming it when there is none.
  const Pose& pose_of(const std::string& name) const;
};

/// Fills `out` from the world now, its last step result (contacts and constraints) and the
/// current mode; reuses out's storage.
void observe(const world::World& world, const world::StepResult& last, filter::Mode mode,
             Observation& out);

}  // namespace teleprog::master
