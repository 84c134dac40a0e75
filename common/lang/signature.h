#pragma once
// Signatures of the constructs: which argument groups and which argument forms each takes, the
// symbolic forces (App. B.5) and the predefined labels. Used by the parser, by from_wire and by
// the validator, so text and wire are checked by the same rules.

#include "common/lang/ast.h"

#include <string>
#include <vector>

namespace teleprog::lang {

/// What one argument position admits.
enum class Slot : std::uint8_t {
  kNumber,        ///< a plain number
  kForceScalar,   ///< a number or a symbolic force (coef * F_x)
  kVector,        ///< <a, b, c> of numbers, the shorthand 0, or a vector label
  kForceVector,   ///< <a, b, c> of numbers or symbolic forces, or the shorthand 0
  kNewLabel,      ///< a label being defined (no reference frame)
  kFramedLabel,   ///< label:frame (both required), as in CreateFrame
  kFrameRef,      ///< a frame label (no reference frame)
  kFeatureType,   ///< vertex | edge | face
  kFeatureLabel,  ///< a label naming a feature of the shared world model (no reference frame)
  kSelection,     ///< the six P/F of AssignMode, written as six arguments, one list on the wire
};

/// The physical quantity of a numeric argument, which bounds its magnitude. A finite number can
/// still be absurd (`Move (<0, 0, 1e308>, 0)` would make every time derived from it infinite):
/// each written number (a symbolic force's coefficient too) must satisfy |x| <= limit_of(q).
/// The limits (docs/command_language.md, "Magnitude limits") lie far beyond what a PUMA 560
/// workcell can do and keep whatever is computed from them finite.
enum class Quantity : std::uint8_t {
  kNone,                 ///< not a number (labels, words)
  kLength,               ///< m: displacements, coordinates, tolerances, sizes
  kAngle,                ///< rad: rotations (RPY), angular tolerances
  kSpeed,                ///< m/s
  kAngularSpeed,         ///< rad/s
  kAcceleration,         ///< m/s^2
  kAngularAcceleration,  ///< rad/s^2
  kForce,                ///< N (or the coefficient of a symbolic force)
  kTorque,               ///< N m
  kTime,                 ///< s
  kDirection,            ///< unitless: an axis the workcell normalises
};

struct QuantityLimit {
  double max_abs;    ///< the largest magnitude accepted
  const char* unit;  ///< for messages ("m", "rad", ""), as the construct tables write them
};
/// The limit of `quantity` (+infinity for kNone). Total over Quantity.
QuantityLimit limit_of(Quantity quantity);

struct SlotSpec {
  Slot slot;
  const char* name;  ///< for messages, e.g. "f", "tau", "<origin>"
  Quantity quantity = Quantity::kNone;  ///< of every number it holds
};

struct Signature {
  Op op;
  std::vector<std::vector<SlotSpec>> groups;  ///< one entry per ';'-separated group
  const char* summary;                         ///< e.g. "Slide (p)"
};

/// The signature of `op`. Total over Op.
const Signature& signature(Op op);

/// Number of P/F entries in an AssignMode selection.
inline constexpr std::size_t kSelectionSize = 6;
/// Elements of every vector argument (a 3-vector: force, torque, translation, rotation, ...).
inline constexpr std::size_t kVectorSize = 3;

/// The symbolic forces of App. B.5 / §8.3 (positive magnitudes in N, resolved by the workcell).
struct SymbolInfo {
  const char* name;
  const char* meaning;
};
const std::vector<SymbolInfo>& symbolic_forces();
bool is_symbolic_force(const std::string& name);

/// Predefined frame labels (App. B.5): KB (kinematic base) and WST (wrist, T6).
bool is_predefined_frame(const std::string& name);
inline constexpr const char* kBaseFrame = "KB";
inline constexpr const char* kWristFrame = "WST";

/// True for a valid identifier: [A-Za-z_][A-Za-z0-9_]* with inner dots allowed ("peg.face1").
bool is_identifier(const std::string& text);
/// True for vertex, edge and face (Pivot, Contact; App. B.3).
bool is_feature_type(const std::string& word);

/// Checks one argument against its slot (form, element count, finiteness, magnitude limits,
/// symbol names, label syntax). Returns "" when it conforms, else a message naming the construct
/// and argument.
std::string check_arg(Op op, const SlotSpec& spec, const Arg& arg);

/// Checks a whole command's shape (groups and every argument). Appends (pos, message) problems;
/// returns true when there were none.
struct ShapeProblem {
  SourcePos pos;
  std::string message;
};
bool check_shape(const Command& command, std::vector<ShapeProblem>& problems);

/// Edit-distance suggestion for an unknown construct name ("" when nothing is close).
std::string suggest_op(const std::string& name);

}  // namespace teleprog::lang
