#include "common/lang/program_file.h"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace teleprog::lang {
namespace {

/// Length of the UTF-8 sequence at text[i], 0 when it is not one.
std::size_t utf8_length(std::string_view text, std::size_t i) {
  const auto b = static_cast<unsigned char>(text[i]);
  const std::size_t n = b < 0x80 ? 1 : (b >= 0xC2 && b < 0xE0) ? 2 : (b >= 0xE0 && b < 0xF0) ? 3
                                                           : (b >= 0xF0 && b < 0xF5) ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
  }
  return n;
}

bool allowed_control(unsigned char b) { return b == '\t' || b == '\n' || b == '\r' || b == '\f'; }

}  // namespace

std::optional<Diagnostic> check_program_text(std::string_view text, const std::string& file) {
  SourcePos pos{1, 1};
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const std::size_t n = utf8_length(text, i);
    if (n == 0 || (b < 0x20 && !allowed_control(b)) || b == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(b));
      return Diagnostic{file, pos,
                        std::string("not a text file: byte ") + hex + " at offset " + std::to_string(i) +
                            " (a teleprogram is UTF-8 text, docs/command_language.md)"};
    }
    if (b == '\n') {
      ++pos.line;
      pos.col = 1;
    } else {
      ++pos.col;
    }
    i += n;
  }
  return std::nullopt;
}

std::optional<Diagnostic> check_not_empty(const Program& program, const std::string& file) {
  for (const auto& stream : program.streams) {
    if (!stream.commands.empty()) return std::nullopt;
  }
  return Diagnostic{file, SourcePos{1, 1}, "no commands: the teleprogram is empty"};
}

Program load_program_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (auto d = check_program_text(text, path)) throw ProgramFileError(format(*d), {*d});
  ParseResult parsed = parse(text, path);
  if (parsed.ok()) {
    if (auto d = check_not_empty(parsed.program, path)) throw ProgramFileError(format(*d), {*d});
    return std::move(parsed.program);
  }
  std::string what;
  const std::size_t n = parsed.diagnostics.size();
  for (std::size_t i = 0; i < n && i < kMaxListedDiagnostics; ++i) {
    if (i > 0) what += "\n";
    what += format(parsed.diagnostics[i]);
  }
  if (n > kMaxListedDiagnostics) what += "\n" + path + ": " + std::to_string(n - kMaxListedDiagnostics) + " more errors";
  throw ProgramFileError(what, std::move(parsed.diagnostics));
}

}  // namespace teleprog::lang
