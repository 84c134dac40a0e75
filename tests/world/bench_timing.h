#pragma once
// Step timings side by side with the bare FCL calls for the same pairs at the same poses, shared
// by the world and virtual-slave benchmarks (tests/world/world_bench.cpp,
// tests/slave/slave_bench.cpp): one place for the timing of the bare calls and the counters
// (medians, p99s, their ratios) that the goal is stated in.

#include "operator_station/world/world.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace teleprog::world::test {

using BenchClock = std::chrono::steady_clock;

inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

inline double micros(BenchClock::time_point t0, BenchClock::time_point t1) {
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

// The bare calls are timed in a replay after the run: step i's queries, in order, as one
// iteration of a loop that makes only those FCL calls, the way a bare-FCL haptic loop would run
// them (and in the same process, on the same shapes). The hot re-run of a step's queries right
// after the step (which found the data in cache the step had just loaded) is reported too, as
// bare_rerun_*: it is a lower bound, not what a loop doing only FCL calls sees. floor_*_p99_us:
// the p99 of plain arithmetic as long as the step's (and the bare calls') 75th percentile,
// measured in the same run but not interleaved with it (see noise_floor_p99).
struct StepTimings {
  std::vector<double> step_us, bare_us, rerun_us;
  std::vector<World::PairPose> queries;   // every step's queries, in order
  std::vector<std::size_t> query_begin;   // step i's queries start at query_begin[i]

  /// Records one step that took step_us_measured and its queries (re-run once, hot). Sets the
  /// benchmark's manual iteration time to the step's.
  void add(benchmark::State& state, double step_us_measured, const DistanceEngine& engine,
           const std::vector<World::PairPose>& step_queries) {
    state.SetIterationTime(step_us_measured * 1e-6);
    if (step_us.empty()) {  // no reallocation of the recorded queries between steps
      const auto n = static_cast<std::size_t>(state.max_iterations);
      step_us.reserve(n);
      rerun_us.reserve(n);
      query_begin.reserve(n);
      queries.reserve(4 * n);
    }
    step_us.push_back(step_us_measured);
    query_begin.push_back(queries.size());
    queries.insert(queries.end(), step_queries.begin(), step_queries.end());
    rerun_us.push_back(time_calls(engine, step_queries.data(), step_queries.size()));
  }

  /// Replays the recorded queries (the bare loop), then sets step/bare median and p99 [us],
  /// their ratios, and the hot re-run figures.
  void report(benchmark::State& state, const DistanceEngine& engine) {
    bare_us.clear();
    for (std::size_t i = 0; i < query_begin.size(); ++i) {
      const std::size_t end = i + 1 < query_begin.size() ? query_begin[i + 1] : queries.size();
      bare_us.push_back(time_calls(engine, queries.data() + query_begin[i], end - query_begin[i]));
    }
    const double step_med = percentile(step_us, 0.5), step_p99 = percentile(step_us, 0.99);
    const double bare_med = percentile(bare_us, 0.5), bare_p99 = percentile(bare_us, 0.99);
    state.counters["step_median_us"] = step_med;
    state.counters["step_p99_us"] = step_p99;
    state.counters["bare_fcl_median_us"] = bare_med;
    state.counters["bare_fcl_p99_us"] = bare_p99;
    state.counters["ratio_median"] = step_med / std::max(1e-3, bare_med);
    state.counters["ratio_p99"] = step_p99 / std::max(1e-3, bare_p99);
    state.counters["bare_rerun_median_us"] = percentile(rerun_us, 0.5);
    state.counters["bare_rerun_p99_us"] = percentile(rerun_us, 0.99);
    // At the 75th percentile length: the typical length of the slower half of the steps (steps
    // that stop at a contact take longer than those that do not).
    state.counters["floor_step_p99_us"] = noise_floor_p99(percentile(step_us, 0.75), step_us.size());
    state.counters["floor_bare_p99_us"] = noise_floor_p99(percentile(bare_us, 0.75), bare_us.size());
  }

  /// The machine's own tail for work of a given length: the p99 [us] of n repetitions of a
  /// fixed arithmetic loop whose median takes median_us (0 when n is 0). It models
  /// interruptions only, not cache or memory interference. On a shared machine, interruptions of
  /// ~20 us hit a fixed share of every microsecond, so the p99 of a ~10 us task can be ~3x its
  /// median whatever the task: a step's p99 at this floor is the machine's, not the step's.
  static double noise_floor_p99(double median_us, std::size_t n) {
    auto run = [](long iterations) {
      volatile double x = 1.0;
      const auto t0 = BenchClock::now();
      for (long k = 0; k < iterations; ++k) x = x * 1.0000001 + 1e-9;
      return micros(t0, BenchClock::now());
    };
    long iterations = 1000;  // calibrate: the median of 201 runs to median_us
    for (int pass = 0; pass < 3; ++pass) {
      std::vector<double> t;
      for (int k = 0; k < 201; ++k) t.push_back(run(iterations));
      iterations = std::max(1L, static_cast<long>(static_cast<double>(iterations) * median_us /
                                                   std::max(1e-3, percentile(t, 0.5))));
    }
    std::vector<double> t;
    for (std::size_t k = 0; k < n; ++k) t.push_back(run(iterations));
    return percentile(t, 0.99);  // 0 for n = 0
  }

 private:
  static double time_calls(const DistanceEngine& engine, const World::PairPose* q, std::size_t n) {
    Eigen::Vector3d pa, pb;
    double sink = 0;
    const auto t0 = BenchClock::now();
    for (std::size_t k = 0; k < n; ++k) {
      sink += engine.bare_fcl_distance(q[k].shape_a, q[k].X_WA, q[k].shape_b, q[k].X_WB, &pa, &pb);
    }
    const auto t1 = BenchClock::now();
    benchmark::DoNotOptimize(sink);
    return micros(t0, t1);
  }
};

}  // namespace teleprog::world::test
