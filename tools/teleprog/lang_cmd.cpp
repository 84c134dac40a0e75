// `teleprog lang check FILE` and `teleprog lang fmt FILE` (docs/command_language.md).
//   check: prints "FILE:LINE:COL: message" for every syntax and semantic error on stdout and
//          exits 1, or exits 0 when the program is valid.
//   fmt:   prints the canonical form on stdout (exit 0); on syntax errors prints them on stderr
//          and exits 1.
// A file that is no teleprogram at all exits 2 with one message on stderr: unreadable, not text
// (a binary file), or holding no command (lang::check_program_text, lang::check_not_empty).
#include "tools/teleprog/command_registry.h"

#include "common/lang/parser.h"
#include "common/lang/printer.h"
#include "common/lang/program_file.h"
#include "common/lang/validator.h"

#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace {

bool not_a_program(const std::optional<teleprog::lang::Diagnostic>& d) {
  if (!d) return false;
  std::cerr << teleprog::lang::format(*d) << "\n";
  teleprog::cli::set_exit_code(2);
  return true;
}

bool read_file(const std::string& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::cerr << path << ": cannot open file\n";
    teleprog::cli::set_exit_code(2);
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  text = buffer.str();
  return !not_a_program(teleprog::lang::check_program_text(text, path));
}

void run_check(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) return;
  auto parsed = teleprog::lang::parse(text, path);
  if (parsed.ok() && not_a_program(teleprog::lang::check_not_empty(parsed.program, path))) return;
  // Semantic checks run once the program parses, so one typo does not cascade into others.
  auto diagnostics = parsed.ok() ? teleprog::lang::validate(parsed.program)
                                 : std::move(parsed.diagnostics);
  for (const auto& d : diagnostics) std::cout << teleprog::lang::format(d) << "\n";
  if (!diagnostics.empty()) teleprog::cli::set_exit_code(1);
}

void run_fmt(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) return;
  const auto parsed = teleprog::lang::parse(text, path);
  if (!parsed.ok()) {
    for (const auto& d : parsed.diagnostics) std::cerr << teleprog::lang::format(d) << "\n";
    teleprog::cli::set_exit_code(1);
    return;
  }
  if (not_a_program(teleprog::lang::check_not_empty(parsed.program, path))) return;
  std::cout << teleprog::lang::print(parsed.program);
}

const teleprog::cli::Registrar registrar("lang", [](CLI::App& app) {
  auto* lang = app.add_subcommand("lang", "symbolic command language (seed App. B): check, fmt");
  lang->require_subcommand(1);

  auto check_file = std::make_shared<std::string>();
  auto* check = lang->add_subcommand(
      "check", "report every syntax and semantic error as FILE:LINE:COL: message (exit 1)");
  check->add_option("FILE", *check_file, "command program (.tp)")->required();
  check->callback([check_file] { run_check(*check_file); });

  auto fmt_file = std::make_shared<std::string>();
  auto* fmt = lang->add_subcommand("fmt", "print the canonical form of a command program");
  fmt->add_option("FILE", *fmt_file, "command program (.tp)")->required();
  fmt->callback([fmt_file] { run_fmt(*fmt_file); });
});

}  // namespace
