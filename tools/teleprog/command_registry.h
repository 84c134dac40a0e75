#pragma once
// Subcommands of the `teleprog` launcher register themselves from their own <area>_cmd.cpp:
//   static teleprog::cli::Registrar reg("robot", [](CLI::App& app) { ... });
// Each registered function adds one subcommand to the app (and its callbacks set the exit code
// through cli::set_exit_code).

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace teleprog::cli {

using RegisterFn = std::function<void(CLI::App&)>;

struct Entry {
  std::string name;
  RegisterFn fn;
};

std::vector<Entry>& registry();
void set_exit_code(int code);
int exit_code();

struct Registrar {
  Registrar(std::string name, RegisterFn fn) { registry().push_back({std::move(name), std::move(fn)}); }
};

}  // namespace teleprog::cli
