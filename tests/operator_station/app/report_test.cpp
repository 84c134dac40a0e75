#include "operator_station/app/report.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

namespace teleprog::station {
namespace {

RunReport example(bool success) {
  RunReport r;
  r.scenario = "scenarios/pick_and_place.yaml";
  r.program = "(live: plan of scenarios/pick_and_place.yaml)";
  r.link_profile = "earth_moon";
  r.policy = "teleprogramming";
  r.mode = "in-process";
  r.seed = 7;
  r.one_way_delay_s = 1.28;
  r.summary.success = success;
  if (success) r.summary.task_time_s = 18.873;
  r.summary.failure_reason = success ? "" : "seq 6 Move failed: guard not met";
  r.summary.operator_time_s = 15.25;
  r.summary.stats.commands_sent = 59;
  r.summary.stats.uplink_bytes = 1033;
  r.summary.stats.mean_command_duration_s = 0.5;
  r.downlink_bytes = 36994;
  r.unwanted_collisions = 0;
  r.arm_refusals = 0;
  r.max_penetration_m = 0.0;
  r.final_pose_error_m = 5.3e-4;
  r.final_pose_error_rad = 3.3e-4;
  r.final_object_errors = std::vector<ObjectError>{{"block", 3.2e-4, 1.2e-5, {0.739, -0.15, 0.123}, {0.738, -0.15, 0.123}}};
  r.wall_time_s = 0.38;
  return r;
}

TEST(RunReport, ReadReportGivesBackWhatWriteReportWrote) {
  for (bool success : {true, false}) {
    const RunReport r = example(success);
    const std::string path = TELEPROG_BINARY_DIR "/report_test.json";
    write_report(path, r);
    const RunReport back = read_report(path);
    EXPECT_EQ(to_json(back), to_json(r));
    std::remove(path.c_str());
  }
}

TEST(RunReport, AReportMissingAFieldIsRejectedNamingTheFileAndTheField) {
  try {
    report_from_json("{\"scenario\": \"s\"}", "r.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("r.json: ", 0), 0u) << what;
    EXPECT_NE(what.find("program"), std::string::npos) << what;
  }
  EXPECT_THROW(read_report("/nonexistent/r.json"), std::runtime_error);
}

TEST(RunReport, TheSummaryOfAFailedRunSaysTheTaskTimeIsNotAvailableAndWhy) {
  const std::string failed = summary_text(example(false));
  EXPECT_NE(failed.find("task time n/a (seq 6 Move failed: guard not met)"), std::string::npos) << failed;
  EXPECT_EQ(failed.find("-1"), std::string::npos) << failed;
  const std::string ok = summary_text(example(true));
  EXPECT_NE(ok.find("task time 18.87 s"), std::string::npos) << ok;
}

}  // namespace
}  // namespace teleprog::station
