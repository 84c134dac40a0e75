#pragma once
// Runs jobs in parallel, each in a process of its own (fork, no exec): a run that crashes, hangs
// or exhausts memory fails alone, never the sweep; and nothing the runs use (the logger's level,
// the physics' and the libraries' globals) is shared between them. The parent stays single-
// threaded. A job's standard output and error go to its log file; its result is the text it
// returns, handed back through a file.
//
//   sweep::run_forked(jobs, 2, 600.0, [](std::size_t i, const JobResult& r) { ... });

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace teleprog::sweep {

struct Job {
  std::function<std::string()> work;  ///< runs in the child; its result text
  std::string log_path;               ///< the child's stdout and stderr
  std::string result_path;            ///< where the child leaves its result
};

struct JobResult {
  bool ok = false;
  std::string text;     ///< the job's result (ok)
  std::string failure;  ///< why not: "crashed (signal 11)", "exit status 3", "timed out after 600 s"
  double wall_s = 0;
};

/// Runs every job, at most `parallel` at once, calling on_done(index, result) in the parent as
/// each ends (in completion order). A job running longer than timeout_s (0: no limit) is killed.
/// @throws std::runtime_error when no process can be started at all.
void run_forked(const std::vector<Job>& jobs, int parallel, double timeout_s,
                const std::function<void(std::size_t, const JobResult&)>& on_done);

}  // namespace teleprog::sweep
