// Cost of the slave's kinematics: FK (all link frames), IK (all 8 branches), Jacobian,
// singularity measure (6x6 SVD) and one slave step of each method.
//   build-robot/bin/tp_robot_bench
#include "common/robot/kinematics.h"
#include "common/robot/slave.h"

#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

namespace {

using teleprog::robot::Joints;
using teleprog::robot::RobotModel;

const RobotModel& model() {
  static const RobotModel m = teleprog::robot::load_robot_model(
      std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
  return m;
}

// 256 seeded configurations within the limits, so branch prediction sees realistic variety.
const std::vector<Joints>& samples() {
  static const std::vector<Joints> qs = [] {
    std::mt19937 rng(1);
    std::vector<Joints> result;
    for (int i = 0; i < 256; ++i) {
      Joints q;
      for (int j = 0; j < 6; ++j) {
        const auto& limit = model().limits[static_cast<std::size_t>(j)];
        q(j) = std::uniform_real_distribution<double>(limit.lower_rad, limit.upper_rad)(rng);
      }
      result.push_back(q);
    }
    return result;
  }();
  return qs;
}

void BM_ForwardKinematicsAllFrames(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(teleprog::robot::forward_kinematics(model(), samples()[i++ & 255]));
  }
}
BENCHMARK(BM_ForwardKinematicsAllFrames);

void BM_InverseKinematicsEightBranches(benchmark::State& state) {
  std::vector<teleprog::geometry::Pose> targets;
  for (const auto& q : samples()) targets.push_back(teleprog::robot::flange_pose(model(), q));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(teleprog::robot::inverse_kinematics(model(), targets[i++ & 255]));
  }
}
BENCHMARK(BM_InverseKinematicsEightBranches);

void BM_Jacobian(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(teleprog::robot::jacobian(model(), samples()[i++ & 255]));
  }
}
BENCHMARK(BM_Jacobian);

void BM_SingularityMeasure(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(teleprog::robot::singularity_measure(model(), samples()[i++ & 255]));
  }
}
BENCHMARK(BM_SingularityMeasure);

void BM_SlaveStep(benchmark::State& state) {
  teleprog::robot::SlaveOptions options;
  options.method = state.range(0) == 0 ? teleprog::robot::SlaveMethod::kDampedLeastSquares
                                       : teleprog::robot::SlaveMethod::kAnalytic;
  const Joints q0 = (Joints() << 0.2, -0.5, 0.7, 0.1, 0.6, 0.3).finished();
  Joints q1 = q0;
  q1.array() += 0.002;  // a 1 ms step of a brisk operator motion
  const auto target = teleprog::robot::flange_pose(model(), q1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(teleprog::robot::slave_step(model(), q0, target, options));
  }
  state.SetLabel(state.range(0) == 0 ? "damped least squares" : "analytic");
}
BENCHMARK(BM_SlaveStep)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
