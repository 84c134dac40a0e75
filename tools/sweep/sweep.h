#pragma once
// `teleprog sweep` (docs/experiments.md): runs the grid of a sweep config (sweep_config.h) in
// process, in parallel over the cores (pool.h: one process per run), and writes DIR/results.csv
// (results.h) with one row per run as it finishes; runs already in the file are skipped, so an
// interrupted sweep resumes where it stopped. `--shard K/N` runs the K-th of N interleaved slices
// (grid points K-1, K-1+N, ...) for grids bigger than one machine; `merge` joins the folders of
// the shards into one, the same file as the whole grid run in one folder.
//
// DIR holds: results.csv; sweep.yaml (the config, for `teleprog sweep plot`); marks.csv (the
// delays the plots mark); tasks/ (the generated tasks' scenarios, which `teleprog run` takes as
// they are); logs/ (the output of runs that did not succeed).
//
//   sweep::SweepOptions o{"configs/experiments/fig1.yaml", "out/fig1"};
//   o.jobs = 2;
//   const sweep::SweepSummary s = sweep::run_sweep(o, std::cerr);

#include "tools/sweep/results.h"
#include "tools/sweep/sweep_config.h"

#include <ostream>
#include <string>
#include <vector>

namespace teleprog::sweep {

struct SweepOptions {
  std::string config;    ///< the sweep config file
  std::string out_dir;   ///< DIR
  int jobs = 1;          ///< runs at once
  int shard = 1;         ///< K of --shard K/N
  int shards = 1;        ///< N
  double run_timeout_s = 0;  ///< wall-clock limit per run (0: none)
  bool terminal = false;     ///< draw a progress bar (else plain lines)
};

struct SweepSummary {
  std::size_t points = 0;   ///< in this shard
  std::size_t skipped = 0;  ///< already in results.csv
  std::size_t ran = 0;
  std::size_t failed = 0;   ///< ran but unsuccessful (a failed task, an error, a crash)
};

/// Parses "K/N" (1 <= K <= N). @throws std::invalid_argument naming the text otherwise.
void parse_shard(const std::string& text, int& shard, int& shards);

/// Runs the sweep. @throws config::Error for a bad config (FILE:LINE:COL: field: message);
/// std::runtime_error when DIR cannot be written or holds another tool's results.csv.
SweepSummary run_sweep(const SweepOptions& options, std::ostream& progress);

/// One grid point run in this process: its row (a failed run is a row with its failure reason;
/// this never throws for the run's sake). Generated tasks must be in DIR/tasks (run_sweep writes
/// them).
Row run_point(const GridPoint& point, const SweepConfig& config, const std::string& out_dir);

/// Joins sweep folders (shards) into out_dir: every row once, in grid order, and the first
/// folder's sweep.yaml and marks.csv. @throws std::runtime_error for a folder without results.csv.
void merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace teleprog::sweep
