// Cost of the §7 trajectory filter on a 30 Hz, 10 s operator trajectory (300 samples).
#include "operator_station/trajectory/trajectory_filter.h"

#include <benchmark/benchmark.h>

#include <random>

namespace tt = teleprog::trajectory;

static std::vector<tt::GeneralizedPosition> make_path(int n) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.0005);
  std::vector<tt::GeneralizedPosition> p;
  for (int i = 0; i < n; ++i) {
    const double s = i * 0.002;
    p.push_back({Eigen::Vector3d(s, 0.05 * std::sin(10 * s) + noise(rng), noise(rng)),
                 Eigen::Vector3d(0, 0, 0.2 * s)});
  }
  return p;
}

static void BM_Filter(benchmark::State& state) {
  const auto p = make_path(static_cast<int>(state.range(0)));
  tt::TunnelParams params;
  params.subdivision = state.range(1) == 0 ? tt::Subdivision::kBinary : tt::Subdivision::kFarthest;
  std::size_t kept = 0;
  for (auto _ : state) {
    auto k = tt::filter(p, params);
    kept = k.size();
    benchmark::DoNotOptimize(k);
  }
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_Filter)->Args({300, 0})->Args({300, 1})->Args({3000, 0})->Args({3000, 1});
BENCHMARK_MAIN();
