#pragma once
// What the browser's predictive display shows (seed §3.1, §4.9, §4.10), as plain structs: the
// static model sent once to every client (DisplayModel: the B-reps, the PUMA's link shapes, the
// gripper, the link profile) and a snapshot of the station session after a tick (DisplayFrame:
// the virtual world, the ghost of the remote robot, contacts, mode, rendered force, task frame,
// and the events since the last snapshot: streams, command state changes, alerts, remote errors,
// sensed poses applied). The station loop only copies into a DisplayFrame; the server encodes it
// (protocol.h) on its own thread, so the loop does not pay for JSON.
//
// Frames: W world (the scenario's), B robot base, E the commanded end effector (DH frame 6), Li the
// DH link frames, O an object, T the task frame. Units SI.

#include "common/link_profile/link_profile.h"
#include "common/robot/geometry.h"
#include "common/robot/robot_model.h"
#include "operator_station/session/session_io.h"
#include "operator_station/world/scene.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::session {
class StationSession;
}

namespace teleprog::ui {

/// Sent once when a client connects (protocol message "hello").
struct DisplayModel {
  std::string scenario;            ///< the scenario's name
  std::string operator_kind;       ///< "human" (the person at the browser) or "scripted" (spectators only)
  world::Scene scene;              ///< the operator's model, the tool included (X_WO as at the start)
  std::string tool;                ///< the tool's name in the scene
  robot::RobotModel robot;         ///< X_WB and the DH chain (the display places the links itself)
  std::vector<robot::LinkGeometry> links;  ///< pedestal (in B) and links 1..6 (in Li)
  robot::GripperGeometry gripper;  ///< palm and fingers in frame 6
  link::LinkProfile link;          ///< delays, bandwidths, outages
  double loop_period_s = 1.0 / 30.0;
  /// H's axes in E as the loop maps the handle (WorkspaceScaling::R_EH times X_MH's rotation): the
  /// rendered force on the handle is shown in W through it (the master's base taken at home).
  geometry::Matrix3 R_EH = geometry::Matrix3::Identity();
};

/// The poses in W of the pedestal (X_WB) and of links 1..6 at q.
std::vector<geometry::Pose> link_poses_W(const robot::RobotModel& robot, const robot::Joints& q);

/// The session after a tick: its state, and its events since the previous frame (appended by
/// DisplayFrame::add_events until the server takes the frame).
struct DisplayFrame {
  double t_s = 0;             ///< mission time of the tick
  session::SessionOutput out; ///< state fields as after the tick; event lists accumulated
  /// The model after a task-dialogue edit (flags and lists), sent once; nullopt: unchanged.
  std::optional<world::Scene> model;
  /// Replies to single clients since the last frame: (client id, "notice"/"error", text).
  struct Reply {
    std::uint64_t client = 0;
    bool error = false;
    std::string code;
    std::string message;
  };
  std::vector<Reply> replies;
  bool done = false;          ///< the session is done (finished and confirmed, or failed)
  bool success = false;
  std::string summary;        ///< when done: the run's summary line

  /// Takes `o`'s state and appends its events (streams, alerts, command changes, remote error,
  /// sensed moves) to the ones not yet sent.
  void add(const session::SessionOutput& o);
  /// Forgets the events (after the server encoded them).
  void clear_events();
};

}  // namespace teleprog::ui
