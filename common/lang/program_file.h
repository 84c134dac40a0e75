#pragma once
// Reading a teleprogram file (the command language, docs/command_language.md), as every
// executable that takes one does (`operator_station --program`, `remote_workcell --program`,
// `teleprog run --program`, `teleprog lang check`).

#include "common/lang/ast.h"
#include "common/lang/parser.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace teleprog::lang {

/// A program file that does not parse: every diagnostic, "FILE:LINE:COL: message".
class ProgramFileError : public std::runtime_error {
 public:
  ProgramFileError(const std::string& what, std::vector<Diagnostic> diagnostics)
      : std::runtime_error(what), diagnostics_(std::move(diagnostics)) {}
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// The most diagnostics a ProgramFileError's message lists (a binary file would give hundreds).
inline constexpr std::size_t kMaxListedDiagnostics = 10;

/// Reads and parses `path`. @throws std::runtime_error "PATH: cannot open file"; ProgramFileError
/// whose message holds the first kMaxListedDiagnostics diagnostics, one per line (and how many
/// more there are), when it does not parse.
Program load_program_file(const std::string& path);

}  // namespace teleprog::lang
