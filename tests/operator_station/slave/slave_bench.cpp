// One VirtualSlave step (IK on the current branch + FK of the link frames + the World step with the
// 7 real PUMA link bodies, palm, two fingers and a held block), median and p99, side by side with
// the bare FCL distance calls for the same pairs at the same poses:
//  (a) a held block sliding +-0.1 mm in contact with a table and a wall (two face/face contacts);
//  (b) the 30-object / 500-vertex field of tests/operator_station/world/world_bench.cpp (bench_scenes.h), the held
//      cube lifted 0.2 mm off obj0 and pressed back (every other step stops at contact, which adds
//      the IK/FK re-solve and certification of the achieved pose); and the same World step alone,
//      without the kinematics (the "one world step": collision check + contact
//      determination), with the real PUMA bodies.
// Run: build-slave/bin/tp_slave_bench   (one core; counters in microseconds)
#include "operator_station/slave/virtual_slave.h"

#include "tests/operator_station/world/bench_scenes.h"
#include "tests/operator_station/world/bench_timing.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace {

using namespace teleprog;
using namespace teleprog::world;
using slave::SlaveStatus;
using slave::VirtualSlave;
using Clock = test::BenchClock;
using test::percentile;

Pose down(const Vector3& p) {
  Pose X = Pose::Identity();
  X.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  X.translation() = p;
  return X;
}

robot::RobotModel puma(const Pose& X_WB) {
  robot::RobotModel m = robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
  m.X_WB = X_WB;
  return m;
}

std::unique_ptr<VirtualSlave> slave_at(const Scene& s, const Pose& X_WB, const Pose& X_WE, double opening) {
  slave::SlaveParams p;
  p.initial_opening_m = opening;
  auto v = std::make_unique<VirtualSlave>(s, puma(X_WB), robot::Joints::Zero(), p);
  const auto q = v->ik(X_WE, "rdn");
  if (!q) throw std::runtime_error("bench: E not reachable");
  if (v->set_joints(*q).penetration) throw std::runtime_error("bench: start pose penetrates");
  return v;
}

// (a): table top z = -0.05, wall face x = 0.6, a 120 x 40 x 100 mm block (long along x, so it
// reaches the wall before the wrist does) grasped from above, lowered onto the table and pushed to
// the wall.
std::unique_ptr<VirtualSlave> make_a(Pose* E0) {
  Scene s;
  s.objects.push_back(test::object("table", Polyhedron::box({0.6, 0.8, 0.05}), test::make({0.55, 0, -0.075})));
  s.objects.push_back(test::object("wall", Polyhedron::box({0.05, 0.8, 0.3}), test::make({0.625, 0, 0.1})));
  s.objects.push_back(test::object("block", Polyhedron::box({0.12, 0.04, 0.1}), test::make({0.5, -0.15, 0.0001}), false));
  auto v = slave_at(s, Pose::Identity(), down({0.5, -0.15, 0.0171}), 0.06);
  if (v->grasp("block").status != SlaveStatus::ok) throw std::runtime_error("bench (a): grasp failed");
  for (int i = 0; i < 100 && v->last().status != SlaveStatus::stopped_at_contact; ++i) {
    Pose X = v->X_WE();
    X.translation().z() -= 0.003;
    v->step(X);
  }
  for (int i = 0; i < 100; ++i) {
    Pose X = v->X_WE();
    X.translation().x() += 0.003;
    if (v->step(X).status != SlaveStatus::ok) break;
  }
  if (v->last().contacts.size() != 2) throw std::runtime_error("bench (a): expected table and wall contacts");
  *E0 = v->X_WE();
  return v;
}

// (b): the robot base 0.5 m behind obj0 so that E (30 mm above the cube's centre) is reached with
// the gripper pointing down on branch rdn.
std::unique_ptr<VirtualSlave> make_b(Pose* E0) {
  Pose X_block;
  const Scene s = test::random_object_field(&X_block);
  const Pose X_WE = down(X_block.translation() + Vector3(0, 0, 0.03));
  Pose X_WB = Pose::Identity();
  X_WB.translation() = X_WE.translation() - Vector3(0.5, -0.15, 0.05);
  auto v = slave_at(s, X_WB, X_WE, 0.064);
  if (v->grasp("block").status != SlaveStatus::ok) throw std::runtime_error("bench (b): grasp failed");
  *E0 = v->X_WE();
  return v;
}

// Step i's command: E lifted by press_m and pressed back by press_m / 4 (every other step stops at
// contact when press_m > 0), y dithered by 0.1 mm; absolute targets, no drift.
Pose command(const Pose& E0, long long i, double press_m) {
  const double phase = (i % 2 == 0) ? 1.0 : -1.0;
  Pose cmd = E0;
  cmd.translation().y() += 1e-4 * phase;
  cmd.translation().z() += phase > 0 ? press_m : -0.25 * press_m;
  return cmd;
}

void run(benchmark::State& state, std::unique_ptr<VirtualSlave> (*make)(Pose*), double press_m) {
  Pose E0;
  const auto slave = make(&E0);
  VirtualSlave& v = *slave;
  v.record_queries(true);
  const DistanceEngine& engine = v.world().distance_engine();
  test::StepTimings timings;
  long long i = 0;
  double counts[8] = {};
  std::size_t contacts = 0;
  double queries = 0;
  for (auto _ : state) {
    const Pose cmd = command(E0, i, press_m);
    const auto t0 = Clock::now();
    const slave::SlaveResult& r = v.step(cmd);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(r.fraction);
    counts[static_cast<int>(r.status)]++;
    contacts = r.contacts.size();
    queries += static_cast<double>(v.last_queries().size());
    timings.add(state, test::micros(t0, t1), engine, v.last_queries(), r.status == SlaveStatus::stopped_at_contact);
    ++i;
  }
  for (int pass = 1; pass < test::StepTimings::kPasses; ++pass) {
    Pose E0_again;
    const auto again = make(&E0_again);
    again->record_queries(true);
    test::StepTimings::Pass p = timings.new_pass();
    for (long long k = 0; k < i; ++k) {
      const Pose cmd = command(E0_again, k, press_m);
      const auto t0 = Clock::now();
      const slave::SlaveResult& r = again->step(cmd);
      const auto t1 = Clock::now();
      p.add_step(test::micros(t0, t1), again->world().distance_engine(), again->last_queries(),
                 r.status == SlaveStatus::stopped_at_contact);
    }
    timings.add_pass(std::move(p));
  }
  timings.report(state, engine);
  state.counters["fcl_calls_per_step"] = queries / static_cast<double>(std::max<long long>(1, i));
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["steps_ok"] = counts[static_cast<int>(SlaveStatus::ok)];
  state.counters["steps_stopped"] = counts[static_cast<int>(SlaveStatus::stopped_at_contact)];
  double refused = 0;
  for (int k = 2; k < 8; ++k) refused += counts[k];
  state.counters["steps_refused"] = refused;
}

void BM_SlaveStepBlockTableWall(benchmark::State& state) { run(state, make_a, 0.0); }

void BM_SlaveStep30ObjectsPumaGripperBlock(benchmark::State& state) { run(state, make_b, 2e-4); }

// The World of (b) with the real PUMA link, gripper and held-block bodies and monitoring lists
// of the virtual slave, and the two commands of run() (E and the link and finger frames, solved
// by IK + FK here, outside any timing).
struct WorldB {
  std::unique_ptr<World> world;
  std::unique_ptr<QueryRecorder> recorder;  // the world's (on the heap: WorldB is moved)
  std::vector<std::pair<Pose, std::vector<Pose>>> commands;  // steps alternate between the two
};

WorldB make_world_b() {
  Pose E0;
  auto v = make_b(&E0);
  const world::World& vw = v->world();
  Pose X_block;
  WorldB b;
  b.world = std::make_unique<World>(test::random_object_field(&X_block), vw.params(), vw.X_WE());
  World& w = *b.world;
  for (int f = 1; f < 10; ++f) w.add_frame("F" + std::to_string(f), vw.frame_pose(f));
  for (const auto& body : v->robot_bodies()) w.add_moving_body(body.name, body.frame, Pose::Identity(), body.pieces);
  w.grasp("block");
  w.set_monitoring(v->wanted(), v->unwanted());
  for (long long k = 0; k < 2; ++k) {
    const Pose cmd = command(E0, k, 2e-4);
    const auto q = v->ik(cmd, "rdn");
    if (!q) throw std::runtime_error("bench (b, world): command not reachable");
    v->set_joints(*q);
    std::vector<Pose> frames;
    for (int f = 1; f < 10; ++f) frames.push_back(v->world().frame_pose(f));
    b.commands.emplace_back(cmd, frames);
  }
  b.recorder = std::make_unique<QueryRecorder>();
  w.set_query_recorder(b.recorder.get());
  return b;
}

// (b) without the kinematics: the World step alone (collision check + contact determination)
// with the same real PUMA link, gripper and held-block bodies, monitoring lists and commands.
void BM_WorldStep30ObjectsPumaGripperBlock(benchmark::State& state) {
  WorldB b = make_world_b();
  World& w = *b.world;
  const DistanceEngine& engine = w.distance_engine();
  test::StepTimings timings;
  long long i = 0, stopped = 0, refused = 0;
  for (auto _ : state) {
    const auto& c = b.commands[static_cast<std::size_t>(i % 2)];
    const auto t0 = Clock::now();
    const StepResult& r = w.step(c.first, c.second);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(r.fraction);
    stopped += r.status == StepStatus::stopped_at_contact ? 1 : 0;
    refused += r.status == StepStatus::refused_unwanted_collision ? 1 : 0;
    timings.add(state, test::micros(t0, t1), engine, b.recorder->last(), r.status == StepStatus::stopped_at_contact);
    ++i;
  }
  for (int pass = 1; pass < test::StepTimings::kPasses; ++pass) {
    WorldB again = make_world_b();
    test::StepTimings::Pass p = timings.new_pass();
    for (long long k = 0; k < i; ++k) {
      const auto& c = again.commands[static_cast<std::size_t>(k % 2)];
      const auto t0 = Clock::now();
      const StepResult& r = again.world->step(c.first, c.second);
      const auto t1 = Clock::now();
      p.add_step(test::micros(t0, t1), again.world->distance_engine(), again.recorder->last(),
                 r.status == StepStatus::stopped_at_contact);
    }
    timings.add_pass(std::move(p));
  }
  timings.report(state, engine);
  state.counters["steps_stopped"] = static_cast<double>(stopped);
  state.counters["steps_refused"] = static_cast<double>(refused);
  state.counters["refined_calls"] = static_cast<double>(engine.stats().refined);
  state.counters["bound_only_calls"] = static_cast<double>(engine.stats().bound_only);
  state.counters["refine_iterations_per_call"] =
      static_cast<double>(engine.stats().refine_iterations) / std::max<long long>(1, engine.stats().refined);
  state.counters["piece_pairs"] = static_cast<double>(w.monitored_piece_pairs());
  state.counters["fcl_calls_per_step"] = static_cast<double>(b.recorder->last().size());
}

// Context: the kinematics alone (slave_step on the current branch + FK of every link frame);
// argument 0: SlaveMethod::kAuto (DLS for small steps, the default), 1: kAnalytic.
void BM_IkPlusFkOnly(benchmark::State& state) {
  const robot::RobotModel m = puma(Pose::Identity());
  Pose X_6E = Pose::Identity();
  X_6E.translation().z() = 0.11625;
  const Pose E0 = down({0.5, -0.15, 0.0171});
  robot::IkOptions o;
  o.branch = "rdn";
  robot::Joints q = robot::inverse_kinematics(m, E0 * X_6E.inverse(), o).solutions.at(0).q;
  long long i = 0;
  std::vector<double> us;
  for (auto _ : state) {
    Pose cmd = E0;
    cmd.translation().y() += 1e-4 * ((i++ % 2 == 0) ? 1.0 : -1.0);
    const auto t0 = Clock::now();
    robot::SlaveOptions so;
    so.method = state.range(0) == 0 ? robot::SlaveMethod::kAuto : robot::SlaveMethod::kAnalytic;
    const robot::SlaveStepResult r = robot::slave_step(m, q, cmd * X_6E.inverse(), so);
    const robot::FkResult fk = robot::forward_kinematics(m, r.q);
    benchmark::DoNotOptimize(fk.X_BL[5].translation().x());
    q = r.q;
    const double t = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    state.SetIterationTime(t * 1e-6);
    us.push_back(t);
  }
  state.counters["median_us"] = percentile(us, 0.5);
  state.counters["p99_us"] = percentile(us, 0.99);
}

BENCHMARK(BM_SlaveStepBlockTableWall)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SlaveStep30ObjectsPumaGripperBlock)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_WorldStep30ObjectsPumaGripperBlock)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkPlusFkOnly)->Arg(0)->Arg(1)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
