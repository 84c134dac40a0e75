#pragma once
// Automatic generation of symbolic slave commands (seed §8) from the recorded history of the
// station's world steps: the contact state changes of §5-§6 and, within each contact state, the
// wrist trajectory compressed by the tunnel filter of §7.
//
// Feed one Sample per world step to CommandGenerator::step(); it returns the command streams
// completed by that sample (usually none). A stream closes when
//  - a contact is added or removed (§8: "a new stream ... after each addition or deletion"),
//  - the motion mode changes, or a gripper event or high-level procedure request occurs,
//  - the stream has lasted max_stream_s (§8: "a maximum time ... on the order of the
//    transmission delay"),
//  - flush() is called at the end of the history.
// Streams without commands (e.g. a freeze period) are not returned.
//
// What a stream contains (docs/command_generation.md has the full rules and examples):
//  - free space: AssignFrame (WST) and Time + Move per kept trajectory segment (Move (p, o) is the
//    increment of the wrist in its own frame at the start of the motion, seed Eq. 2);
//  - approaching a contact: the last Move is done in the new contact's task frame (created before
//    it) with GuardForce (<0, 0, F_contact>, 0); its maximum overtravel is the stated Tolerance
//    (App. B.5, lang::tolerances_from_uncertainty), emitted once before the first guard;
//  - in contact: Contact (f1, f2) when the declared contact differs, the §8.2 task frame
//    (LabelVector / CreateFrame / AssignFrame) when it changes, AssignMode and Force (§8.3) when
//    they change, then one Slide or Pivot per kept segment;
//  - sliding into a new contact: GuardForce along the new normal, above the sliding friction (§8.4.1);
//    sliding off a supporting feature: GuardAcceleration on its force-controlled axis (§8.4.1);
//  - pivoting into a new contact: GuardForce (0, <l*F_stick ...>) with the torque of App. C and
//    Pivot (target features; l; o) (§8.4.2);
//  - pushing (§6.4.1): the pushing frame (Eq. 26), Force (<F_push, 0, 0>, 0) on the position-
//    controlled sliding direction (B.2 preload) and Move along it;
//  - Grasp / Release, and Insert for a high-level procedure request (§8).
//
// Motion increments follow the workcell (remote_workcell/interpreter, control/hybrid_controller):
// with T' = T's axes at the point the motion turns about, X_T'E' = [RPYtoM(o), p] * X_T'E, i.e.
// a rotation by the RPY parameters o about that point followed by the translation p, both in T's
// axes. Move turns about T6's own origin (so p is the wrist's translation; in WST, the wrist at
// the motion's start, this is the seed's Δd of Eq. 2); Pivot turns about T's origin, the contact
// point; Slide only translates.
//
// Frames: every Sample quantity and every number sent is in the robot base B, the language's KB
// (contact.h, sample.h); R_BW (the world's axes in B) orients the rules that prefer a world
// direction (gravity). What the remote knows is the language's own state (lang::ValidatorState,
// detail/remote_state.h), advanced by every command the generator emits.
//
// A plain step object: no clocks, threads or printing. Numbers are rounded to configurable
// decimals (the stream is symbolic; the remote cannot use more than the model's accuracy); the
// generator tracks the nominal pose the commands produce so rounding does not accumulate.

#include "common/lang/ast.h"
#include "operator_station/cmdgen/detail/motion_rules.h"
#include "operator_station/cmdgen/detail/remote_state.h"
#include "operator_station/cmdgen/sample.h"
#include "operator_station/cmdgen/task_frame.h"
#include "operator_station/trajectory/trajectory_filter.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::cmdgen {

/// Why a stream was closed.
enum class StreamEnd : std::uint8_t {
  kContactAdded,    ///< the stream ends with a guarded motion into the new contact
  kContactRemoved,  ///< left by a departure (next stream) or a slide off a feature (guarded)
  kModeChanged,
  kMaxTime,
  kGripper,
  kProcedure,
  kFlush,
};
const char* to_string(StreamEnd end);

/// One completed command stream (submit `commands` to the supervisor).
struct GeneratedStream {
  std::vector<lang::Command> commands;  ///< seq 0: the supervisor numbers them
  StreamEnd end = StreamEnd::kFlush;
  double t_begin_s = 0.0;  ///< time of the stream's first sample
  double t_end_s = 0.0;    ///< time of its last sample
  std::size_t samples = 0; ///< samples it covers (including the shared first one)
};

struct GeneratorConfig {
  /// §8 maximum stream time [s]; of the order of the one-way delay (1.1-1.6 s on the acoustic
  /// and orbital links of configs/links).
  double max_stream_s = 2.0;
  /// §7 tunnel radii (free_dof is set per motion from the contact state).
  double tunnel_eps_t_m = 0.002;
  double tunnel_eps_r_rad = 0.02;
  trajectory::Subdivision subdivision = trajectory::Subdivision::kBinary;
  /// Modelling uncertainty (App. B.5) and the factor giving the maximum guarded displacement.
  double eps_p_m = 0.002;
  double eps_o_rad = 0.02;
  double guard_factor = 2.0;
  /// §8.4.1 slide off a feature: acceleration guard on the force-controlled axis [m/s^2].
  double slide_off_accel_m_per_s2 = 2.0;
  /// Sliding into a new contact (§8.4.1): the force guard along the new normal, as a multiple
  /// of F_slide. It must exceed the friction the slide meets on the way (mu * F_slide: a force
  /// guard sees any resistance to the motion, and friction opposes it just as the new contact
  /// does) plus the controller's transients; 1.0 rides over mu <= 0.5 with margin.
  double slide_into_contact_guard = 1.0;
  /// A step that removes a contact and translates the wrist along its normal by at least this
  /// is a deliberate departure (§6.3.6 "decisive pull"): no guard, it opens the next stream.
  double departure_m = 1e-4;
  /// Emit Time before contact motions too (default: only for free-space Moves and pushes keep
  /// the workcell's default compliant-motion speeds, as the seed's §8.3/8.4.2 examples do).
  bool time_in_contact = false;
  /// Decimals of the numbers sent: lengths [m], angles [rad], times [s], frame axis components.
  int length_decimals = 5;
  int angle_decimals = 5;
  int time_decimals = 3;
  int axis_decimals = 6;
  /// Secondary contacts whose normal has at least this component along x or y of the task frame
  /// get that axis force controlled while sliding.
  double secondary_min = 0.5;
};

/// @throws std::invalid_argument naming the field for a non-positive or non-finite value, or
/// decimals outside 0..9.
void validate(const GeneratorConfig& config);

class CommandGenerator {
 public:
  /// R_BW: the world's axes in the robot base B (identity when the base is not rotated in W).
  /// @throws std::invalid_argument (validate), or for an R_BW that is not a rotation.
  explicit CommandGenerator(GeneratorConfig config = {},
                            const Matrix3& R_BW = Matrix3::Identity());

  /// Adds one sample; returns the streams it completes, in order (0, 1 or 2).
  /// @throws std::invalid_argument if t_s does not increase, the pose is not finite, a kPush
  /// sample has no push contact, or an insert request has a zero axis or depth or clearance <= 0.
  std::vector<GeneratedStream> step(const Sample& sample);
  /// Closes the stream in progress (end of the history). Returns it unless it is empty.
  std::optional<GeneratedStream> flush();

  /// Forgets what the remote is believed to know (labels, frames, mode, preload, tolerances,
  /// declared contact, nominal pose): the next stream states everything again. For use after a
  /// remote error when the operator replans. The samples of the open stream are dropped.
  void reset();

  const GeneratorConfig& config() const { return config_; }
  /// The pose of E in B the commands generated so far take the wrist to (nominally).
  const Pose& nominal_X_BE() const { return remote_.nominal_X_BE; }
  /// The remote's task frame as the commands generated so far leave it (§8.2): the frame the
  /// next commands are expressed in until they assign another.
  struct CurrentFrame {
    std::string name;  ///< the language's label: "WST" (the wrist), "KB" (the base) or a created frame
    Pose X_BT = Pose::Identity();  ///< the frame in B (WST: the nominal wrist pose)
  };
  CurrentFrame current_frame() const { return {remote_.language().task_frame, remote_.X_B_current()}; }
  /// What the remote knows from the commands generated so far, in the language's terms.
  const lang::ValidatorState& remote_language_state() const { return remote_.language(); }

 private:
  using Transition = detail::Transition;

  void open(std::vector<Sample> samples);
  std::optional<GeneratedStream> close(StreamEnd end, Transition transition,
                                       const Sample* event_sample);
  /// step() for a sample whose contacts differ from the open stream's: a contact added or slid
  /// off ends the stream with `s`, a departure opens the next one with it (§1 table).
  void step_contacts_changed(const Sample& s, const std::vector<ContactKey>& keys,
                             std::vector<GeneratedStream>& out);
  void generate_motion(std::vector<lang::Command>& out, Transition transition);
  void append_event(GeneratedStream& g, const Sample& event);
  void check_sample(const Sample& s) const;

  GeneratorConfig config_;
  detail::Quanta quanta_;
  Matrix3 R_BW_ = Matrix3::Identity();
  std::vector<Sample> buffer_;  // samples of the open stream; [0] may be shared
  std::size_t state_index_ = 0; // the sample whose contacts and mode define the open stream
  std::vector<ContactKey> open_keys_;
  MotionMode open_mode_ = MotionMode::kFree;
  bool has_nominal_ = false;
  std::optional<ContactKey> last_primary_;  // primary of the last contact stream
  detail::RemoteState remote_;
};

/// The generated streams as one program, numbered as the supervisor numbers them: ids from
/// `first_id`, sequence numbers contiguous from `first_seq` (for lang::validate and printing).
lang::Program to_program(const std::vector<GeneratedStream>& streams, std::uint64_t first_id = 1,
                         std::uint64_t first_seq = 1);

}  // namespace teleprog::cmdgen
