// teleprog run --scenario S --link PROFILE [--delay TAU] [--program P.tp] [--policy teleprogramming|move-and-wait]
//              [--mode distributed|in-process] [--seed N] [--report R.json] [--commands-out C.txt]
//              [--max-recoveries N] [--fault-probability P [--fault-seed N]] [--jump-idle] [--log-level debug]
//              [--security DIR] [--ui [--ui-port N] [--ui-address A] [--ui-token T]
//              [--operator auto|human|scripted] [--input browser|spacemouse]]
#include "common/log/log.h"
#include "common/runtime/cli.h"
#include "tools/run/run.h"
#include "operator_station/ui/ui_flags.h"
#include "tools/teleprog/command_registry.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

namespace {

struct RunArgs {
  teleprog::run::RunOptions options;
  std::optional<double> fault_probability;
  std::uint64_t fault_seed = 1;
  std::string report;
  std::string log_level = "info";
};


teleprog::cli::Registrar reg("run", [](CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "Run a scenario's teleprogram end to end and write its report");
  run->add_option("--scenario", args->options.scenario, "Scenario YAML")->required();
  run->add_option("--link", args->options.link, "Link profile YAML")->required();
  run->add_option("--program", args->options.program, "Teleprogram (default: the scenario's program:)");
  run->add_option("--delay", args->options.delay_s, "In-process: replace the link's one-way delay, both ways [s]")
      ->check(teleprog::runtime::non_negative_number());
  run->add_option("--policy", args->options.policy, "teleprogramming or move-and-wait")
      ->check(CLI::IsMember({"teleprogramming", "move-and-wait"}));
  run->add_option("--mode", args->options.mode, "in-process (simulated clock) or distributed")
      ->check(CLI::IsMember({"in-process", "distributed"}));
  run->add_option("--seed", args->options.seed, "Seed of the link's draws (and recorded)")
      ->check(teleprog::runtime::non_negative_integer());
  run->add_option("--report", args->report, "Write the report JSON here (docs/report_schema.md)");
  run->add_option("--commands-out", args->options.commands_out, "Text of every uplinked stream");
  run->add_option("--max-time", args->options.max_time_s, "Mission-time limit [s]")
      ->check(teleprog::runtime::positive_number());
  run->add_option("--max-recoveries", args->options.max_recoveries,
                  "Remote errors a live session recovers before it gives up (default 3)")
      ->check(teleprog::runtime::non_negative_integer());
  run->add_option("--fault-probability", args->fault_probability,
                  "In-process: inject an error into each motion with this probability (replaces workcell.faults)")
      ->check(teleprog::runtime::finite_number() & CLI::Range(0.0, 1.0));
  run->add_option("--fault-seed", args->fault_seed, "Seed of the injected errors")
      ->check(teleprog::runtime::non_negative_integer());
  run->add_flag("--jump-idle", args->options.jump_idle,
                "In-process: jump the simulated clock over idle time (docs/experiments.md)");
  run->add_option("--watchdog", args->options.watchdog_s,
                  "The workcell holds the robot after this many seconds without the station (0: off); "
                  "the station pings every quarter of it")
      ->check(teleprog::runtime::non_negative_number());
  run->add_option("--exec-log", args->options.execution_log, "The workcell's execution log (appended)");
  run->add_option("--domain", args->options.domain_a, "Distributed: DDS domain A (B = A + 1)")
      ->check(CLI::Range(0, 231));
  run->add_option("--log-level", args->log_level,
                  "trace, debug (in-process live runs: every contact change and rollback), info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  // --- DDS Security (issue 19 item 5) ---
  run->add_option("--security", args->options.security_dir,
                  "Distributed: DDS Security credentials for all three processes (scripts/make-certs DIR)")
      ->check(CLI::ExistingDirectory);
  teleprog::ui::add_ui_flags(*run, args->options.ui);  // the browser display (issue 17)
  run->callback([args, run] {
    teleprog::log::set_level(args->log_level);
    if (args->options.ui.enabled && run->count("--max-time") == 0) args->options.max_time_s = 3600;  // a person
    args->options.on_ui_ready = [](const std::string& url) {
      std::printf("the station's display: open %s in a browser\n", url.c_str());
      std::fflush(stdout);
    };
    if (args->fault_probability) {
      args->options.faults = teleprog::scenario::FaultParams{};
      args->options.faults->probability = *args->fault_probability;
      args->options.faults->seed = args->fault_seed;
    }
    const auto report = teleprog::run::run_scenario(args->options);
    std::fputs(teleprog::station::summary_text(report).c_str(), stdout);
    if (!args->report.empty()) {
      teleprog::station::write_report(args->report, report);
      std::printf("  report: %s\n", args->report.c_str());
    }
    teleprog::cli::set_exit_code(report.summary.success ? 0 : 1);
  });
});

}  // namespace
