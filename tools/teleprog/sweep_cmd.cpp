// teleprog sweep --config configs/experiments/NAME.yaml --out DIR [--jobs N] [--shard K/N] [--run-timeout S]
// teleprog sweep merge DIR... --out DIR
// teleprog sweep plot DIR [--figures FIGDIR]
// (docs/experiments.md; the logic is tools/sweep)
#include "common/log/log.h"
#include "common/runtime/runtime.h"
#include "common/runtime/cli.h"
#include "tools/sweep/sweep.h"
#include "tools/teleprog/command_registry.h"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <thread>

namespace {

struct SweepArgs {
  teleprog::sweep::SweepOptions options;
  std::string shard = "1/1";
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  std::string plot_dir, plot_out;
};

int default_jobs() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency())); }

void run(SweepArgs& a) {
  if (a.options.config.empty() || a.options.out_dir.empty()) throw std::invalid_argument("sweep: --config and --out are required");
  teleprog::sweep::parse_shard(a.shard, a.options.shard, a.options.shards);
  a.options.terminal = ::isatty(STDERR_FILENO) != 0;
  teleprog::log::set_level("warn");  // the runs' logs go to DIR/logs
  const auto s = teleprog::sweep::run_sweep(a.options, std::cerr);
  std::printf("%zu runs in this shard: %zu already done, %zu run, %zu not successful; results in %s/results.csv\n",
              s.points, s.skipped, s.ran, s.failed, a.options.out_dir.c_str());
}

void plot(const SweepArgs& a) {
  const std::string script = teleprog::runtime::find_project_file("tools/sweep/plot_sweep.py");
  // Debian's interpreter, where python3-matplotlib is (scripts/packages.txt).
  const std::string python = ::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  const auto config = teleprog::sweep::load_sweep_config(a.plot_dir + "/sweep.yaml");
  if (config.plots.empty()) throw std::invalid_argument(a.plot_dir + "/sweep.yaml: names no plots: (fig1, fig3, ratio, worked)");
  std::string plots;
  for (const auto& p : config.plots) plots += (plots.empty() ? "" : ",") + p;
  std::string cmd = python + " '" + script + "' '" + a.plot_dir + "' --plots " + plots;
  if (!a.plot_out.empty()) cmd += " --figures '" + a.plot_out + "'";
  const int status = std::system(cmd.c_str());
  teleprog::cli::set_exit_code(status == 0 ? 0 : 1);
}

teleprog::cli::Registrar reg("sweep", [](CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  auto* sweep = app.add_subcommand("sweep", "Delay-sweep experiments: a grid of runs in parallel into DIR/results.csv");
  sweep->add_option("--config", args->options.config, "Sweep config (configs/experiments/*.yaml)");
  sweep->add_option("--out", args->options.out_dir, "Output folder DIR (resumes what it already holds)");
  sweep->add_option("--jobs", args->options.jobs, "Runs at once (default: the cores)")->check(teleprog::runtime::positive_number());
  args->options.jobs = default_jobs();
  sweep->add_option("--shard", args->shard, "Run the K-th of N interleaved slices of the grid (K/N)");
  sweep->add_option("--run-timeout", args->options.run_timeout_s, "Kill a run after this long, wall clock [s] (0: never)")
      ->check(teleprog::runtime::non_negative_number());
  auto* merge = sweep->add_subcommand("merge", "Join sweep folders (shards) into one");
  merge->add_option("dirs", args->merge_dirs, "Sweep folders")->required();
  merge->add_option("--out", args->merge_out, "The joined folder")->required();
  auto* plots = sweep->add_subcommand("plot", "Plot a sweep folder's results (python3-matplotlib): PNG and SVG");
  plots->add_option("dir", args->plot_dir, "Sweep folder")->required();
  plots->add_option("--figures", args->plot_out, "Where the figures go (default DIR/plots)");
  merge->callback([args] { teleprog::sweep::merge_sweeps(args->merge_dirs, args->merge_out); });
  plots->callback([args] { plot(*args); });
  sweep->callback([args, sweep] {
    if (sweep->get_subcommands().empty()) run(*args);
  });
});

}  // namespace
