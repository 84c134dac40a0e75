// Small sweeps end to end (tools/sweep/sweep.h), as `teleprog sweep` runs them: every row and
// field of the CSV; move-and-wait against the seed's Eq. 1 and teleprogramming against Eq. 3 from
// the measured t and n; resuming; shards merged into the file the whole grid makes.
#include "tools/sweep/sweep.h"

#include "tools/run/run.h"
#include "tools/sweep/generated_task.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace teleprog::sweep {
namespace {

namespace fs = std::filesystem;
const std::string kSrc = TELEPROG_SOURCE_DIR;

/// A fresh folder under the build tree with `config` written into it as sweep.yaml's source.
std::string fresh_dir(const std::string& name) {
  setenv("TELEPROG_ROOT", TELEPROG_SOURCE_DIR, 1);  // the robot file of generated tasks
  const fs::path dir = fs::path(TELEPROG_BINARY_DIR) / "sweep_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string write_config(const std::string& dir, const std::string& text) {
  const std::string path = dir + "/config.yaml";
  std::ofstream(path) << text;
  return path;
}

SweepSummary sweep(const std::string& config, const std::string& out, int shard = 1, int shards = 1) {
  SweepOptions o;
  o.config = config;
  o.out_dir = out;
  o.jobs = 2;
  o.shard = shard;
  o.shards = shards;
  std::ostringstream progress;
  return run_sweep(o, progress);
}

double cell(const Row& r, const std::string& c) { return std::stod(r.at(c)); }

// The issue's CI sweep: two delays x two policies x one scenario with injected errors. A task of
// 200 motions of 1 s with n = 20 (about 10 errors): long enough that the round trip every task
// pays (Eq. 3 has none: its n -> infinity limit is T_task) and the operator's redo after each
// error (~1 s of the restarted step before its stream leaves) stay within Eq. 3's 15 %.
const char* kEquationsGrid = R"(name: equations
max_time_s: 5000
max_recoveries: 1000
grids:
  - scenarios:
      - generated: {motions: [200], motion_s: 1.0}
    policies: [move-and-wait, teleprogramming]
    links:
      - {profile: SRC/configs/links/seed_tau10.yaml, tau_s: [2, 5]}
    faults: {n: [20]}
)";

std::string with_src(std::string text) {
  for (std::size_t at; (at = text.find("SRC")) != std::string::npos;) text.replace(at, 3, kSrc);
  return text;
}

TEST(Sweep, MoveAndWaitFollowsEquation1AndTeleprogrammingEquation3GivenTheMeasuredTAndN) {
  const std::string dir = fresh_dir("equations");
  const std::string config = write_config(dir, with_src(kEquationsGrid));
  const SweepSummary s = sweep(config, dir + "/out");
  EXPECT_EQ(s.ran, 4u);
  EXPECT_EQ(s.failed, 0u);
  const ResultsTable t = read_results(dir + "/out/results.csv");
  ASSERT_EQ(t.rows.size(), 4u);
  for (const Row& r : t.rows) {
    for (const auto& c : result_columns()) {
      if (c == "error" || c == "failure_reason") continue;  // empty on success
      EXPECT_FALSE(r.at(c).empty()) << r.at("key") << ": " << c;
    }
    ASSERT_EQ(r.at("status"), "ok") << r.at("error");
    // The seed's formulas, from this row's measured figures (not from its eq columns).
    const double tau = cell(r, "one_way_delay_s"), t_s = cell(r, "t_s");
    const double N = cell(r, "motions_done") + cell(r, "motions_failed");
    const double errors = cell(r, "errors_detected"), n = N / std::max(1.0, errors);
    const double measured = cell(r, "task_time_s");
    EXPECT_GT(errors, 3) << "the injected errors happen";
    EXPECT_NEAR(t_s, 1.0, 0.05) << "the generated task's elementary motions take 1 s";
    if (r.at("grid_policy") == "move-and-wait") {
      const double eq1 = (1 + 2 * tau / t_s) * N * t_s;
      EXPECT_NEAR(measured / eq1, 1.0, 0.10) << r.at("key");
      EXPECT_NEAR(cell(r, "eq1_s"), eq1, 1e-3 * eq1);
    } else {
      const double eq3 = (1 + 2 * tau / (n * t_s)) * N * t_s;
      EXPECT_NEAR(measured / eq3, 1.0, 0.15) << r.at("key");
      EXPECT_NEAR(cell(r, "eq3_s"), eq3, 1e-3 * eq3);
    }
  }
  // Resuming: everything is there, nothing runs again, the file stays as it is.
  std::ifstream before(dir + "/out/results.csv");
  const std::string text((std::istreambuf_iterator<char>(before)), std::istreambuf_iterator<char>());
  const SweepSummary again = sweep(config, dir + "/out");
  EXPECT_EQ(again.skipped, 4u);
  EXPECT_EQ(again.ran, 0u);
  std::ifstream after(dir + "/out/results.csv");
  EXPECT_EQ(text, std::string((std::istreambuf_iterator<char>(after)), std::istreambuf_iterator<char>()));
}

// Cheap runs for the bookkeeping: a written program over two delays, a scenario that fails by
// design (table_miss: its guarded approach misses and a program does not recover).
const char* kCheapGrid = R"(name: cheap
grids:
  - scenarios:
      - {file: SRC/scenarios/table_touch.yaml, program: SRC/scenarios/table_touch.tp}
      - {file: SRC/scenarios/table_miss.yaml, program: SRC/scenarios/table_touch.tp}
    policies: [teleprogramming, move-and-wait]
    links:
      - {profile: SRC/configs/links/earth_moon.yaml, tau_s: [0.5, 1]}
)";

/// A results file with the columns that measure the machine blanked.
std::vector<Row> comparable(const std::string& path) {
  std::vector<Row> rows = read_results(path).rows;
  for (auto& r : rows) {
    for (auto& [c, v] : r) {
      if (is_wall_clock_column(c)) v.clear();
    }
  }
  return rows;
}

TEST(Sweep, AShardPairMergesIntoTheWholeGridsFileAndAFailedRunIsARowWithItsReason) {
  const std::string dir = fresh_dir("shards");
  const std::string config = write_config(dir, with_src(kCheapGrid));
  sweep(config, dir + "/whole");
  EXPECT_EQ(sweep(config, dir + "/one", 1, 2).ran, 4u);
  EXPECT_EQ(sweep(config, dir + "/two", 2, 2).ran, 4u);
  merge_sweeps({dir + "/two", dir + "/one"}, dir + "/merged");
  const auto whole = comparable(dir + "/whole/results.csv");
  ASSERT_EQ(whole.size(), 8u);
  EXPECT_EQ(comparable(dir + "/merged/results.csv"), whole);
  EXPECT_TRUE(fs::exists(dir + "/merged/sweep.yaml"));
  for (const Row& r : whole) {
    if (r.at("grid_scenario").find("table_miss") == std::string::npos) {
      EXPECT_EQ(r.at("status"), "ok") << r.at("key") << ": " << r.at("error");
    } else {
      EXPECT_EQ(r.at("status"), "failed");
      EXPECT_NE(r.at("error").find("failed"), std::string::npos) << r.at("error");
      EXPECT_TRUE(r.at("task_time_s").empty()) << "no task time for a failed task";
    }
  }
}

TEST(Sweep, AGeneratedTasksJumpedRunIsTheSteppedRunToTheMillisecond) {
  // Free space, no contact: jumping leaves the physics exactly as stepping through the waits.
  const std::string dir = fresh_dir("jump");
  const std::string task = dir + "/motions_8_t1.yaml";
  std::ofstream(task) << generated_task_yaml({8, 1.0}, kSrc + "/configs/robots/puma560.yaml");
  run::RunOptions o;
  o.scenario = task;
  o.link = kSrc + "/configs/links/seed_tau10.yaml";
  o.delay_s = 1.0;
  o.policy = "move-and-wait";
  const run::RunOutcome stepped = run::run_scenario_outcome(o);
  o.jump_idle = true;
  const run::RunOutcome jumped = run::run_scenario_outcome(o);
  EXPECT_GT(jumped.jumped_steps, 8 * 1000) << "most of each 2 s round trip is jumped";
  ASSERT_TRUE(stepped.report.summary.success);
  EXPECT_EQ(stepped.report.summary.task_time_s, jumped.report.summary.task_time_s);
  EXPECT_EQ(stepped.report.downlink_bytes, jumped.report.downlink_bytes);
  EXPECT_EQ(stepped.report.summary.stats.uplink_bytes, jumped.report.summary.stats.uplink_bytes);
  EXPECT_NEAR(*stepped.report.final_pose_error_m, *jumped.report.final_pose_error_m, 1e-6);
}

}  // namespace
}  // namespace teleprog::sweep
