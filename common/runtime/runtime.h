#pragma once
// Process-level glue shared by the executables: stop signals and locating shipped files.

#include <string>

namespace teleprog::runtime {

/// Installs SIGINT/SIGTERM handlers that only set a flag (async-signal-safe).
void install_stop_handlers();
/// True once SIGINT or SIGTERM arrived (or request_stop() was called).
bool stop_requested();
void request_stop();

/// Finds a file shipped with the project (e.g. "configs/dds/loopback.xml"). An absolute or
/// existing relative path is returned as is; otherwise it is looked up under $TELEPROG_ROOT, then
/// the source tree the executable was built from (<exe>/../..), then the current directory.
/// @throws std::runtime_error listing the places tried when it is nowhere.
std::string find_project_file(const std::string& relative_path);

/// Puts the calling thread (and every thread it creates afterwards, e.g. the DDS threads) under
/// SCHED_FIFO with `priority` (1-99), so timing holds when the machine is loaded. Returns false
/// (and changes nothing) when the system does not allow it; priority 0 does nothing.
bool try_realtime_priority(int priority);

/// Directory holding the running executable.
std::string executable_dir();

}  // namespace teleprog::runtime
