#include "common/runtime/runtime.h"

#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace teleprog::runtime {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int /*signal*/) { g_stop.store(true); }
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() { return g_stop.load(); }
void request_stop() { g_stop.store(true); }

bool try_realtime_priority(int priority) {
  if (priority <= 0) return false;
  sched_param param{};
  param.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
}

std::string executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string find_project_file(const std::string& relative_path) {
  namespace fs = std::filesystem;
  const fs::path given(relative_path);
  if (given.is_absolute() || fs::exists(given)) return given.string();
  std::string tried;
  auto attempt = [&](const fs::path& root) -> std::string {
    const fs::path candidate = root / given;
    tried += "\n  " + candidate.string();
    return fs::exists(candidate) ? fs::weakly_canonical(candidate).string() : std::string();
  };
  if (const char* root = std::getenv("TELEPROG_ROOT")) {
    if (auto found = attempt(root); !found.empty()) return found;
  }
  // build/bin/<exe> -> source root two levels up.
  if (auto found = attempt(fs::path(executable_dir()) / ".." / ".."); !found.empty()) return found;
#ifdef TELEPROG_SOURCE_DIR
  if (auto found = attempt(TELEPROG_SOURCE_DIR); !found.empty()) return found;
#endif
  if (auto found = attempt(fs::current_path()); !found.empty()) return found;
  throw std::runtime_error("cannot find '" + relative_path + "'; tried:" + tried);
}

}  // namespace teleprog::runtime
