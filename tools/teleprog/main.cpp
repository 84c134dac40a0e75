// teleprog: the launcher. Subcommands: robot, world, lang, run (each from its *_cmd.cpp).
#include "tools/teleprog/command_registry.h"

#include "common/config/config.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <iostream>

namespace teleprog::cli {
std::vector<Entry>& registry() {
  static std::vector<Entry> entries;
  return entries;
}
namespace {
int g_exit_code = 0;
}
void set_exit_code(int code) { g_exit_code = code; }
int exit_code() { return g_exit_code; }
}  // namespace teleprog::cli

int main(int argc, char** argv) {
  CLI::App app{"teleprog: teleprogramming tools (robot kinematics, world checks, command "
               "language, scenario runs)"};
  app.require_subcommand(1);
  auto& entries = teleprog::cli::registry();
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& entry : entries) entry.fn(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const teleprog::config::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return teleprog::cli::exit_code();
}
