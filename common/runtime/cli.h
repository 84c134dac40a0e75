#pragma once
// Command-line handling every executable shares (CLI11; include from main files only: CLI11 costs
// ~11 s of compile time per translation unit). Bad flags exit with the project's status for bad
// input, 2, never CLI11's own codes.

#include "common/runtime/process.h"

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

namespace teleprog::runtime {

// Validators for numeric flags. CLI11 2.1's PositiveNumber and NonNegativeNumber let "nan" and
// "inf" through, and an unsigned option reads "-1" as 2^64 - 1: every numeric flag of the
// project uses these instead.
namespace detail {
inline std::string check_number(const std::string& text, const char* expected, bool (*ok)(double)) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  const bool parsed = !text.empty() && end == text.c_str() + text.size() && errno == 0;
  if (parsed && std::isfinite(value) && ok(value)) return "";
  return std::string("expected ") + expected + ", got '" + text + "'";
}
}  // namespace detail

/// Any finite number.
inline CLI::Validator finite_number() {
  return CLI::Validator([](std::string& t) { return detail::check_number(t, "a finite number", [](double) { return true; }); },
                        "FINITE");
}
/// A finite number > 0.
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& t) { return detail::check_number(t, "a finite number > 0", [](double v) { return v > 0; }); },
      "POSITIVE");
}
/// A finite number >= 0.
inline CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& t) { return detail::check_number(t, "a finite number >= 0", [](double v) { return v >= 0; }); },
      "NONNEGATIVE");
}
/// A non-negative decimal integer that fits 64 bits (e.g. a seed).
inline CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& t) -> std::string {
        const bool digits = !t.empty() && t.size() <= 20 && t.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) std::strtoull(t.c_str(), nullptr, 10);
        if (digits && errno == 0) return "";
        return "expected a non-negative integer below 2^64, got '" + t + "'";
      },
      "UINT");
}

/// Which of the shared flags an executable takes.
enum ProcessFlags : unsigned {
  kDomainFlag = 1u << 0,        ///< --domain (the sites; the emulator has two)
  kDdsFlags = 1u << 1,          ///< --dds-profile
  kLogFlags = 1u << 2,          ///< --log-level, --rt-priority
  kDurationFlag = 1u << 3,      ///< --duration
  kPeerTimeoutFlag = 1u << 4,   ///< --peer-timeout
  kReceivedCsvFlag = 1u << 5,   ///< --received-csv
  kSecurityFlag = 1u << 6,      ///< --security
  kSiteFlags = 0x7Fu,           ///< all of them
};

inline void add_process_flags(CLI::App& app, ProcessOptions& o, unsigned flags) {
  if (flags & kDomainFlag) app.add_option("--domain", o.domain, "DDS domain of this site")->check(CLI::Range(0, 232));
  if (flags & kDdsFlags) app.add_option("--dds-profile", o.dds_profile, "Fast DDS XML profiles (default: loopback only)");
  if (flags & kLogFlags) {
    app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical, off")
        ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
    app.add_option("--rt-priority", o.rt_priority, "Run under SCHED_FIFO with this priority (1-99; 0: normal scheduling)")
        ->check(CLI::Range(0, 99));
  }
  if (flags & kDurationFlag) {
    app.add_option("--duration", o.duration_s, "Stop after this many seconds (0: when done or stopped)")
        ->check(non_negative_number());
  }
  if (flags & kPeerTimeoutFlag) {
    app.add_option("--peer-timeout", o.peer_timeout_s, "Give up waiting for the other processes after this long [s]")
        ->check(positive_number());
  }
  if (flags & kReceivedCsvFlag) {
    app.add_option("--received-csv", o.received_csv, "Write every received message (topic, seq, times) here");
  }
  // --- DDS Security (issue 19 item 5) ---
  if (flags & kSecurityFlag) {
    app.add_option("--security", o.security_dir,
                   "DDS Security: authenticate, access-control and encrypt with the credentials in this "
                   "directory (configs/security/README.md; scripts/make-certs DIR makes a test set)")
        ->check(CLI::ExistingDirectory);
  }
}

/// Parses argv. Returns the exit status when the process must stop now: 0 after --help, 2 after a
/// bad flag (CLI11 prints which and why); nullopt when parsed.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
}

}  // namespace teleprog::runtime
