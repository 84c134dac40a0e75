// Idle time jumped (tools/run/idle_jump.h): a run that jumps the clock over idle time gives the
// report of the run that steps the physics through it, on every shipped scenario, within the
// tolerances stated here (docs/experiments.md, "Idle time jumped"):
//  - exactly: success, every count (commands, streams, errors, recoveries, retransmissions,
//    inferred statuses) and, but for the Insert below, the bytes each way;
//  - task and operator times within 2 ms (two physics steps: the settling that jumps skip may move
//    a guard's firing by a step);
//  - final pose errors within 0.05 mm and 1 mrad, object errors within 0.05 mm (the resting
//    arm's sub-micrometre drift that a jump leaves out, grown through later contacts).
// peg_in_hole's autonomous Insert is chaotic: its spiral search's task time moves between 21.6 and
// 32.9 s with nothing but the sensor noise's seed changed (stepped, earth_moon); there only
// success and the counts are compared.
#include "tools/run/run.h"

#include <gtest/gtest.h>

#include <ostream>
#include <string>

namespace teleprog::run {
namespace {

struct Case {
  std::string scenario;  ///< scenarios/NAME.yaml
  std::string link;      ///< configs/links/NAME.yaml
  std::string policy;
  std::string program;   ///< "" or scenarios/FILE
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario << " over " << c.link << ", " << c.policy; }

std::string name_of(const testing::TestParamInfo<Case>& info) {
  return info.param.scenario + "_" + info.param.link + "_" + (info.param.policy == "move-and-wait" ? "mw" : "tp");
}

RunOutcome run(const Case& c, bool jump) {
  RunOptions o;
  o.scenario = TELEPROG_SOURCE_DIR "/scenarios/" + c.scenario + ".yaml";
  o.link = TELEPROG_SOURCE_DIR "/configs/links/" + c.link + ".yaml";
  o.policy = c.policy;
  if (!c.program.empty()) o.program = TELEPROG_SOURCE_DIR "/scenarios/" + c.program;
  o.jump_idle = jump;
  return run_scenario_outcome(o);
}

class IdleJump : public testing::TestWithParam<Case> {};

TEST_P(IdleJump, GivesTheSteppedRunsReportWithinTheStatedTolerances) {
  const RunOutcome stepped = run(GetParam(), false);
  const RunOutcome jumped = run(GetParam(), true);
  EXPECT_EQ(stepped.jumped_steps, 0);
  const auto& a = stepped.report;
  const auto& b = jumped.report;
  const auto& sa = a.summary.stats;
  const auto& sb = b.summary.stats;
  EXPECT_EQ(a.summary.success, b.summary.success);
  EXPECT_EQ(sa.commands_sent, sb.commands_sent);
  EXPECT_EQ(sa.streams_sent, sb.streams_sent);
  EXPECT_EQ(sa.commands_executed, sb.commands_executed);
  EXPECT_EQ(sa.errors_detected, sb.errors_detected);
  EXPECT_EQ(sa.recoveries, sb.recoveries);
  EXPECT_EQ(sa.retransmissions, sb.retransmissions);
  EXPECT_EQ(sa.statuses_inferred, sb.statuses_inferred);
  if (GetParam().scenario == "peg_in_hole") return;  // the Insert's spiral search (header)
  EXPECT_EQ(sa.uplink_bytes, sb.uplink_bytes);
  EXPECT_EQ(a.downlink_bytes, b.downlink_bytes);
  EXPECT_NEAR(a.summary.task_time_s.value_or(-1), b.summary.task_time_s.value_or(-1), 0.002);
  EXPECT_NEAR(a.summary.operator_time_s, b.summary.operator_time_s, 0.002);
  EXPECT_NEAR(a.final_pose_error_m.value_or(0), b.final_pose_error_m.value_or(0), 5e-5);
  EXPECT_NEAR(a.final_pose_error_rad.value_or(0), b.final_pose_error_rad.value_or(0), 1e-3);
  ASSERT_EQ(a.final_object_errors.has_value(), b.final_object_errors.has_value());
  if (!a.final_object_errors) return;
  ASSERT_EQ(a.final_object_errors->size(), b.final_object_errors->size());
  for (std::size_t i = 0; i < a.final_object_errors->size(); ++i) {
    EXPECT_NEAR((*a.final_object_errors)[i].position_error_m, (*b.final_object_errors)[i].position_error_m, 5e-5)
        << (*a.final_object_errors)[i].object;
  }
}

std::vector<Case> shipped_cases() {
  std::vector<Case> cases;
  for (const char* s : {"corner_slide", "tumble", "push_with_block", "peg_in_hole", "pick_and_place", "push_along_wall",
                        "table_slide"}) {
    cases.push_back({s, "earth_moon", "teleprogramming", ""});
    cases.push_back({s, "earth_moon", "move-and-wait", ""});
  }
  cases.push_back({"table_touch", "earth_moon", "teleprogramming", "table_touch.tp"});
  cases.push_back({"table_touch", "earth_moon", "move-and-wait", "table_touch.tp"});
  cases.push_back({"table_touch", "acoustic_1mile", "teleprogramming", "table_touch.tp"});
  cases.push_back({"table_miss", "earth_moon", "teleprogramming", "table_touch.tp"});
  cases.push_back({"table_slide", "acoustic_1mile", "teleprogramming", ""});
  cases.push_back({"pick_and_place", "leo_tdrss", "teleprogramming", ""});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(ShippedScenarios, IdleJump, testing::ValuesIn(shipped_cases()), name_of);

TEST(IdleJump, SkipsTheWaitsOfAMoveAndWaitRun) {
  // table_touch's program waits a round trip after each of its 5 motions with the tool clear of
  // the table or at rest on it: most of those 2.56 s are jumped.
  const RunOutcome jumped = run({"table_touch", "earth_moon", "move-and-wait", "table_touch.tp"}, true);
  ASSERT_TRUE(jumped.report.summary.task_time_s.has_value());
  EXPECT_GT(static_cast<double>(jumped.jumped_steps) * 1e-3, 0.25 * *jumped.report.summary.task_time_s);
}

}  // namespace
}  // namespace teleprog::run
