#pragma once
// The plan of one stream's motion (internal to tp_cmdgen): from the samples of the stream, what
// the motion is (motion_rules.h), the contact set it is in, its primary contact, the contact it
// lands in, the task frame and compliance (task_frame.h), and the samples the §7 filter keeps.
// Plain functions of the samples: nothing here emits a command.

#include "operator_station/cmdgen/command_generator.h"
#include "operator_station/cmdgen/detail/motion_rules.h"
#include "operator_station/cmdgen/task_frame.h"

#include <array>
#include <optional>
#include <vector>

namespace teleprog::cmdgen::detail {

/// The sorted keys of a contact set.
std::vector<ContactKey> keys_of(const std::vector<Contact>& contacts);

struct StreamPlan {
  MotionKind kind = MotionKind::kNone;
  MotionMode mode = MotionMode::kFree;  ///< the operator's mode of the stream
  Transition transition = Transition::kNone;
  EndGuard guard = EndGuard::kNone;     ///< on the last motion
  /// The contact set the frame is built on: the stream's start contacts, or after a tilt off a
  /// face (§5.7) the contacts with the face replaced by the new edge or vertex contact.
  std::vector<Contact> contacts;
  int primary = -1;                     ///< index into contacts; -1 in free space
  /// The contact the stream ends in (transition kInto): one of the last sample's contacts.
  const Contact* landing = nullptr;
  /// Pivoting into a contact: from the pivot point to where the reaction jumps (App. C), B.
  Vector3 lever_B = Vector3::Zero();
  TaskFrame frame;                      ///< exact (not rounded); identity in free space
  Compliance compliance;                ///< slide and pivot
  std::array<lang::Scalar, 6> preload{};
  std::array<bool, 6> dof{};            ///< the DOF the §7 filter compresses

  const Contact* primary_contact() const {
    return primary >= 0 ? &contacts[static_cast<std::size_t>(primary)] : nullptr;
  }
  const std::array<bool, 6>& force() const { return compliance.force; }
};

/// The plan of the stream whose samples are `samples` (at least two; `state` is the one whose
/// contacts and mode define it, `open_keys` its contact keys). `last_primary` is the previous
/// stream's primary contact, R_BW the world's axes in B. kind kNone: nothing to send (freeze).
/// The plan refers to the last sample's contacts (landing): keep `samples` alive.
StreamPlan plan_stream(const std::vector<Sample>& samples, std::size_t state,
                       const std::vector<ContactKey>& open_keys, Transition transition,
                       const std::optional<ContactKey>& last_primary, const Matrix3& R_BW,
                       const GeneratorConfig& config);

/// The indices of the samples the §7 tunnel filter keeps over the plan's DOF, expressed in the
/// task frame (free space: in E at the first sample). Empty when the plan has no DOF to move.
std::vector<std::size_t> kept_samples(const std::vector<Sample>& samples, const StreamPlan& plan,
                                      const GeneratorConfig& config);

}  // namespace teleprog::cmdgen::detail
