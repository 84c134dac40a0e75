#pragma once
// Parser of the command language text (grammar: docs/command_language.md). Never throws on bad
// input: every problem is returned as a Diagnostic with its line and column (both >= 1).

#include "common/lang/ast.h"

#include <string>
#include <string_view>
#include <vector>

namespace teleprog::lang {

struct ParseResult {
  Program program;                      ///< what parsed; commands with errors are left out
  std::vector<Diagnostic> diagnostics;  ///< syntax and argument-shape errors, in source order
  bool ok() const { return diagnostics.empty(); }
};

/// Parses a whole program. `file` is copied into the program and every diagnostic.
/// Commands get seq numbers from their stream (first_seq + index). At most kMaxDiagnostics
/// diagnostics are returned (the last one then says that parsing stopped).
ParseResult parse(std::string_view text, const std::string& file = "");

inline constexpr std::size_t kMaxDiagnostics = 100;

struct CommandParseResult {
  Command command;
  std::vector<Diagnostic> diagnostics;
  bool ok() const { return diagnostics.empty(); }
};

/// Parses exactly one command (e.g. "Slide (<0, 0.05, 0>)"), no Stream block; seq is 0.
CommandParseResult parse_command(std::string_view text);

}  // namespace teleprog::lang
