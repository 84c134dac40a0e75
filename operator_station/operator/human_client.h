#pragma once
// A person as a client of the station session (seed §4.3): what she holds (keys, a gamepad's
// sticks, a drag on the display's gizmo: six axes in [-1, 1] with a speed modifier, or a
// SpaceMouse) becomes the handle reading, a wrench in the handle frame H, which the session's
// kinesthetic loop turns into motion through the same InputPipeline, mode controller and filters
// as a scripted operator's; her actions (mode selection, grasp, release, insert, clutch, "the task
// is done") become the session's events. Like scripted::ScriptedClient it gives the session one
// SessionInput per cycle:
//
//   human::HumanClient client(loop_params);
//   client.set_axes(axes);                      // whenever the UI reports what is held
//   client.queue(human::select_mode(filter::Mode::slide));
//   while (session.cycle_due(now)) session.step(client.input(session.output(), now));
//
// Axes are given in the world frame W as the display shows it (x, y, z translations, then
// rotations about W's x, y, z through E's origin), not in H: the client turns them into H with
// E's pose, so a key moves the tool the same way on the screen whichever way the gripper points.
// A SpaceMouse (set_source) gives its wrench in H directly.
//
// Task steps (rollbacks, seed §4.9): a person does not announce her steps, so each of her actions
// and each change of the number of contacts begins a new step; a step that begins in a contact
// mode (slide, pivot, push) needs that contact and falls back to the last step that began in free
// space. After a rollback she goes on from where the virtual world was put back.
//
// A plain object: no clock, thread or I/O.

#include "operator_station/master/operator_io.h"
#include "operator_station/master/station_loop.h"
#include "operator_station/session/session_io.h"

#include <array>
#include <string>
#include <vector>

namespace teleprog::human {

/// What the person holds now: axes in W and the speed modifier.
struct HeldAxes {
  std::array<double, 6> axes{};  ///< x, y, z [-1, 1] (translation), rx, ry, rz [-1, 1] (rotation), in W
  double speed = 1.0;            ///< multiplier: kFine, 1 (normal) or kFast; clamped to [0, kFast]
  bool clutch = false;           ///< held: the master moves without the slave (reindexing, §4.3)
};

struct HumanClientParams {
  double force_full_scale_N = 3.0;     ///< |axis| = 1 at speed 1: the handle force (gain: InputParams)
  double torque_full_scale_Nm = 0.2;   ///< the same for the torque
  std::uint32_t clutch_button = 1u;    ///< the handle button that holds the clutch (LoopParams mask)
  /// @throws std::invalid_argument naming the field for a non-positive or non-finite value.
  void validate() const;
};

inline constexpr double kFine = 0.3;
inline constexpr double kFast = 3.0;

/// Events as a person's actions make them.
master::OperatorEvent select_mode(filter::Mode mode);
master::OperatorEvent release();
master::OperatorEvent insert(const master::InsertRequest& request);

class HumanClient {
 public:
  /// `loop` the session's loop parameters (H on M, M on E); @throws std::invalid_argument from
  /// HumanClientParams::validate.
  explicit HumanClient(const master::LoopParams& loop, HumanClientParams params = {});

  /// What she holds from now on (replaces the previous reading). Non-finite axes count as 0.
  void set_axes(const HeldAxes& held);
  const HeldAxes& axes() const { return held_; }
  /// An action, applied at the next cycle (in order).
  void queue(master::OperatorEvent event);
  /// Grasps `object` ("" the one between the fingers: touching the tool, else the movable object
  /// nearest E within 5 cm) at the next cycle. Returns "" or why nothing can be grasped.
  std::string grasp(const std::string& object, const master::Observation& seen,
                    const std::vector<std::string>& movable);
  /// She declares the task done: the open stream is flushed at the next cycle.
  void finish() { finish_ = true; }
  /// A device read instead of the axes every cycle (a SpaceMouse; not owned; nullptr: the axes).
  void set_source(master::InputSource* source) { source_ = source; }

  /// The input for the cycle due at now_s, from what the session shows now.
  session::SessionInput input(const session::SessionOutput& seen, double now_s);

  /// The wrench in H for the held axes with E at X_WE (exposed for tests).
  master::Wrench wrench_H(const HeldAxes& held, const geometry::Pose& X_WE) const;
  int step_id() const { return step_.id; }

 private:
  void next_step(filter::Mode mode, bool in_contact);

  HumanClientParams params_;
  geometry::Matrix3 R_EH_ = geometry::Matrix3::Identity();  // H's axes in E through M
  HeldAxes held_;
  std::vector<master::OperatorEvent> pending_;
  bool finish_ = false;
  master::InputSource* source_ = nullptr;
  session::StepMark step_;
  int last_free_step_ = 0;
  std::size_t contacts_seen_ = 0;
  int recoveries_seen_ = 0;
  int joins_seen_ = 0;
};

}  // namespace teleprog::human
