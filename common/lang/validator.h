#pragma once
// Semantic validation of command programs (App. B.2-B.3, docs/command_language.md "Semantics").
// The Validator walks the commands in order, keeping the state the seed implies: the selection
// matrix S from AssignMode, the preload from Force/Velocity, the labels defined so far (KB and
// WST predefined), the task frame, whether a contact is established or declared, the grasp,
// the pending guards and Time, the stated tolerances and the stream sequence numbers.
//
// It is a plain step function over plain structs: the workcell's interpreter can run it command
// by command on what it receives, the station on what it generates.

#include "common/lang/ast.h"

#include <array>
#include <map>
#include <string>
#include <vector>

namespace teleprog::lang {

/// One axis of the hybrid controller: position (P) or force (F) controlled.
enum class Axis : std::uint8_t { kPosition, kForce };
/// Task-frame axes in order x, y, z (translation / force), rx, ry, rz (rotation / torque).
using Selection = std::array<Axis, 6>;
/// Six components (f, tau), (p, o), (v, omega) or (a, alpha); `known` is false for a component
/// given through a vector label (whose value only the workcell knows).
struct Six {
  std::array<Scalar, 6> value{};
  std::array<bool, 6> known{true, true, true, true, true, true};
};

/// Axes on which a guard of kind `guard` (GuardForce, GuardPosition, GuardAcceleration) acts
/// after filtering through the selection matrix (B.2): force guards keep the position-controlled
/// axes, position and acceleration guards keep the force-controlled axes.
/// Precondition: guard is one of the three guard ops (throws std::invalid_argument otherwise).
std::array<bool, 6> guard_axes(Op guard, const Selection& selection);

/// The selection of an AssignMode command. Precondition: a shape-valid AssignMode.
Selection selection_of(const Command& assign_mode);
/// The six components of a two-vector command (Force, Velocity, Guard*, Move); a Slide gives
/// the translation with zero rotation. Precondition: a shape-valid command of those ops.
Six six_of(const Command& command);

enum class LabelKind : std::uint8_t { kFrame, kVector, kTrackedPoint };
enum class ContactState : std::uint8_t {
  kNone,         ///< free space
  kDeclared,     ///< stated by Contact, or the target of a Pivot
  kEstablished,  ///< reached by a force-guarded Move, or left by Insert
};

/// Stated tolerances (App. B.5): model uncertainty and the maximum guarded displacement.
struct Tolerances {
  double eps_p_m = 0.0;
  double eps_o_rad = 0.0;
  double max_guard_p_m = 0.0;
  double max_guard_o_rad = 0.0;
};

/// The maximum guarded displacement the station states for given model uncertainties:
/// `factor` times each (App. B.5 leaves the function open; the default 2 covers an error of
/// eps on either the object or the environment). Throws std::invalid_argument unless
/// eps_p_m > 0, eps_o_rad > 0 and factor >= 1, all finite.
Tolerances tolerances_from_uncertainty(double eps_p_m, double eps_o_rad, double factor = 2.0);

struct PendingGuard {
  Op op = Op::kGuardForce;
  SourcePos pos;
  Six six;
};

/// Everything the validator knows at a point of the program. Start a Validator from a
/// non-default state to check a program that continues an earlier one.
struct ValidatorState {
  Selection selection{Axis::kPosition, Axis::kPosition, Axis::kPosition,
                      Axis::kPosition, Axis::kPosition, Axis::kPosition};
  bool mode_assigned = false;
  SourcePos mode_pos;
  Six preload;  ///< force preload (f, tau); zero by default and after every AssignMode
  bool force_given = false;
  SourcePos force_pos;
  Six velocity;
  std::map<std::string, LabelKind> labels{{"KB", LabelKind::kFrame}, {"WST", LabelKind::kFrame}};
  std::map<std::string, SourcePos> label_pos;  ///< where each non-predefined label was defined
  std::string task_frame = "KB";               ///< the assigned task frame (KB until AssignFrame)
  ContactState contact = ContactState::kNone;
  std::string contact_type;  ///< "edge/face" etc. when declared; "" when unknown
  SourcePos contact_pos;
  bool grasping = false;
  SourcePos grasp_pos;
  std::vector<PendingGuard> guards;  ///< for the next Move, Slide or Pivot
  bool time_pending = false;
  SourcePos time_pos;
  bool has_tolerances = false;
  Tolerances tolerances;
  SourcePos tolerance_pos;
  bool in_stream = false;
  bool stream_implicit = false;
  std::uint64_t stream_id = 0;       ///< current (or last) stream
  bool any_stream = false;
  std::uint64_t next_seq = 0;        ///< seq the next stream must start with (after the first)
};

class Validator {
 public:
  explicit Validator(ValidatorState initial = {}, std::string file = "");

  /// Opens a stream: checks its id increases and its first seq continues the previous stream.
  void begin_stream(const Stream& stream, std::vector<Diagnostic>& out);
  /// Checks one command and updates the state (even when it reports problems, so one mistake
  /// does not cascade). Precondition: the command is shape-valid (check_shape), as parse and
  /// from_wire guarantee; validate() checks the shape itself.
  void check(const Command& command, std::vector<Diagnostic>& out);
  /// Closes the stream: guards or a Time not followed by their motion are reported.
  void end_stream(const Stream& stream, std::vector<Diagnostic>& out);

  const ValidatorState& state() const { return state_; }

 private:
  void error(SourcePos pos, std::string message, std::vector<Diagnostic>& out) const;
  void define_label(const Command& c, const Arg& a, LabelKind kind, std::vector<Diagnostic>& out);
  void require_vector_label(const Command& c, const Arg& a, const char* what,
                            std::vector<Diagnostic>& out) const;
  void require_contact(const Command& c, std::vector<Diagnostic>& out) const;
  void require_compliance(const Command& c, std::vector<Diagnostic>& out) const;
  void check_free_axes(const Command& c, const Arg& a, std::size_t first_axis, const char* name,
                       std::vector<Diagnostic>& out) const;
  void consume_guards(const Command& motion, std::vector<Diagnostic>& out);
  void set_contact(ContactState contact, std::string type, SourcePos pos);
  // check() per construct (or family of constructs).
  void check_vector_label_args(const Command& c, std::vector<Diagnostic>& out) const;
  void check_contact_label(const Command& c, std::vector<Diagnostic>& out);
  void check_create_frame(const Command& c, std::vector<Diagnostic>& out);
  void check_assign_frame(const Command& c, std::vector<Diagnostic>& out);
  void check_time(const Command& c, std::vector<Diagnostic>& out);
  void check_guard(const Command& c, std::vector<Diagnostic>& out);
  void check_pivot(const Command& c, std::vector<Diagnostic>& out);
  void check_grasp(const Command& c, std::vector<Diagnostic>& out);
  void check_tolerance(const Command& c, std::vector<Diagnostic>& out);
  void check_insert(const Command& c, std::vector<Diagnostic>& out);

  ValidatorState state_;
  std::string file_;
};

/// Validates a whole program (streams in order) from the default state. Returns every problem,
/// in program order, with the program's file name.
std::vector<Diagnostic> validate(const Program& program);
std::vector<Diagnostic> validate(const Program& program, const ValidatorState& initial);

}  // namespace teleprog::lang
