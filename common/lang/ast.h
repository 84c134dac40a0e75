#pragma once
// The abstract syntax of the symbolic command language (seed §8, Appendix B). One AST shared by
// the operator station (which prints and sends it) and the remote workcell (which receives,
// validates and interprets it). The grammar is in docs/command_language.md.
//
// Every argument keeps the *form* it was written in (a vector literal, the zero shorthand `0`,
// a label reference), so text -> AST -> text and AST -> wire -> AST are lossless.

#include <cstdint>
#include <string>
#include <vector>

namespace teleprog::lang {

/// A position in source text: 1-based line and column (columns count UTF-8 code points).
/// {0, 0} means "not from text" (e.g. a command decoded from the wire).
struct SourcePos {
  int line = 0;
  int col = 0;
};

/// One problem found in a program. `file` may be empty (then formatted without it).
struct Diagnostic {
  std::string file;
  SourcePos pos;
  std::string message;
};

/// "FILE:LINE:COL: message" (or "LINE:COL: message" without a file name).
std::string format(const Diagnostic& diagnostic);

/// A scalar that may stay symbolic (App. B.5): value = coef * symbol, or coef when symbol is
/// empty. "-F_slide" is {-1, "F_slide"}; "0.04*F_stick" is {0.04, "F_stick"}; "0.3" is {0.3, ""}.
struct Scalar {
  double coef = 0.0;
  std::string symbol;
};

/// Every construct of Appendix B, plus the extensions documented in docs/command_language.md
/// (Contact, FreeSpace, Tolerance, Insert).
enum class Op : std::uint8_t {
  // B.1 task frame management
  kLabelVector,
  kLabelNormal,
  kLabelContactPt,
  kTrackContactPt,
  kCreateFrame,
  kAssignFrame,
  // B.2 force control
  kAssignMode,
  kForce,
  kVelocity,
  kTime,
  kGuardPosition,
  kGuardForce,
  kGuardAcceleration,
  // B.3 motion
  kMove,
  kSlide,
  kPivot,
  // B.4 effector
  kGrasp,
  kRelease,
  // extensions: declared contact state, stated tolerances (B.5), high-level procedures (§8)
  kContact,
  kFreeSpace,
  kTolerance,
  kInsert,
};
inline constexpr int kOpCount = static_cast<int>(Op::kInsert) + 1;

/// The construct's name as written ("Slide"). Total over Op.
const char* op_name(Op op);
/// The Op with that exact (case-sensitive) name; false when there is none.
bool op_from_name(const std::string& name, Op& op);

/// One argument, in the form it was written. The construct's signature (signature.h) says which
/// forms each argument position admits.
struct Arg {
  enum class Form : std::uint8_t {
    kScalar,  ///< scalars[0]; in a vector position only the number 0 (zero-vector shorthand)
    kVector,  ///< <a, b, c>: scalars[0..3)
    kLabel,   ///< text = label, frame = reference frame label or "" (written text:frame)
    kWord,    ///< text = keyword (vertex, edge, face)
    kList,    ///< words, e.g. the selection (P, P, F, F, P, P)
  };
  Form form = Form::kScalar;
  std::vector<Scalar> scalars;
  std::string text;
  std::string frame;
  std::vector<std::string> words;
  SourcePos pos;
};

/// One command. `groups` holds the number of arguments in each ';'-separated group, always
/// filled (one entry per group of the construct's signature; `Release ()` has {0}).
struct Command {
  Op op = Op::kRelease;
  std::vector<Arg> args;
  std::vector<std::uint32_t> groups;
  std::uint64_t seq = 0;  ///< global command sequence number (from the enclosing stream)
  SourcePos pos;          ///< position of the construct name
  std::vector<std::string> comments_before;  ///< full-line comments above it (text after '#')
  std::string trailing_comment;              ///< comment on the same line (text after '#')
  bool has_trailing_comment = false;
};

/// In the comment lists below: a blank line separating comment blocks (a comment's text never
/// contains a newline, so this entry is unambiguous).
inline constexpr const char* kBlankLine = "\n";

/// A command stream (seed §8): `Stream ID seq FIRST { ... }`. Command i has seq first_seq + i.
struct Stream {
  std::uint64_t id = 1;
  std::uint64_t first_seq = 1;
  bool implicit = false;  ///< true for a program written without any Stream block
  std::vector<Command> commands;
  SourcePos pos;
  SourcePos end_pos;                          ///< position of the closing '}'
  std::vector<std::string> comments_before;   ///< comments above `Stream`
  std::vector<std::string> comments_at_end;   ///< comments between the last command and '}'
};

/// A program: either one implicit stream (id 1, seq from 1) or explicit Stream blocks.
struct Program {
  std::string file;
  std::vector<Stream> streams;
  std::vector<std::string> trailing_comments;  ///< comments after the last stream
};

/// True when the two commands mean the same: op, arguments (forms, values bit for bit, texts),
/// groups and seq. Positions and comments are ignored; for streams also `implicit` (how the
/// stream was written, which the wire does not carry).
bool equivalent(const Command& a, const Command& b);
bool equivalent(const Stream& a, const Stream& b);
bool equivalent(const Program& a, const Program& b);

}  // namespace teleprog::lang
