#pragma once
// What every executable of the project sets up the same way (operator_station, remote_workcell,
// link_emulator): the flags they share, logging, stop signals and real-time priority. The flags
// are registered by cli.h (CLI11, included by main files only).
//
//   auto process = runtime::ProcessOptions::on_domain(10);
//   runtime::add_process_flags(app, process, runtime::kSiteFlags);   // cli.h
//   if (auto rc = runtime::parse_command_line(app, argc, argv)) return *rc;
//   runtime::start_process("station", process);

#include <string>

namespace teleprog::runtime {

struct ProcessOptions {
  int domain = 0;                                    ///< the DDS domain of the process's site
  std::string dds_profile = "configs/dds/loopback.xml";  ///< Fast DDS XML profiles (loopback only)
  std::string log_level = "info";                    ///< trace, debug, info, warn, error, critical, off
  int rt_priority = 0;                               ///< SCHED_FIFO priority 1-99 (0: normal)
  double duration_s = 0;                             ///< stop after this long (0: when done or signalled)
  double peer_timeout_s = 30;                        ///< how long to wait for the other processes
  std::string received_csv;                          ///< every received message, one CSV row each
  /// DDS Security credentials (idl/dds/security.h; scripts/make-certs makes a test set): "" for
  /// plain DDS.
  std::string security_dir;

  /// The defaults, on `domain_id`.
  static ProcessOptions on_domain(int domain_id) {
    ProcessOptions o;
    o.domain = domain_id;
    return o;
  }
};

/// Names the process in its log lines (`component`), sets the log level, installs the stop
/// handlers (SIGINT, SIGTERM) and asks for the real-time priority (a warning when refused).
/// @throws std::invalid_argument naming an unknown log level.
void start_process(const std::string& component, const ProcessOptions& options);

/// True once `options.duration_s` (> 0) has passed since start_s, or a stop was requested.
bool should_stop(const ProcessOptions& options, double start_s, double now_s);

}  // namespace teleprog::runtime
