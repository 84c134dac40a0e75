// Simulated seconds per wall second of move-and-wait runs at tau = 10 s in process, stepped at
// 1 ms and with idle time jumped (tools/run/idle_jump.h), side by side (goal: >= 50x jumped).
// The counters: sim_per_wall (simulated task time / wall time) and jumped_fraction (the share of
// physics steps jumped). Compare the pairs within one run: the machine is shared.
//   build/bin/tp_rig_bench --benchmark_counters_tabular=true
#include "tools/run/run.h"
#include "tools/sweep/generated_task.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace {

using namespace teleprog;

const std::string kSrc = TELEPROG_SOURCE_DIR;

std::string generated_task() {
  const std::string path = "/tmp/tp_rig_bench_motions_20.yaml";
  std::ofstream(path) << sweep::generated_task_yaml({20, 1.0}, kSrc + "/configs/robots/puma560.yaml");
  return path;
}

void move_and_wait(benchmark::State& state, const std::string& scenario, const std::string& program, bool jump) {
  run::RunOptions o;
  o.scenario = scenario;
  o.program = program;
  o.link = kSrc + "/configs/links/seed_tau10.yaml";
  o.policy = "move-and-wait";
  o.jump_idle = jump;
  o.max_time_s = 3000;
  double sim_s = 0, wall_s = 0, jumped = 0;
  for (auto _ : state) {
    const run::RunOutcome out = run::run_scenario_outcome(o);
    if (!out.report.summary.task_time_s) state.SkipWithError("the run failed");
    sim_s += out.report.summary.task_time_s.value_or(0);
    wall_s += out.report.wall_time_s;
    jumped += static_cast<double>(out.jumped_steps) * 1e-3 / out.report.summary.task_time_s.value_or(1);
  }
  state.counters["sim_per_wall"] = sim_s / wall_s;
  state.counters["jumped_fraction"] = jumped / static_cast<double>(state.iterations());
}

void GeneratedTask(benchmark::State& state) {
  move_and_wait(state, generated_task(), "", state.range(0) != 0);
}
void TableTouch(benchmark::State& state) {
  move_and_wait(state, kSrc + "/scenarios/table_touch.yaml", kSrc + "/scenarios/table_touch.tp", state.range(0) != 0);
}
void CornerSlide(benchmark::State& state) {
  move_and_wait(state, kSrc + "/scenarios/corner_slide.yaml", "", state.range(0) != 0);
}

// Argument: 0 stepped, 1 jumped. One iteration each: a run is seconds long.
BENCHMARK(GeneratedTask)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(TableTouch)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(CornerSlide)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
