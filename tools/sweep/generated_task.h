#pragma once
// The generated task of the completion-time experiments (seed §2.2: "a task A ... executing
// elementary task commands, each of which takes on average t time to execute"): a live scenario
// whose scripted operator moves the gripper around a square in free space, flange down 0.15 m above
// the table, one side per elementary motion at a constant 0.05 m/s (no ramps, no tremor), so every
// side becomes one Move of `motion_s` at the remote. The sides alternate between two free modes
// (free_general, free_freeze_orientation: the orientation is held either way): the mode change
// closes the command stream (§8), so each side is a stream of its own and the trajectory filter
// (§7) keeps it one straight Move; within one stream of several sides the binary subdivision would
// cut sides at stream-window midpoints, not at the corners.
//
//   const std::string yaml = sweep::generated_task_yaml({60, 1.0}, robot_file);  // a 60 s task

#include "tools/sweep/sweep_config.h"

#include <string>

namespace teleprog::sweep {

/// The scenario text of `task`; `robot_file` is the robot's path as the file should name it.
/// @throws std::invalid_argument for motions < 1 or a motion time whose side leaves 0.01-0.2 m.
std::string generated_task_yaml(const TaskSpec& task, const std::string& robot_file);

/// A file name for it, e.g. "motions_60_t1.yaml".
std::string generated_task_file_name(const TaskSpec& task);

}  // namespace teleprog::sweep
