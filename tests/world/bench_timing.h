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
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

inline double micros(BenchClock::time_point t0, BenchClock::time_point t1) {
  return std::chrono::duration<double, std::micro>(t1 - t0).count();
}

struct StepTimings {
  std::vector<double> step_us, bare_us;

  /// Records one step that took step_us_measured and times the bare FCL calls for its queries.
  /// Sets the benchmark's manual iteration time to the step's.
  void add(benchmark::State& state, double step_us_measured, const DistanceEngine& engine,
           const std::vector<World::PairPose>& queries) {
    Eigen::Vector3d pa, pb;
    double sink = 0;
    const auto t0 = BenchClock::now();
    for (const auto& q : queries) sink += engine.bare_fcl_distance(q.shape_a, q.X_WA, q.shape_b, q.X_WB, &pa, &pb);
    const auto t1 = BenchClock::now();
    benchmark::DoNotOptimize(sink);
    state.SetIterationTime(step_us_measured * 1e-6);
    step_us.push_back(step_us_measured);
    bare_us.push_back(micros(t0, t1));
  }

  /// step/bare median and p99 [us] and their ratios.
  void report(benchmark::State& state) const {
    const double step_med = percentile(step_us, 0.5), step_p99 = percentile(step_us, 0.99);
    const double bare_med = percentile(bare_us, 0.5), bare_p99 = percentile(bare_us, 0.99);
    state.counters["step_median_us"] = step_med;
    state.counters["step_p99_us"] = step_p99;
    state.counters["bare_fcl_median_us"] = bare_med;
    state.counters["bare_fcl_p99_us"] = bare_p99;
    state.counters["ratio_median"] = step_med / std::max(1e-3, bare_med);
    state.counters["ratio_p99"] = step_p99 / std::max(1e-3, bare_p99);
  }
};

}  // namespace teleprog::world::test
