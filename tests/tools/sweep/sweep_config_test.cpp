// The sweep config: what a grid expands to, and errors that name the file, line, column and field.
#include "tools/sweep/sweep_config.h"

#include "common/config/config.h"

#include <gtest/gtest.h>

#include <set>

namespace teleprog::sweep {
namespace {

const std::string kGrid = R"(name: t
grids:
  - scenarios:
      - scenarios/table_slide.yaml
      - {file: scenarios/table_touch.yaml, program: scenarios/table_touch.tp}
      - generated: {motions: [10, 20]}
    policies: [move-and-wait, teleprogramming]
    links:
      - configs/links/earth_moon.yaml
      - {profile: configs/links/seed_tau10.yaml, tau_s: [0, 5]}
    seeds: [1, 2]
    faults: {n: [1, 10]}
)";

std::string error_of(const std::string& text) {
  try {
    sweep_config_from_text(text, "c.yaml");
  } catch (const config::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SweepConfig, AGridExpandsToTheProductInOrderWithOneKeyPerRun) {
  const SweepConfig c = sweep_config_from_text(kGrid, "c.yaml");
  const auto points = expand(c);
  ASSERT_EQ(points.size(), 4u * 2 * 3 * 2 * 2);  // scenarios x policies x (1 + 2 taus) x seeds x n
  std::set<std::string> keys;
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].index, i);
    keys.insert(points[i].key());
  }
  EXPECT_EQ(keys.size(), points.size());
  EXPECT_EQ(points[0].scenario.file, "scenarios/table_slide.yaml");
  EXPECT_EQ(points[0].policy, "move-and-wait");
  EXPECT_FALSE(points[0].tau_s.has_value()) << "the profile's own delay";
  EXPECT_DOUBLE_EQ(points[0].fault->p, 1.0) << "n = 1: every motion an error";
  EXPECT_DOUBLE_EQ(points[1].fault->p, 0.1);
  EXPECT_DOUBLE_EQ(*points[4].tau_s, 0.0);
  EXPECT_EQ(points.back().scenario.generated->motions, 20);
  EXPECT_EQ(points.back().scenario.label, "generated:motions=20,motion_s=1");
  EXPECT_EQ(points[24].scenario.program, "scenarios/table_touch.tp");
  EXPECT_TRUE(c.jump_idle);
}

TEST(SweepConfig, BadFieldsAreErrorsAtTheirPlace) {
  const std::string head = "name: t\ngrids:\n  - scenarios: [scenarios/table_slide.yaml]\n";
  EXPECT_EQ(error_of(head + "    policies: [move-and-wait, teleop]\n    links: [configs/links/lan.yaml]\n"),
            "c.yaml:4:31: grids[0].policies[1]: unknown policy 'teleop' (expected teleprogramming or move-and-wait)");
  EXPECT_EQ(error_of(head + "    policies: [move-and-wait]\n    links: [{profile: configs/links/lan.yaml, tau_s: [1, -2]}]\n"),
            "c.yaml:5:58: grids[0].links[0].tau_s[1]: a one-way delay must be >= 0 s, found -2.000000");
  EXPECT_EQ(error_of(head + "    policies: [move-and-wait]\n    links: [configs/links/nowhere.yaml]\n").substr(0, 44),
            "c.yaml:5:13: grids[0].links[0]: no such file");
  EXPECT_EQ(error_of(head + "    policies: [move-and-wait]\n    links: [configs/links/lan.yaml]\n    faults: {n: [0.5]}\n"),
            "c.yaml:6:18: grids[0].faults.n[0]: n (motions per error) must be >= 1, found 0.500000");
  EXPECT_EQ(error_of(head + "    policies: [move-and-wait]\n    links: [configs/links/lan.yaml]\n    faults: {n: [2], p: [0.5]}\n"),
            "c.yaml:6:13: grids[0].faults: give the injected error rate as p (per motion) or as n, not both or neither");
  EXPECT_EQ(error_of("name: t\nplots: [fig2]\ngrids: []\n"),
            "c.yaml:2:9: plots[0]: unknown plot 'fig2' (expected fig1, fig3, ratio or worked)");
  EXPECT_EQ(error_of("name: t\ngrid: []\n"),
            "c.yaml:2:1: grid: unknown key 'grid' (expected one of: name, description, max_time_s, max_recoveries, "
            "jump_idle, plots, marks, grids)");
}

}  // namespace
}  // namespace teleprog::sweep
