// Simulated seconds per wall second: PUMA 560 + compliant wrist + gripper + 5 objects at 1 kHz
// physics, with the hybrid controller (servo + Cartesian level) in the loop (goal >= 20x real time).
//   build-wc/bin/tp_workcell_bench --benchmark_counters_tabular=true

#include "common/robot/kinematics.h"
#include "remote_workcell/control/hybrid_controller.h"
#include "remote_workcell/sim/workcell_sim.h"

#include <benchmark/benchmark.h>

#include <string>

namespace {

using namespace teleprog;
using geometry::Pose;
using geometry::Vector3;

sim::SimObject box(const std::string& name, const Vector3& size, const Vector3& p, bool fixed) {
  sim::SimObject b;
  b.name = name;
  b.box_size_m = size;
  std::vector<Vector3> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z());
  }
  b.parts_O.push_back(corners);
  b.X_WO = geometry::make_pose(Eigen::Matrix3d::Identity(), p);
  b.fixed = fixed;
  b.mass_kg = 0.3;
  return b;
}

void run(benchmark::State& state, bool controller, bool sleeping, int iterations) {
  const auto model = robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
  std::vector<sim::SimObject> objects = {box("table", Vector3(0.6, 0.6, 0.05), Vector3(0.65, -0.15, 0.045), true)};
  for (int i = 0; i < 4; ++i) {
    objects.push_back(box("block" + std::to_string(i), Vector3(0.04, 0.04, 0.04), Vector3(0.5 + 0.08 * i, 0.0, 0.0901), false));
  }
  sim::SimOptions o;
  o.allow_sleeping = sleeping;
  o.solver_iterations = iterations;
  const Pose X_WE = geometry::make_pose(Vector3(1, -1, -1).asDiagonal().toDenseMatrix(), Vector3(0.65, -0.15, 0.25));
  const auto ik = robot::inverse_kinematics(model, X_WE, {std::nullopt, "rdn"});
  sim::WorkcellSim s(model, objects, o, ik.solutions.at(0).q);
  control::ControllerParams p;
  p.X_ES = o.wrist.X_ES;
  control::HybridController ctl(s.dynamic_model(), p);
  auto input = [&] {
    control::ControllerInput in;
    in.q = s.q();
    in.qd = s.qd();
    in.F_S = s.wrench_S();
    in.gripper_opening_m = s.gripper().opening_m;
    return in;
  };
  ctl.reset(input());
  // A slow circular Move keeps the arm busy above the blocks.
  control::Primitive move;
  move.kind = control::PrimitiveKind::kMove;
  move.X_WT = geometry::make_pose(Eigen::Matrix3d::Identity(), X_WE.translation());
  int leg = 0;
  double simulated = 0;
  for (auto _ : state) {
    if (controller) {
      if (!ctl.running()) {
        move.X_WT = ctl.commanded_X_WE();
        move.X_WT.linear().setIdentity();
        move.displacement_T << (leg % 2 ? -0.05 : 0.05), 0, 0, 0, 0, 0;
        ++leg;
        ctl.start(move, input());
      }
      const auto out = ctl.step(input(), s.dt_s());
      s.set_joint_torques(out.tau);
    } else {
      s.set_joint_torques(control::gravity_torque(s.dynamic_model(), s.q()));
    }
    s.step();
    simulated += s.dt_s();
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_SimOnly(benchmark::State& st) { run(st, false, true, 10); }
void BM_SimAndController(benchmark::State& st) { run(st, true, true, 10); }
void BM_SimAndControllerNoSleep(benchmark::State& st) { run(st, true, false, 10); }
BENCHMARK(BM_SimOnly)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_SimAndController)->Unit(benchmark::kMicrosecond)->MinTime(2.0);
BENCHMARK(BM_SimAndControllerNoSleep)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
