// Filter step cost per mode with 1, 2, 3 constraints, and the full station loop rate on a
// 30-object scene (table, wall and 28 fixed boxes; the held cube slides on the table).
#include "operator_station/filter/filter.h"
#include "operator_station/master/station_loop.h"
#include "tests/operator_station/master/station_scene.h"

#include <benchmark/benchmark.h>

#include <random>

namespace {

using namespace teleprog;
using filter::Constraint;
using filter::Mode;
using geometry::Vector3;

filter::ConstraintSet constraints(int n) {
  filter::ConstraintSet c;
  auto make = [](const Vector3& n_W, const Vector3& p, world::ContactType t, const Vector3& e) {
    Constraint k;
    k.n_W = n_W.normalized();
    k.p_EoC_W = p;
    k.type = t;
    k.e_W = e;
    k.object2 = 1;
    return k;
  };
  c.push_back(make(Vector3::UnitZ(), Vector3(0, 0, -0.15), world::ContactType::face_face, Vector3::Zero()));
  if (n > 1) c.push_back(make(-Vector3::UnitX(), Vector3(0.058, -0.04, -0.1), world::ContactType::edge_face, Vector3::UnitZ()));
  if (n > 2) c.push_back(make(-Vector3(0.2, 1, 0), Vector3(0, 0.05, -0.1), world::ContactType::vertex_face, Vector3::Zero()));
  return c;
}

void BM_Filter(benchmark::State& state) {
  const Mode mode = static_cast<Mode>(state.range(0));
  filter::FilterInput in;
  in.mode = mode;
  in.constraints = constraints(static_cast<int>(state.range(1)));
  in.X_WE = geometry::make_pose_rpy(Vector3(0, 0, 0.2), Vector3(0.1, 0.2, 0.3));
  in.push.active = true;
  in.push.n_p_W = -Vector3::UnitX();
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1e-3);
  std::vector<geometry::Displacement> cmds(256);
  for (auto& d : cmds) d = {Vector3(g(rng), g(rng), g(rng)), Vector3(g(rng), g(rng), g(rng))};
  filter::FilterOutput out;
  std::size_t i = 0;
  for (auto _ : state) {
    in.delta_E = cmds[i++ & 255];
    filter::filter_step(in, out);
    benchmark::DoNotOptimize(out.filtered);
  }
  state.SetLabel(std::string(filter::to_string(mode)) + " x" + std::to_string(state.range(1)));
}
BENCHMARK(BM_Filter)
    ->ArgsProduct({{static_cast<int>(Mode::free_general), static_cast<int>(Mode::freeze),
                    static_cast<int>(Mode::slide), static_cast<int>(Mode::pivot), static_cast<int>(Mode::push)},
                   {1, 2, 3}});

void BM_StationLoop(benchmark::State& state) {
  station_test::CornerSceneOptions o;
  o.clutter = 28;  // + table + wall = 30 environment objects
  o.box_center_W = Vector3(0.0, 0, 0.0501);
  world::World w = station_test::make_corner_world(o);
  master::LoopParams p;
  p.period_s = 0.001;
  p.device.half_extents_m = Vector3(1, 1, 1);
  master::KinestheticLoop loop(w, p);
  master::HandleSample s;
  s.wrench_H.f = Vector3(0, 0, -5);
  for (int k = 0; k < 200 && loop.last_world().constraints.empty(); ++k) loop.step(s);
  loop.modes().select(filter::Mode::slide);
  int k = 0;
  for (auto _ : state) {
    // Slide back and forth on the table between the clutter and the wall.
    s.wrench_H.f = Vector3(((k++ / 2000) % 2) ? -3.0 : 3.0, 0.5, -5);
    benchmark::DoNotOptimize(loop.step(s));
  }
  state.counters["loop_Hz"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["contacts"] = static_cast<double>(loop.last_world().constraints.size());
}
BENCHMARK(BM_StationLoop)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
