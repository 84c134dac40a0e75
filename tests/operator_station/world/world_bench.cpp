// One world step (collision check + contact determination), median and p99, side by side with the
// bare FCL distance calls for the same pairs at the same poses:
//  (a) a held block sliding in contact with a table and a wall (two face/face contacts);
//  (b) 30 objects whose convex pieces have up to 500 vertices, the held block lifted off and
//      pressed back onto one of them (every other step stops at contact and classifies it), plus 6 stand-in link boxes on moving frames, three of them 0.5 mm from an object.
// Run: build-world/bin/tp_world_bench   (one core; counters in microseconds)
#include "operator_station/world/world.h"
#include "bench_scenes.h"
#include "bench_timing.h"
#include "test_shapes.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

namespace {

using namespace teleprog::world;
using test::make;
using Clock = test::BenchClock;
using test::percentile;

struct Bench {
  std::unique_ptr<World> world;
  std::vector<int> links;  // frame ids
  std::vector<Pose> link0;
  Pose E0;
};

Bench make_a() {
  Scene s;
  s.objects.push_back(test::object("table", Polyhedron::box({1, 1, 0.1}), make({0, 0, -0.05})));
  s.objects.push_back(test::object("wall", Polyhedron::box({0.1, 1, 1}), make({0.5, 0, 0.5})));
  const double eps = 1e-4;
  const Pose X = make({0.45 - 0.05 - eps, 0, 0.05 + eps});
  s.objects.push_back(test::object("block", Polyhedron::box({0.1, 0.1, 0.1}), X, false));
  Bench b;
  b.world = std::make_unique<World>(s, WorldParams{}, X);
  b.world->grasp("block");
  b.E0 = X;
  return b;
}

Bench make_b() {
  Pose X;
  const Scene s = test::random_object_field(&X);
  Bench b;
  b.world = std::make_unique<World>(s, WorldParams{}, X);
  b.world->grasp("block");
  b.E0 = X;
  // Six stand-in link boxes; links 1, 3, 5 hang 0.25 mm above objects 7, 14, 21 (within one
  // step's reach, so they get narrow-phase checks every step).
  for (int k = 0; k < 6; ++k) {
    const int target = 7 * ((k + 1) / 2);
    const Object& o = s.objects[target];
    double ztop = -1e9;
    for (const auto& v : o.shape.vertices()) ztop = std::max(ztop, (o.X_WO * v).z());
    const Pose XF = k % 2 == 1 ? make({o.X_WO.translation().x(), o.X_WO.translation().y(), ztop + 0.05 + 2.5e-4})
                               : make({0.125 + 0.25 * k, 0.6, 0.5});
    const int f = b.world->add_frame("link" + std::to_string(k) + "_frame", XF);
    b.world->add_moving_body("link" + std::to_string(k), f, Pose::Identity(), {Polyhedron::box({0.04, 0.04, 0.1})});
    b.links.push_back(f);
    b.link0.push_back(XF);
  }
  b.world->use_default_monitoring();
  return b;
}

// Step i's commands, absolute targets (no drift): slide to y = +-0.1 mm around the start pose,
// keeping the contacts in (a); in (b) alternate a lift of press_m with a press press_m/4 below
// contact, so every other step stops at contact. The links sway +-0.1 mm along x.
void command(const Bench& b, long long i, bool move_links, double press_m, Pose* cmd,
             std::vector<Pose>* link_cmd) {
  const double phase = (i % 2 == 0) ? 1.0 : -1.0;
  *cmd = b.E0;
  cmd->translation().y() += 1e-4 * phase;
  cmd->translation().z() += phase > 0 ? press_m : -0.25 * press_m;
  link_cmd->resize(b.links.size());
  for (std::size_t k = 0; k < b.links.size(); ++k) {
    (*link_cmd)[k] = b.link0[k];
    if (move_links) (*link_cmd)[k].translation().x() += 1e-4 * phase;
  }
}

void run(benchmark::State& state, Bench (*make)(), bool move_links, double press_m) {
  Bench b = make();
  World& w = *b.world;
  QueryRecorder recorder;
  w.set_query_recorder(&recorder);
  test::StepTimings timings;
  Pose cmd;
  std::vector<Pose> link_cmd;
  const DistanceEngine& engine = w.distance_engine();
  long long i = 0;
  double status_count[4] = {0, 0, 0, 0};
  std::size_t contacts = 0;
  int queries = 0;
  for (auto _ : state) {
    command(b, i, move_links, press_m, &cmd, &link_cmd);
    const auto t0 = Clock::now();
    const StepResult& r = w.step(cmd, link_cmd);
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(r.fraction);
    contacts = r.contacts.size();
    status_count[static_cast<int>(r.status)]++;
    queries = r.distance_queries;
    timings.add(state, test::micros(t0, t1), engine, recorder.last(), r.status == StepStatus::stopped_at_contact);
    ++i;
  }
  for (int pass = 1; pass < test::StepTimings::kPasses; ++pass) {
    Bench again = make();
    QueryRecorder again_recorder;
    again.world->set_query_recorder(&again_recorder);
    test::StepTimings::Pass p = timings.new_pass();
    for (long long k = 0; k < i; ++k) {
      command(again, k, move_links, press_m, &cmd, &link_cmd);
      const auto t0 = Clock::now();
      const StepResult& r = again.world->step(cmd, link_cmd);
      const auto t1 = Clock::now();
      p.add_step(test::micros(t0, t1), again.world->distance_engine(), again_recorder.last(),
                 r.status == StepStatus::stopped_at_contact);
    }
    timings.add_pass(std::move(p));
  }
  timings.report(state, engine);
  state.counters["fcl_calls_per_step"] = queries;
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["steps_ok"] = status_count[0];
  state.counters["steps_stopped"] = status_count[1];
  state.counters["steps_refused"] = status_count[2];
  state.counters["refined_fraction"] =
      static_cast<double>(engine.stats().refined) / std::max<long long>(1, engine.stats().calls);
}

void BM_StepBlockTableWall(benchmark::State& state) {
  run(state, make_a, false, 0.0);
}

void BM_Step30ObjectsPlusLinks(benchmark::State& state) {
  run(state, make_b, true, 2e-4);
}

// Context: bare FCL distance for every monitored pair (no culling) in scene (b).
void BM_BareFclAllMonitoredPairs30Objects(benchmark::State& state) {
  Bench b = make_b();
  World& w = *b.world;
  const DistanceEngine& engine = w.distance_engine();
  std::vector<std::pair<int, Pose>> moving, env;
  for (std::size_t i = 0; i < w.body_count(); ++i) {
    const std::string& n = w.body_name(static_cast<int>(i));
    const bool is_moving = n == "block" || n.rfind("link", 0) == 0;
    (is_moving ? moving : env).push_back({static_cast<int>(i), w.body_pose(static_cast<int>(i))});
  }
  // Shape handles follow body order (one piece each).
  Eigen::Vector3d pa, pb;
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    double sink = 0;
    for (const auto& m : moving) {
      for (const auto& e : env) sink += engine.bare_fcl_distance(m.first, m.second, e.first, e.second, &pa, &pb);
    }
    benchmark::DoNotOptimize(sink);
    const double t = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    state.SetIterationTime(t * 1e-6);
    us.push_back(t);
  }
  state.counters["median_us"] = percentile(us, 0.5);
  state.counters["p99_us"] = percentile(us, 0.99);
  state.counters["pairs"] = static_cast<double>(moving.size() * env.size());
}

BENCHMARK(BM_StepBlockTableWall)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Step30ObjectsPlusLinks)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BareFclAllMonitoredPairs30Objects)->UseManualTime()->Iterations(300)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
