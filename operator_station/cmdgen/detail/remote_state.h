#pragma once
// What the streams generated so far have told the remote workcell (internal to tp_cmdgen).
//
// The language's part of it (the labels defined, the task frame assigned, the selection matrix,
// the preload, whether tolerances are stated, the declared or established contact, the grasp)
// is lang::ValidatorState, advanced by lang::Validator over every command the generator emits:
// the generator asks the language what the remote knows and does not restate its rules. Kept
// here is only what the language does not record: the values (in B) of the vector labels and
// task frames sent, and the nominal pose of E the commands take the wrist to.

#include "common/lang/validator.h"
#include "operator_station/cmdgen/task_frame.h"

#include <string>
#include <utility>
#include <vector>

namespace teleprog::cmdgen::detail {

/// Inverse quanta of the numbers sent (1e5 for 5 decimals): lengths [m], angles [rad],
/// times [s], frame axis components.
struct Quanta {
  double length = 1e5;
  double angle = 1e5;
  double time = 1e3;
  double axis = 1e6;
};

class RemoteState {
 public:
  explicit RemoteState(Quanta quanta) : q_(quanta) {}

  /// Appends `command` to `out` and advances the language's state by it. The diagnostics of the
  /// validator are not raised here: what the generator composes is valid by construction (every
  /// test validates the generated program), and after forget() the state starts afresh while
  /// the remote's does not (it may still hold a grasp), so an operator's Grasp or Insert may
  /// look invalid to this copy without being so to the remote.
  void emit(std::vector<lang::Command>& out, lang::Command command);

  /// Makes `exact` the remote's task frame, sent rounded (origin to lengths, axes to the axis
  /// quantum; the remote orthonormalises, App. B.1), reusing labels and frames already sent;
  /// with !origin_matters the current frame is kept when its axes agree. Returns the frame as
  /// the remote builds it.
  TaskFrame ensure_frame(std::vector<lang::Command>& out, const TaskFrame& exact,
                         bool origin_matters = true);
  /// AssignFrame (WST) unless it is the current frame.
  void ensure_wrist_frame(std::vector<lang::Command>& out);
  /// AssignMode when the selection differs (or none was sent), then Force when the preload
  /// differs from the remote's (AssignMode resets it to zero).
  void ensure_mode(std::vector<lang::Command>& out, const std::array<bool, 6>& force,
                   const std::array<lang::Scalar, 6>& preload);
  /// Contact (f1, f2) unless that contact type is the declared one.
  void ensure_contact(std::vector<lang::Command>& out, const std::string& f1,
                      const std::string& f2);
  /// Tolerance (...) unless tolerances are stated.
  void ensure_tolerance(std::vector<lang::Command>& out, const lang::Tolerances& tolerances);

  /// The axes of the remote's current task frame in B (WST: the nominal wrist; KB: identity).
  Matrix3 R_B_current() const;
  /// The remote's current task frame in B: origin and axes (WST: the nominal wrist pose; KB and
  /// no frame assigned: identity).
  Pose X_B_current() const;
  const lang::ValidatorState& language() const { return language_.state(); }

  /// The pose of E (in B) the commands emitted so far take the wrist to, nominally.
  Pose nominal_X_BE = Pose::Identity();

  /// Forgets everything the remote is believed to know: the next stream states it again. Label
  /// numbers go on (a label name is never reused).
  void forget();
  /// Returns to a state taken earlier (a copy), for a stream whose motions all round to zero and
  /// so emit nothing. Label numbers go on, as after forget().
  void roll_back(RemoteState earlier);

 private:
  struct SentFrame {
    std::string name;
    TaskFrame frame;    ///< as the remote builds it (rounded numbers, orthonormalised)
    Matrix3 axes_sent;  ///< the rounded axes as sent (columns x, y, z)
  };
  /// The label of vector `v` (B), defined with LabelVector when no label has that value.
  std::string intern_vector(std::vector<lang::Command>& out, const Vector3& v);

  Quanta q_;
  lang::Validator language_;
  std::vector<std::pair<Vector3, std::string>> vectors_;  ///< value (B) of each vector label
  std::vector<SentFrame> frames_;
  int next_vector_label_ = 1;
  int next_frame_label_ = 1;
};

}  // namespace teleprog::cmdgen::detail
