#pragma once
// The scripted-operator test rig: a table (top at z = table_top_m), a wall (face at x = wall_x_m)
// and a 0.1 m cube "mo" held with E 0.1 m above its centre, driven by ScriptedOperator through
// master::KinestheticLoop.

#include "common/config/config.h"
#include "common/geometry/rpy.h"
#include "operator_station/master/station_loop.h"
#include "operator_station/operator/scripted_operator.h"
#include "operator_station/world/world.h"

#include <memory>
#include <string>
#include <vector>

namespace teleprog::scripted::test {

inline world::Object box_object(const std::string& name, const Vector3& size, const Vector3& centre, bool fixed) {
  world::Object o;
  o.name = name;
  o.X_WO = geometry::make_pose_rpy(centre, Vector3::Zero());
  o.shape = world::Polyhedron::box(size);
  o.pieces = {o.shape};
  o.fixed = fixed;
  o.movable = !fixed;
  return o;
}

struct SceneOptions {
  double table_top_m = 0.0;
  double wall_x_m = 0.30;
  Vector3 cube_centre_W = Vector3(0.0, 0.0, 0.10);
  bool held = true;
};

inline world::Scene make_scene(const SceneOptions& o) {
  world::Scene scene;
  scene.objects.push_back(box_object("table", Vector3(2.0, 2.0, 0.1), Vector3(0, 0, o.table_top_m - 0.05), true));
  scene.objects.push_back(box_object("wall", Vector3(0.1, 2.0, 0.6), Vector3(o.wall_x_m + 0.05, 0, 0.3), true));
  scene.objects.push_back(box_object("mo", Vector3(0.1, 0.1, 0.1), o.cube_centre_W, false));
  return scene;
}

/// E is 0.1 m above the cube's centre, axes aligned with W.
inline std::unique_ptr<world::World> make_world(const SceneOptions& o) {
  const Pose X_WE = geometry::make_pose_rpy(o.cube_centre_W + Vector3(0, 0, 0.1), Vector3::Zero());
  auto w = std::make_unique<world::World>(make_scene(o), world::WorldParams{}, X_WE);
  if (o.held) w->grasp("mo");
  return w;
}

inline master::LoopParams loop_params() {
  master::LoopParams p;
  p.period_s = 1.0 / 30.0;  // the seed's Cartesian rate
  p.device.half_extents_m = Vector3(0.6, 0.6, 0.6);  // room for the test motions (no reindexing)
  p.device.max_twist_rad = 2.0;
  return p;
}

inline Plan plan_from(const std::string& yaml) {
  return load_plan(config::load_string(yaml, "plan.yaml").root()["plan"]);
}

/// One cycle's record.
struct Sample {
  double t_s;
  Pose X_WE;
  OperatorOutput out;
  filter::Mode mode;
  std::size_t constraints;
};

/// Applies the events of a reading as the station session does: select_mode to the loop's mode
/// controller, grasp and release to the world (the session's tool handling aside).
inline void apply_events(const master::OperatorInput& in, master::KinestheticLoop& loop, world::World& world) {
  for (const master::OperatorEvent& e : in.events) {
    switch (e.kind) {
      case master::OperatorEventKind::select_mode: loop.modes().select(e.mode); break;
      case master::OperatorEventKind::grasp: world.grasp(e.object); break;
      case master::OperatorEventKind::release: world.release(); break;
      case master::OperatorEventKind::insert: break;
    }
  }
}

/// World + loop + operator, run cycle by cycle: observe -> operator.step -> apply_events ->
/// loop.step.
struct Rig {
  std::unique_ptr<world::World> world;
  std::unique_ptr<master::KinestheticLoop> loop;
  ScriptedOperator op;
  std::vector<Sample> log;
  master::Observation seen;

  Rig(std::unique_ptr<world::World> w, Plan plan, const master::LoopParams& p = loop_params())
      : world(std::move(w)), loop(std::make_unique<master::KinestheticLoop>(*world, p)), op(std::move(plan), p) {}

  /// Replaces the model (an update after an alert): a new world, and a loop on it.
  void replace_world(std::unique_ptr<world::World> w, const master::LoopParams& p = loop_params()) {
    loop.reset();
    world = std::move(w);
    loop = std::make_unique<master::KinestheticLoop>(*world, p);
  }

  void cycle() {
    master::observe(*world, loop->last_world(), loop->modes().mode(), seen);
    const OperatorOutput& out = op.step(seen);
    apply_events(out.input, *loop, *world);
    loop->step(out.input.handle);
    log.push_back({op.time_s(), world->X_WE(), out, loop->modes().mode(), loop->last_world().constraints.size()});
  }

  /// Runs until the plan is done or failed (or max_cycles). Returns the cycles run.
  int run(int max_cycles) {
    int k = 0;
    for (; k < max_cycles && !op.done() && !op.failed(); ++k) cycle();
    return k;
  }
};

}  // namespace teleprog::scripted::test
