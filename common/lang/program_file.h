#pragma once
// Reading a teleprogram file (the command language, docs/command_language.md), as every
// executable that takes one does (`operator_station --program`, `remote_workcell --program`,
// `teleprog run --program`, `teleprog lang check`).

#include "common/lang/ast.h"
#include "common/lang/parser.h"

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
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

/// The most diagnostics a ProgramFileError's message lists (a text file of another kind would
/// give hundreds).
inline constexpr std::size_t kMaxListedDiagnostics = 10;

/// Why `text` cannot be a teleprogram at all, before parsing it: it is not UTF-8 text (a NUL or
/// another control byte than tab, line feed, carriage return or form feed, or a byte that is
/// not UTF-8), e.g. a binary file given by mistake. One diagnostic at the first such byte
/// ("not a text file: byte 0x00 ..."); nullopt for text.
std::optional<Diagnostic> check_program_text(std::string_view text, const std::string& file);

/// One diagnostic when a parsed program holds no command at all (an empty file, only comments,
/// empty Stream blocks): there is nothing to send or run. nullopt otherwise.
std::optional<Diagnostic> check_not_empty(const Program& program, const std::string& file);

/// Reads and parses `path`. @throws std::runtime_error "PATH: cannot open file"; ProgramFileError
/// with one diagnostic for a file that is not text or holds no command (check_program_text,
/// check_not_empty); ProgramFileError whose message holds the first kMaxListedDiagnostics
/// diagnostics, one per line (and how many more there are), when it does not parse.
Program load_program_file(const std::string& path);

}  // namespace teleprog::lang
