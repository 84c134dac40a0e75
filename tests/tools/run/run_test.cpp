#include "tools/run/run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace teleprog::run {
namespace {

RunOptions options(const std::string& link, const std::string& policy = "teleprogramming") {
  RunOptions o;
  o.scenario = TELEPROG_SOURCE_DIR "/scenarios/table_touch.yaml";
  o.link = std::string(TELEPROG_SOURCE_DIR "/configs/links/") + link + ".yaml";
  o.policy = policy;
  return o;
}

TEST(RunInProcess, TheDefaultScenarioSucceedsOverLanAndEarthMoon) {
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(link));
    EXPECT_TRUE(r.summary.success) << link << ": " << r.summary.failure_reason;
    EXPECT_EQ(r.summary.stats.commands_executed, 13u);
    EXPECT_EQ(r.summary.stats.errors_detected, 0u);
    EXPECT_GT(r.summary.stats.uplink_bytes, 0u);
    EXPECT_GT(r.downlink_bytes, 0u);
  }
}

TEST(RunInProcess, TheDelayAddsAboutOneRoundTripToTheTeleprogrammedTask) {
  const auto lan = run_scenario(options("lan"));
  const auto moon = run_scenario(options("earth_moon"));
  // Commands stream without waiting: the delay costs one round trip (2 x 1.28 s), not one per
  // command. 0.3 s covers the link's serialisation and the start handshake's rounding to 1 ms.
  EXPECT_NEAR(moon.summary.task_time_s.value() - lan.summary.task_time_s.value(), 2.56, 0.3);
}

TEST(RunInProcess, SameSeedGivesTheSameReportWallTimeAside) {
  auto a = run_scenario(options("leo_tdrss"));
  auto b = run_scenario(options("leo_tdrss"));
  a.wall_time_s = b.wall_time_s = 0;
  EXPECT_EQ(station::to_json(a), station::to_json(b));
}

TEST(RunInProcess, MoveAndWaitIsSlowerByTheFactorEquations1And3Predict) {
  const auto tp = run_scenario(options("earth_moon"));
  const auto mw = run_scenario(options("earth_moon", "move-and-wait"));
  ASSERT_TRUE(tp.summary.success && mw.summary.success);
  const double tau = 1.28;
  const double t = mw.summary.stats.mean_command_duration_s;  // elementary command time
  const double N = 5;                                         // elementary motions of the program
  // Eq. 1 (move-and-wait): (1 + 2 tau / t) T_task with T_task = N t.
  const double predicted_mw = (1 + 2 * tau / t) * N * t;
  // Eq. 3 (teleprogramming, no error: n = N): (1 + 2 tau / (n t)) T_task, the operator's time in
  // the virtual world being T_task.
  const double T_task = tp.summary.operator_time_s;
  const double predicted_tp = (1 + 2 * tau / (N * T_task / N)) * T_task;
  const double measured_ratio = mw.summary.task_time_s.value() / tp.summary.task_time_s.value();
  const double predicted_ratio = predicted_mw / predicted_tp;
  EXPECT_GT(measured_ratio, 1.3);
  // Within 20 %: the equations leave out the last command's execution after its arrival and
  // the non-motion commands' turn-arounds.
  EXPECT_NEAR(measured_ratio, predicted_ratio, 0.2 * predicted_ratio)
      << "measured " << measured_ratio << " predicted " << predicted_ratio;
  EXPECT_NEAR(mw.summary.task_time_s.value(), predicted_mw, 0.15 * predicted_mw);
}

TEST(RunInProcess, ARemoteGuardFailureIsDetectedAndReported) {
  auto o = options("lan");
  o.scenario = TELEPROG_SOURCE_DIR "/scenarios/table_miss.yaml";
  o.program = TELEPROG_SOURCE_DIR "/scenarios/table_touch.tp";
  const auto r = run_scenario(o);
  EXPECT_FALSE(r.summary.success);
  EXPECT_EQ(r.summary.stats.errors_detected, 1u);
  EXPECT_NE(r.summary.failure_reason.find("guard not met"), std::string::npos) << r.summary.failure_reason;
}

TEST(RunOptions, BadInputNamesTheFile) {
  auto o = options("earth_moon");
  o.link = "/nonexistent/link.yaml";
  EXPECT_THROW(run_scenario(o), std::runtime_error);
  o = options("earth_moon");
  o.mode = "parallel";
  try {
    run_scenario(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown mode 'parallel' (expected distributed or in-process)");
  }
}

}  // namespace
}  // namespace teleprog::run
