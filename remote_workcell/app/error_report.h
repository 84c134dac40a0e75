#pragma once
// What the workcell reports about its surroundings (seed §4.8-4.9): the sensed contact of the tool
// (or of what it holds) with the environment, and the objects' sensed poses. A failure's alert
// carries both, as the error report that lets the station correct its model and release the
// operator as soon as it arrives (one round trip per error, seed Eq. 3); the answer to the
// station's environment request (the fallback when that report is lost) carries the same objects.
//
//   transport::Alert alert = ...;                        // from the interpreter's failure
//   workcell::complete_error_report(alert, sensed_contact(sim), sensed_objects(sim));
//
// Frames: W world, O object. The simulation stands in for the workcell's sensing.

#include "common/geometry/pose.h"
#include "common/transport/messages.h"

#include <string>
#include <vector>

namespace teleprog::sim {
class WorkcellSim;
}

namespace teleprog::workcell {

/// A pose on the wire.
transport::PoseValue pose_value(const geometry::Pose& X);

/// The gripper's own bodies (palm and fingers).
bool is_tool_body(const std::string& name);
/// The arm's, the pedestal's and the gripper's bodies.
bool is_robot_body(const std::string& name);

/// The strongest contact (by normal force) of the tool or the held object with a body that is not
/// the robot's; the normal points from the environment towards the robot.
transport::SensedContact sensed_contact(const sim::WorkcellSim& sim);

/// The objects the tool or the held object touches now (by name, each once per contact pair).
std::vector<std::string> touched_objects(const sim::WorkcellSim& sim);

/// Every object of the simulation as sensed now, in its order, at most kMaxObjectsPerUpdate; with
/// `only`, just the objects it names.
std::vector<transport::ObjectPose> sensed_objects(const sim::WorkcellSim& sim,
                                                  const std::vector<std::string>* only = nullptr);

/// Makes a failure's alert the error report: the sensed contact and the whole environment.
void complete_error_report(transport::Alert& alert, const transport::SensedContact& contact,
                           std::vector<transport::ObjectPose> objects);

}  // namespace teleprog::workcell
