#pragma once
// The rules of docs/command_generation.md §3-§4 in one place (internal to tp_cmdgen): which kind
// of motion a stream carries, which axes of the task frame its commands carry and the §7 filter
// compresses, whether Time precedes them, what they turn about, and the guard on a stream's
// last motion. The geometry (frames, compliance) is in task_frame.h; the commands in
// stream_commands.h.

#include "operator_station/cmdgen/sample.h"

#include <array>

namespace teleprog::cmdgen::detail {

/// The symbolic forces of the generated commands (App. B.5; the workcell binds them).
inline constexpr const char* kFContact = "F_contact";  ///< guard of an approach
inline constexpr const char* kFSlide = "F_slide";      ///< slide preload and guard
inline constexpr const char* kFStick = "F_stick";      ///< pivot preload and guard
inline constexpr const char* kFPush = "F_push";        ///< push preload
/// The predefined frame of free-space Moves: E (the wrist, T6) at the start of the motion.
inline constexpr const char* kWrist = "WST";

/// How the stream ends (the step that closed it): into a new contact, sliding off a supporting
/// feature, or neither.
enum class Transition : std::uint8_t { kNone, kInto, kSlideOff };

/// The motion a stream carries (§3 table, first column).
enum class MotionKind : std::uint8_t { kNone, kFreeMove, kContactMove, kSlide, kPivot, kPush };

/// The guard on a stream's last motion (§4).
enum class EndGuard : std::uint8_t {
  kNone,
  kApproach,   ///< a Move into a new contact: GuardForce along the new normal (F_contact)
  kSlideInto,  ///< §8.4.1 Fig. 17-a: GuardForce along the new normal (F_slide)
  kPivotInto,  ///< §8.4.2 / App. C: GuardForce on the torque jump (F_stick)
  kSlideOff,   ///< §8.4.1 Fig. 17-b: GuardAcceleration on the lost contact's F axis
};

/// Freeze: nothing; free space: a Move in WST; in contact: by the operator's mode (a free mode
/// in contact moves in the contact's task frame, all axes P).
MotionKind motion_kind(MotionMode mode, bool in_contact);

/// The guard a stream's last motion gets when the stream ends by `transition` (a push into a
/// new contact gets none: the push preload makes a force guard ambiguous).
EndGuard end_guard(MotionKind kind, Transition transition);

/// The axes of T (x, y, z, rx, ry, rz) a motion command carries: a Slide the translations on P
/// axes, a Pivot the rotations on P axes, a push the translations, a Move all six.
std::array<bool, 6> carried_axes(MotionKind kind, const std::array<bool, 6>& force);

/// The DOF the §7 tunnel filter compresses: the carried axes, except that a free-space Move
/// with frozen orientation (position) filters only the translation (rotation).
std::array<bool, 6> filtered_dof(MotionKind kind, MotionMode mode, const std::array<bool, 6>& force);

/// Time precedes free-space Moves only (or every motion with time_in_contact): compliant motions
/// run at the workcell's default speeds, as in the seed's examples.
bool timed(MotionKind kind, bool time_in_contact);

/// The increment convention: a Move turns about T6's own origin (E, the wrist), a Slide or a
/// Pivot about T's origin (the contact point).
bool turns_about_wrist(MotionKind kind);

}  // namespace teleprog::cmdgen::detail
