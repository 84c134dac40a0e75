// `teleprog world check SCENARIO`: loads and validates the scenario as `teleprog run` does
// (run::check_scenario_file: every section, the plan against the scene, the program: it names;
// a scene-only example just its scene), then prints every object
// with its feature counts (V/E/F) and the initial contacts of each movable object. When the
// scenario has a `robot:` section (docs/scene_schema.md) it also places the robot (PUMA 560 +
// gripper, operator_station/slave) and lists the initial contacts and clearances of its links.
#include "tools/teleprog/command_registry.h"

#include "common/geometry/pose.h"
#include "operator_station/world/scene.h"
#include "operator_station/world/world.h"
#include "operator_station/slave/slave_scenario.h"
#include "tools/run/run.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

namespace {

using namespace teleprog;

int check(const std::string& path) {
  run::check_scenario_file(path);  // what a run rejects (throws: exit status 2)
  const world::Scene scene = world::load_scene_file(path);
  std::printf("scene %s: %zu objects\n", path.c_str(), scene.objects.size());
  for (const auto& o : scene.objects) {
    std::size_t pv = 0;
    for (const auto& p : o.pieces) pv += p.vertices().size();
    std::printf("  %-16s V=%zu E=%zu F=%zu %s, %zu convex piece(s) (%zu vertices), %s%s, friction %.3g",
                o.name.c_str(), o.shape.vertices().size(), o.shape.edges().size(),
                o.shape.faces().size(), o.shape.is_convex() ? "convex" : "non-convex",
                o.pieces.size(), pv, o.fixed ? "fixed" : (o.pushable ? "pushable" : "movable"),
                o.movable && o.pushable ? "+movable" : "", o.friction);
    if (o.mass_kg) std::printf(", %.3g kg", *o.mass_kg);
    std::printf("\n    pose %s\n", geometry::to_string(o.X_WO).c_str());
  }
  std::printf("wanted pairs: %zu, unwanted pairs: %zu\n", scene.wanted.size(), scene.unwanted.size());
  std::size_t total = 0;
  for (const auto& o : scene.objects) {
    if (o.fixed) continue;
    world::World w(scene, world::WorldParams{}, o.X_WO);
    w.grasp(o.name);
    const world::StepResult& r = w.evaluate();
    std::printf("initial contacts of %s: %zu%s\n", o.name.c_str(), r.contacts.size(),
                r.penetration ? "  (PENETRATING an object!)" : "");
    for (const auto& c : r.contacts) {
      std::printf("  %s with %s: %s, d = %.3g m, n = (%.4f %.4f %.4f), p = (%.4f %.4f %.4f)\n",
                  o.name.c_str(), w.body_name(c.f2.object).c_str(),
                  world::describe(c.f1, c.f2).c_str(), c.distance_m, c.n_W.x(), c.n_W.y(),
                  c.n_W.z(), c.p_W.x(), c.p_W.y(), c.p_W.z());
    }
    total += r.contacts.size();
    if (r.penetration) return 1;
  }
  const slave::SlaveScenario sc = slave::load_slave_scenario(path);
  if (sc.robot) {
    auto vs = slave::make_virtual_slave(sc);
    const slave::SlaveResult& r = vs->last();
    std::printf("robot %s: base X_WB %s\n", vs->model().name.c_str(),
                geometry::to_string(vs->X_WB()).c_str());
    std::printf("  q0 (%s) [rad]:", sc.robot->initial_configuration.empty()
                                       ? "given"
                                       : sc.robot->initial_configuration.c_str());
    for (int i = 0; i < 6; ++i) std::printf(" %.4f", vs->q()(i));
    std::printf("  branch %s\n  E (grasp frame) %s, gripper opening %.4f m\n", r.branch.c_str(),
                geometry::to_string(vs->X_WE()).c_str(), vs->opening_m());
    std::size_t robot_contacts = 0;
    for (const auto& c : r.contacts) {
      std::printf("  %s with %s: %s, d = %.3g m\n", vs->world().body_name(c.f1.object).c_str(),
                  vs->world().body_name(c.f2.object).c_str(), world::describe(c.f1, c.f2).c_str(),
                  c.distance_m);
      ++robot_contacts;
    }
    const double eps_u = vs->world().params().unwanted_epsilon_m;
    bool bad = r.penetration;
    std::printf("  link clearances (nearest scene object):\n");
    for (const auto& c : vs->clearances()) {
      const bool unwanted_contact = c.overlapping || c.distance_m <= eps_u;
      std::printf("    %-20s %-16s %s\n", c.robot_body.c_str(), c.object.empty() ? "-" : c.object.c_str(),
                  c.object.empty() ? "" : (c.overlapping ? "PENETRATING" : (std::to_string(c.distance_m) + " m" + (unwanted_contact ? "  (in contact)" : "")).c_str()));
      if (unwanted_contact) {
        bool wanted = false;
        for (const auto& p : vs->wanted()) wanted = wanted || (p.first == c.robot_body && p.second == c.object);
        if (!wanted || c.overlapping) bad = true;
      }
    }
    std::printf("initial robot contacts: %zu wanted%s\n", robot_contacts,
                bad ? ", UNWANTED contact or penetration!" : "");
    if (bad) return 1;
  }
  std::printf("ok: %zu initial contact(s)\n", total);
  return 0;
}

teleprog::cli::Registrar reg("world", [](CLI::App& app) {
  CLI::App* world_cmd = app.add_subcommand("world", "virtual world: load and check scenes");
  world_cmd->require_subcommand(1);
  CLI::App* check_cmd =
      world_cmd->add_subcommand("check", "validate a scenario's scene, print objects and contacts");
  auto path = std::make_shared<std::string>();
  check_cmd->add_option("SCENARIO", *path, "scenario YAML file")->required();
  check_cmd->callback([path] { teleprog::cli::set_exit_code(check(*path)); });
});

}  // namespace
