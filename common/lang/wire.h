#pragma once
// The wire mapping: AST <-> transport::WireCommand / CommandStream, the generic form the codec
// and the reliable protocol carry (the dds adapter maps it onto one IDL struct per construct of
// idl/teleprog.idl, idl/dds/convert_command.cpp). Lossless: from_wire(to_wire(c)) is
// equivalent(…) to c. Comments and source positions are text-only and are not sent.
//
// Argument forms map to CommandArg kinds: scalar -> kScalar (also the zero-vector shorthand 0),
// vector -> kVector, label -> kLabel (text, frame), word -> kWord, the AssignMode selection ->
// kList with text "P,P,F,F,P,P". Symbolic forces stay symbolic: Scalar{coef, symbol}.
// `groups` is empty for constructs with one group, else the argument count of every group.

#include "common/lang/ast.h"
#include "common/transport/messages.h"

#include <optional>
#include <string>
#include <vector>

namespace teleprog::lang {

/// A decoded value or the reason it could not be decoded.
template <typename T>
struct Decoded {
  std::optional<T> value;
  std::string error;  ///< "" when value is set
  bool ok() const { return value.has_value(); }
};

/// Bounds of the wire form (defined once, in common/transport/messages.h).
inline constexpr std::size_t kWireMaxArgs = transport::kMaxArgsPerCommand;
inline constexpr std::size_t kWireMaxScalars = transport::kMaxScalarsPerArg;
inline constexpr std::size_t kWireMaxGroups = transport::kMaxGroupsPerCommand;
inline constexpr std::size_t kWireMaxCommands = transport::kMaxCommandsPerMessage;

/// Precondition: a shape-valid command (as parse or from_wire produce); seq is copied.
transport::WireCommand to_wire(const Command& command);
/// Never throws on malformed input: unknown op or kind, wrong groups, wrong forms, non-finite
/// numbers, unknown symbols, invalid label text, IDL bounds exceeded -> error.
Decoded<Command> from_wire(const transport::WireCommand& wire);

/// A stream as one CommandStream message (header left default; closes_stream = true).
/// Throws std::length_error if it holds more than kWireMaxCommands commands.
transport::CommandStream to_wire(const Stream& stream);
/// Checks every command and that command i has seq first_seq + i.
Decoded<Stream> from_wire(const transport::CommandStream& wire);

}  // namespace teleprog::lang
