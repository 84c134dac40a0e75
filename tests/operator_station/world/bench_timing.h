#pragma once
// Step timings side by side with the bare FCL calls for the same pairs at the same poses, shared
// by the world and virtual-slave benchmarks (tests/operator_station/world/world_bench.cpp,
// tests/operator_station/slave/slave_bench.cpp): one place for the timing of the bare calls and the counters
// (medians, p99s, their ratios) that the goal is stated in.

#include "operator_station/world/world.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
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
// them (and in the same process, on the same shapes). Each step's queries are also re-run right
// after the step (bare_rerun_*), interleaved with the steps: the same shapes the step has just
// touched, as warm as in the replay loop (the figures agree within a few per cent; timed inside
// the step once, the same calls took 4.04 us where their re-runs took 4.00), and timed within
// microseconds of the step, so both see the machine in the same state. floor_*_p99_us:
// the p99 of plain arithmetic as long as the step's (and the bare calls') 75th percentile,
// measured in the same run but not interleaved with it (see noise_floor_p99).
//
// Repeated passes (add_pass): on this shared machine any task longer than ~8 us sees ~25 us
// interruptions in more than 1 % of its runs (a busy loop shows it: p99 ~8 us below that length,
// ~30 us above), and its speed drifts by tens of per cent over seconds, so a p99 taken from two
// separate loops compares the machine's interruption rate at two lengths, and two periods, more
// than it compares the work. The benchmarks therefore run the same step sequence again on
// identically built worlds, and min_of_passes_* take each step's minimum over the passes, of the
// step and of its interleaved re-run (an interruption hits the same step in every pass with
// probability ~1e-6): the step's own tail (slow steps, contact transitions) without the
// machine's, against the bare calls timed beside it.
//
// Steps of different kinds (add's `stopped`: the steps that stop at a contact, which determine
// it, and the steps that move freely) take different times; the benchmarks alternate them one to
// one, and the median of such a split is the slowest step of the faster kind, not a typical
// step. min_of_passes_{moving,stopped}_* give each kind's own figures (in runs with both kinds:
// the held block on table and wall only slides).
struct StepTimings {
  static constexpr int kPasses = 3;  // the recorded pass and two repeats (add_pass)

  std::vector<double> step_us, bare_us, rerun_us;
  std::vector<char> stopped;              // per step: it stopped at a contact
  std::vector<PairPose> queries;   // every step's queries, in order
  std::vector<std::size_t> query_begin;   // step i's queries start at query_begin[i]

  /// Records one step that took step_us_measured, its queries (re-run once, interleaved) and
  /// whether it stopped at a contact (its kind in the per-kind figures). Sets the benchmark's
  /// manual iteration time to the step's.
  void add(benchmark::State& state, double step_us_measured, const DistanceEngine& engine,
           const std::vector<PairPose>& step_queries, bool stopped_at_contact) {
    state.SetIterationTime(step_us_measured * 1e-6);
    if (step_us.empty()) {  // no reallocation of the recorded queries between steps
      const auto n = static_cast<std::size_t>(state.max_iterations);
      step_us.reserve(n);
      rerun_us.reserve(n);
      stopped.reserve(n);
      query_begin.reserve(n);
      queries.reserve(4 * n);
    }
    step_us.push_back(step_us_measured);
    stopped.push_back(stopped_at_contact ? 1 : 0);
    query_begin.push_back(queries.size());
    queries.insert(queries.end(), step_queries.begin(), step_queries.end());
    rerun_us.push_back(time_calls(engine, step_queries.data(), step_queries.size()));
  }

  /// A repeated pass's steps, recorded with add_step and handed over with add_pass. Make it with
  /// new_pass() (room for the recorded pass's steps and calls: no reallocation between steps,
  /// as in add()).
  struct Pass {
    std::vector<double> step_us, rerun_us;
    std::vector<char> stopped;
    std::vector<PairPose> queries;  // every step's, in order
    std::vector<std::size_t> query_begin;
    /// Records one step as add() does.
    void add_step(double us, const DistanceEngine& engine, const std::vector<PairPose>& step_queries,
                  bool stopped_at_contact) {
      step_us.push_back(us);
      stopped.push_back(stopped_at_contact ? 1 : 0);
      query_begin.push_back(queries.size());
      queries.insert(queries.end(), step_queries.begin(), step_queries.end());
      rerun_us.push_back(time_calls(engine, step_queries.data(), step_queries.size()));
    }
  };

  Pass new_pass() const {
    Pass p;
    p.step_us.reserve(step_us.size());
    p.rerun_us.reserve(step_us.size());
    p.stopped.reserve(step_us.size());
    p.query_begin.reserve(step_us.size());
    p.queries.reserve(queries.size());
    return p;
  }

  /// Records a repeated pass of the same step sequence. Throws std::logic_error when it did not
  /// repeat the recorded one bit for bit (the same steps, each making the same FCL calls on the
  /// same shapes at the same poses and ending the same way): its minima would then compare
  /// different work.
  void add_pass(Pass pass) {
    const bool same_shape = pass.query_begin == query_begin && pass.queries.size() == queries.size() &&
                            pass.stopped == stopped;
    std::size_t differs = queries.size();
    for (std::size_t k = 0; same_shape && k < queries.size() && differs == queries.size(); ++k) {
      const PairPose &a = queries[k], &b = pass.queries[k];
      if (a.shape_a != b.shape_a || a.shape_b != b.shape_b || !(a.X_WA.matrix() == b.X_WA.matrix()) ||
          !(a.X_WB.matrix() == b.X_WB.matrix())) {
        differs = k;
      }
    }
    if (!same_shape || differs < queries.size()) {
      throw std::logic_error("bench: a repeated pass did not repeat the recorded one (" +
                             std::to_string(pass.step_us.size()) + " steps and " +
                             std::to_string(pass.queries.size()) + " FCL calls against " +
                             std::to_string(step_us.size()) + " and " + std::to_string(queries.size()) +
                             (same_shape ? ", first different call " + std::to_string(differs)
                                         : std::string(", or other calls per step or other stops")) +
                             ")");
    }
    passes_.push_back(std::move(pass));
  }

  /// Replays the recorded queries (the bare loop), then sets step/bare median and p99 [us],
  /// their ratios, the interleaved re-run figures and, with repeated passes, the figures of the
  /// per-step minima over the passes: min_of_passes_* (step_* against bare_rerun_*, the
  /// interleaved re-runs), and per kind when the run has both (min_of_passes_moving_*,
  /// min_of_passes_stopped_*).
  void report(benchmark::State& state, const DistanceEngine& engine) {
    bare_us.clear();
    for (std::size_t i = 0; i < query_begin.size(); ++i) {
      bare_us.push_back(time_calls(engine, queries.data() + query_begin[i], calls_of(i)));
    }
    set_figures(state, "", step_us, "bare_fcl_", bare_us);
    state.counters["bare_rerun_median_us"] = percentile(rerun_us, 0.5);
    state.counters["bare_rerun_p99_us"] = percentile(rerun_us, 0.99);
    if (!passes_.empty()) {
      std::vector<double> step_min = step_us, rerun_min = rerun_us;
      for (const Pass& p : passes_) {
        for (std::size_t i = 0; i < step_min.size(); ++i) {
          step_min[i] = std::min(step_min[i], p.step_us[i]);
          rerun_min[i] = std::min(rerun_min[i], p.rerun_us[i]);
        }
      }
      state.counters["passes"] = static_cast<double>(1 + passes_.size());
      set_figures(state, "min_of_passes_", step_min, "bare_rerun_", rerun_min);
      std::vector<double> kind_step[2], kind_bare[2];
      for (std::size_t i = 0; i < step_min.size(); ++i) {
        kind_step[stopped[i] != 0].push_back(step_min[i]);
        kind_bare[stopped[i] != 0].push_back(rerun_min[i]);
      }
      if (!kind_step[0].empty() && !kind_step[1].empty()) {
        set_figures(state, "min_of_passes_moving_", kind_step[0], "bare_rerun_", kind_bare[0]);
        set_figures(state, "min_of_passes_stopped_", kind_step[1], "bare_rerun_", kind_bare[1]);
      }
    }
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
  // Counters prefix + step_*, prefix + bare_name *, and their ratios.
  static void set_figures(benchmark::State& state, const std::string& prefix, const std::vector<double>& step,
                          const std::string& bare_name, const std::vector<double>& bare) {
    const double step_med = percentile(step, 0.5), step_p99 = percentile(step, 0.99);
    const double bare_med = percentile(bare, 0.5), bare_p99 = percentile(bare, 0.99);
    state.counters[prefix + "step_median_us"] = step_med;
    state.counters[prefix + "step_p99_us"] = step_p99;
    state.counters[prefix + bare_name + "median_us"] = bare_med;
    state.counters[prefix + bare_name + "p99_us"] = bare_p99;
    state.counters[prefix + "ratio_median"] = step_med / std::max(1e-3, bare_med);
    state.counters[prefix + "ratio_p99"] = step_p99 / std::max(1e-3, bare_p99);
  }

  std::size_t calls_of(std::size_t i) const {
    return (i + 1 < query_begin.size() ? query_begin[i + 1] : queries.size()) - query_begin[i];
  }

  static double time_calls(const DistanceEngine& engine, const PairPose* q, std::size_t n) {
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

  std::vector<Pass> passes_;  // the repeated passes
};

}  // namespace teleprog::world::test
