// teleprog run --scenario S --link PROFILE [--program P.tp] [--policy teleprogramming|move-and-wait]
//              [--mode distributed|in-process] [--seed N] --report R.json [--commands-out C.txt]
//              [--log-level debug]
#include "common/log/log.h"
#include "tools/run/run.h"
#include "tools/teleprog/command_registry.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

namespace {

struct RunArgs {
  teleprog::run::RunOptions options;
  std::string report;
  std::string log_level = "info";
};

teleprog::cli::Registrar reg("run", [](CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "Run a scenario's teleprogram end to end and write its report");
  run->add_option("--scenario", args->options.scenario, "Scenario YAML")->required();
  run->add_option("--link", args->options.link, "Link profile YAML")->required();
  run->add_option("--program", args->options.program, "Teleprogram (default: the scenario's program:)");
  run->add_option("--policy", args->options.policy, "teleprogramming or move-and-wait")
      ->check(CLI::IsMember({"teleprogramming", "move-and-wait"}));
  run->add_option("--mode", args->options.mode, "in-process (simulated clock) or distributed")
      ->check(CLI::IsMember({"in-process", "distributed"}));
  run->add_option("--seed", args->options.seed, "Seed of the link's draws (and recorded)");
  run->add_option("--report", args->report, "Report JSON (docs/report_schema.md)")->required();
  run->add_option("--commands-out", args->options.commands_out, "Text of every uplinked stream");
  run->add_option("--max-time", args->options.max_time_s, "Mission-time limit [s]")
      ->check(CLI::PositiveNumber);
  run->add_option("--watchdog", args->options.watchdog_s,
                  "The workcell holds the robot after this many seconds without the station (0: off); "
                  "the station pings every quarter of it")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--exec-log", args->options.execution_log, "The workcell's execution log (appended)");
  run->add_option("--domain", args->options.domain_a, "Distributed: DDS domain A (B = A + 1)")
      ->check(CLI::Range(0, 231));
  run->add_option("--log-level", args->log_level,
                  "trace, debug (in-process live runs: every contact change and rollback), info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  run->callback([args] {
    teleprog::log::set_level(args->log_level);
    const auto report = teleprog::run::run_scenario(args->options);
    teleprog::station::write_report(args->report, report);
    std::fputs(teleprog::station::summary_text(report).c_str(), stdout);
    std::printf("  report: %s\n", args->report.c_str());
    teleprog::cli::set_exit_code(report.summary.success ? 0 : 1);
  });
});

}  // namespace
