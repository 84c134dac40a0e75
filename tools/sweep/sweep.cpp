#include "tools/sweep/sweep.h"

#include "common/link_profile/link_profile.h"
#include "common/runtime/runtime.h"
#include "tools/run/run.h"
#include "tools/sweep/generated_task.h"
#include "tools/sweep/pool.h"
#include "tools/sweep/progress.h"
#include "tools/sweep/theory.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

namespace teleprog::sweep {
namespace fs = std::filesystem;
namespace {

std::string g(double v) { return fmt::format("{:g}", v); }

std::string task_path(const std::string& dir, const TaskSpec& task) {
  return (fs::path(dir) / "tasks" / generated_task_file_name(task)).string();
}

Row grid_cells(const GridPoint& p) {
  Row r;
  r["run"] = std::to_string(p.index);
  r["key"] = p.key();
  r["grid_scenario"] = p.scenario.label;
  r["grid_policy"] = p.policy;
  r["grid_link"] = p.link;
  r["grid_tau_s"] = p.tau_s ? g(*p.tau_s) : "";
  r["grid_seed"] = std::to_string(p.seed);
  r["grid_fault_p"] = p.fault ? g(p.fault->p) : "";
  r["grid_fault_n"] = p.fault && p.fault->n ? g(*p.fault->n) : "";
  return r;
}

void fill_outcome(Row& r, const run::RunOutcome& out) {
  const nlohmann::json report = nlohmann::json::parse(station::to_json(out.report));
  for (const auto& [k, v] : report.items()) {
    r[k] = v.is_null() ? "" : v.is_string() ? v.get<std::string>() : v.dump();
  }
  const auto& s = out.report.summary;
  r["status"] = s.success ? "ok" : "failed";
  r["error"] = s.success ? "" : s.failure_reason;
  r["motions_done"] = std::to_string(out.motions.done);
  r["motions_failed"] = std::to_string(out.motions.failed);
  r["faults_injected"] = std::to_string(out.faults_injected);
  r["jumped_steps"] = std::to_string(out.jumped_steps);
  const Theory th = theory_of(out.report.one_way_delay_s, out.motions.done, out.motions.failed, out.motions.mean_s,
                              s.stats.errors_detected);
  r["t_s"] = g(th.t_s);
  r["n"] = g(th.n);
  r["T_task_s"] = g(th.T_task_s);
  r["eq1_s"] = g(th.eq1_s);
  r["eq3_s"] = g(th.eq3_s);
  if (s.task_time_s && out.report.wall_time_s > 0) r["sim_per_wall"] = g(*s.task_time_s / out.report.wall_time_s);
}

run::RunOptions options_for(const GridPoint& p, const SweepConfig& c, const std::string& dir) {
  run::RunOptions o;
  o.scenario = p.scenario.generated ? task_path(dir, *p.scenario.generated) : p.scenario.file;
  o.program = p.scenario.program;
  o.link = p.link;
  o.delay_s = p.tau_s;
  o.policy = p.policy;
  o.seed = p.seed;
  o.max_time_s = c.max_time_s;
  o.max_recoveries = c.max_recoveries;
  o.jump_idle = c.jump_idle;
  if (p.fault) {
    scenario::FaultParams f;
    f.probability = p.fault->p;
    f.seed = p.seed;
    f.kinds = p.kinds;
    o.faults = f;
  }
  return o;
}

std::string describe(const GridPoint& p, const Row& r) {
  std::string d = fmt::format("run {}: {} {} over {}", p.index, p.scenario.label, p.policy, fs::path(p.link).stem().string());
  if (p.tau_s) d += fmt::format(" @ tau {:g} s", *p.tau_s);
  if (p.fault) d += fmt::format(", p {:.4g}", p.fault->p);
  const std::string& status = r.at("status");
  if (status == "ok") {
    // The CSV keeps the report's full precision; the progress line rounds to the millisecond.
    const auto it = r.find("task_time_s");
    char* end = nullptr;
    const double task_s = it == r.end() ? 0 : std::strtod(it->second.c_str(), &end);
    if (it == r.end() || end == it->second.c_str()) return d + ": ok, task ? s";
    return d + fmt::format(": ok, task {:.3f} s", task_s);
  }
  return d + ": " + status + " (" + r.at("error") + ")";
}

/// Writes the generated tasks, the config copy and the marks into DIR.
void prepare(const SweepConfig& config, const std::vector<GridPoint>& points, const std::string& dir) {
  fs::create_directories(fs::path(dir) / "tasks");
  fs::create_directories(fs::path(dir) / "logs");
  const std::string robot = fs::absolute(runtime::find_project_file("configs/robots/puma560.yaml")).string();
  for (const auto& p : points) {
    if (p.scenario.generated) std::ofstream(task_path(dir, *p.scenario.generated)) << generated_task_yaml(*p.scenario.generated, robot);
  }
  fs::copy_file(config.source, fs::path(dir) / "sweep.yaml", fs::copy_options::overwrite_existing);
  std::ofstream marks(fs::path(dir) / "marks.csv");
  marks << "label,tau_s\n";
  for (const auto& m : config.marks) {
    marks << csv_line({m.label, g(link::load_profile(runtime::find_project_file(m.link)).uplink.delay_s)}) << "\n";
  }
}

}  // namespace

void parse_shard(const std::string& text, int& shard, int& shards) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used = 0;
    shard = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("trailing");
    shards = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::logic_error&) {
    throw std::invalid_argument("--shard: expected K/N (e.g. 2/8), got '" + text + "'");
  }
  if (shards < 1 || shard < 1 || shard > shards) {
    throw std::invalid_argument("--shard: expected 1 <= K <= N, got '" + text + "'");
  }
}

Row run_point(const GridPoint& point, const SweepConfig& config, const std::string& out_dir) {
  Row row = grid_cells(point);
  try {
    fill_outcome(row, run::run_scenario_outcome(options_for(point, config, out_dir)));
  } catch (const std::exception& e) {
    row["status"] = "error";
    row["error"] = e.what();
  }
  return row;
}

SweepSummary run_sweep(const SweepOptions& o, std::ostream& progress) {
  const SweepConfig config = load_sweep_config(runtime::find_project_file(o.config));
  SweepSummary summary;
  std::vector<GridPoint> todo;
  const std::string results = (fs::path(o.out_dir) / "results.csv").string();
  fs::create_directories(o.out_dir);
  const ResultsTable done = read_results(results);
  const std::vector<GridPoint> points = expand(config);
  for (const auto& p : points) {
    if (static_cast<int>(p.index % static_cast<std::size_t>(o.shards)) != o.shard - 1) continue;
    ++summary.points;
    if (done.has(p.key())) {
      ++summary.skipped;
    } else {
      todo.push_back(p);
    }
  }
  prepare(config, todo, o.out_dir);
  std::vector<Job> jobs;
  for (const auto& p : todo) {
    const std::string log = (fs::path(o.out_dir) / "logs" / fmt::format("run_{}.log", p.index)).string();
    jobs.push_back({[&config, p, &o] { return row_line(run_point(p, config, o.out_dir)); }, log, log + ".result"});
  }
  Progress bar(progress, todo.size(), o.terminal, o.jobs);
  run_forked(jobs, o.jobs, o.run_timeout_s, [&](std::size_t i, const JobResult& r) {
    Row row = grid_cells(todo[i]);
    if (!r.ok || !row_from_line(r.text, row)) {
      row["status"] = "crashed";
      row["error"] = (r.ok ? std::string("unreadable result") : r.failure) + "; see " + jobs[i].log_path;
    }
    append_row(results, row);
    ++summary.ran;
    const bool ok = row.at("status") == "ok";
    summary.failed += ok ? 0 : 1;
    if (ok) std::remove(jobs[i].log_path.c_str());
    bar.finished(describe(todo[i], row), !ok, r.wall_s);
  });
  bar.close();
  write_results(results, read_results(results).rows);
  return summary;
}

void merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir) {
  std::vector<Row> rows;
  for (const auto& d : dirs) {
    const std::string path = (fs::path(d) / "results.csv").string();
    if (!fs::exists(path)) throw std::runtime_error(d + ": no results.csv (not a sweep folder)");
    const ResultsTable t = read_results(path);
    rows.insert(rows.end(), t.rows.begin(), t.rows.end());
  }
  fs::create_directories(out_dir);
  for (const char* f : {"sweep.yaml", "marks.csv"}) {
    for (const auto& d : dirs) {
      if (!fs::exists(fs::path(d) / f)) continue;
      if (fs::absolute(fs::path(d) / f) != fs::absolute(fs::path(out_dir) / f)) {
        fs::copy_file(fs::path(d) / f, fs::path(out_dir) / f, fs::copy_options::overwrite_existing);
      }
      break;
    }
  }
  write_results((fs::path(out_dir) / "results.csv").string(), std::move(rows));
}

}  // namespace teleprog::sweep
