// teleprog soak [--commands N] [--link PROFILE] [--seed S] [--exec-log FILE] [--write-program FILE]
//   Thousands of commands in one process over a faulty link (tools/run/soak.h); prints the figures
//   (executed once / twice / lost by the workcell's execution log, retransmissions, bytes,
//   resident memory as it went). Exit status 0 when every command was executed exactly once.
//   --write-program only writes the soak's teleprogram (for a distributed soak with teleprog run).
#include "common/runtime/cli.h"
#include "tools/run/soak.h"
#include "tools/teleprog/command_registry.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <memory>

namespace {

teleprog::cli::Registrar reg("soak", [](CLI::App& app) {
  auto o = std::make_shared<teleprog::run::SoakOptions>();
  auto* soak = app.add_subcommand("soak", "Thousands of commands over a faulty link, checked on the workcell's log");
  soak->add_option("--commands", o->commands, "Commands to send (whole streams of four)")->check(teleprog::runtime::positive_number());
  soak->add_option("--link", o->link, "Link profile YAML");
  soak->add_option("--seed", o->seed, "Seed of the link's draws");
  soak->add_option("--exec-log", o->execution_log, "Keep the workcell's execution log here");
  soak->add_option("--max-time", o->max_time_s, "Mission-time limit [s]")->check(teleprog::runtime::positive_number());
  auto program_out = std::make_shared<std::string>();
  soak->add_option("--write-program", *program_out, "Only write the soak's teleprogram to this file");
  soak->callback([o, program_out] {
    if (!program_out->empty()) {
      std::ofstream out(*program_out);
      out << teleprog::run::soak_program(o->commands);
      if (!out) {
        std::fprintf(stderr, "teleprog soak: cannot write %s\n", program_out->c_str());
        teleprog::cli::set_exit_code(2);
      }
      return;
    }
    const teleprog::run::SoakResult r = teleprog::run::run_soak(*o);
    std::printf("soak: %zu commands over %s (seed %llu): %zu executed once, %zu twice, %zu lost; station %s\n",
                r.commands, o->link.c_str(), static_cast<unsigned long long>(o->seed), r.executed_once,
                r.executed_twice, r.lost, r.station_done ? "done" : "NOT done");
    std::printf("  mission time %.0f s, wall %.1f s; %llu retransmissions, uplink %llu B for %llu B of distinct "
                "streams (%.2fx), %llu statuses inferred\n",
                r.mission_time_s, r.wall_time_s, static_cast<unsigned long long>(r.retransmissions),
                static_cast<unsigned long long>(r.uplink_bytes), static_cast<unsigned long long>(r.stream_bytes),
                r.stream_bytes > 0 ? static_cast<double>(r.uplink_bytes) / static_cast<double>(r.stream_bytes) : 0.0,
                static_cast<unsigned long long>(r.statuses_inferred));
    for (const auto& s : r.samples) {
      std::printf("  t %7.0f s: %6zu commands done, VmRSS %6zu kB\n", s.t_s, s.commands_done, s.rss_kb);
    }
    teleprog::cli::set_exit_code(r.ok() ? 0 : 1);
  });
});

}  // namespace
