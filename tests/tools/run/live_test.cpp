// The live session in process: the scripted operator of scenarios/table_slide.yaml works in
// the station's virtual world, the station generates and sends the commands, the simulated
// workcell executes them across the in-memory link; and a remote error (a guarded approach that
// misses a table lower than its maximum overtravel) is recovered by rollback, model update and a
// re-run of the failed plan step.
#include "common/config/config.h"
#include "common/link_profile/link_profile.h"
#include "common/scenario/scenario.h"
#include "idl/dds/dds_endpoint.h"
#include "operator_station/app/station_driver.h"
#include "operator_station/session/station_session.h"
#include "remote_workcell/app/workcell_runner.h"
#include "tools/run/rig.h"
#include "tools/run/run.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

namespace teleprog::run {
namespace {

const std::string kScenario = TELEPROG_SOURCE_DIR "/scenarios/table_slide.yaml";

RunOptions options(const std::string& scenario, const std::string& link) {
  RunOptions o;
  o.scenario = scenario;
  o.link = std::string(TELEPROG_SOURCE_DIR "/configs/links/") + link + ".yaml";
  o.max_time_s = 300;
  return o;
}

/// table_slide.yaml with the table's truth offset replaced, written next to the original (the
/// robot file path is relative to the scenario's folder).
std::string with_table_offset(double dz_m, const std::string& tag) {
  std::ifstream in(kScenario);
  std::stringstream text;
  text << in.rdbuf();
  const std::string out_text = std::regex_replace(
      text.str(), std::regex(R"(dxyz_m: \[0\.0, 0\.0, -0\.002\])"),
      "dxyz_m: [0.0, 0.0, " + std::to_string(dz_m) + "]");
  EXPECT_NE(out_text, text.str()) << "the truth offset line of table_slide.yaml changed";
  const std::string path = TELEPROG_BINARY_DIR "/live_test_" + tag + ".yaml";
  std::ofstream(path) << out_text;
  return path;
}

TEST(LiveRun, TheVirtualWristStartsWhereTheWorkcellsFlangeStarts) {
  const auto s = scenario::load_scenario(kScenario);
  const geometry::Pose X_WE = session::model_of(s).X_WE0;
  // The workcell's own start (its simulated flange before any step, FK of its q0): the same
  // pose to the IK's round-off.
  const workcell::WorkcellRunner wc(s, s.robot.model);
  const geometry::Pose X_WE_remote = wc.observe().X_WE;
  EXPECT_NEAR((X_WE.translation() - X_WE_remote.translation()).norm(), 0, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(X_WE.linear().transpose() * X_WE_remote.linear()).angle(), 0, 1e-9);
  EXPECT_NEAR(X_WE.linear().col(2).dot(-geometry::Vector3::UnitZ()), 1.0, 1e-12);  // flange down
  // The tool box's bottom face is at the finger tips: 0.05625 + 0.025 + 0.07 m along z6.
  const auto tool = session::tool_object(0.06, X_WE);
  const auto X_ET = X_WE.inverse() * tool.X_WO;
  double z_max = -1;
  for (const auto& v : tool.shape.vertices()) z_max = std::max(z_max, (X_ET * v).z());
  EXPECT_NEAR(z_max, 0.15125, 1e-9);
}

TEST(LiveRun, TheLivePlanSucceedsOverLanAndEarthMoonWithEveryGeneratedStreamExecuted) {
  for (const char* link : {"lan", "earth_moon"}) {
    const std::string out = TELEPROG_BINARY_DIR "/live_test_commands.tp";
    auto o = options(kScenario, link);
    o.commands_out = out;
    const auto r = run_scenario(o);
    EXPECT_TRUE(r.summary.success) << link << ": " << r.summary.failure_reason;
    EXPECT_EQ(r.summary.stats.errors_detected, 0u) << link;
    EXPECT_EQ(r.summary.stats.recoveries, 0u) << link;
    // Every generated command was sent and confirmed done.
    EXPECT_GT(r.summary.stats.commands_sent, 5u) << link;
    EXPECT_EQ(r.summary.stats.commands_executed, r.summary.stats.commands_sent) << link;
    EXPECT_GT(r.summary.operator_time_s, 2.0) << link;  // ~0.06 + 0.02 + 0.05 + 0.06 m at 0.05 m/s
    EXPECT_GT(r.summary.task_time_s.value_or(-1), r.summary.operator_time_s) << link;
    // The generated program contains the guarded approach and the slide.
    std::ifstream in(out);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_NE(text.str().find("GuardForce"), std::string::npos) << text.str();
    EXPECT_NE(text.str().find("Slide"), std::string::npos) << text.str();
    std::remove(out.c_str());
  }
}

TEST(LiveRun, AMissedGuardIsRecoveredByRollbackModelUpdateAndRetry) {
  // 10 mm lower than modelled: beyond the guarded move's 4 mm maximum overtravel.
  const std::string path = with_table_offset(-0.010, "miss");
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(path, link));
    EXPECT_TRUE(r.summary.success) << link << ": " << r.summary.failure_reason;
    EXPECT_EQ(r.summary.stats.errors_detected, 1u) << link;
    EXPECT_EQ(r.summary.stats.recoveries, 1u) << link;
  }
  std::remove(path.c_str());
}

TEST(LiveRun, TheReportCarriesTheVirtualWorldFigures) {
  const auto r = run_scenario(options(kScenario, "lan"));
  ASSERT_TRUE(r.summary.success) << r.summary.failure_reason;
  ASSERT_TRUE(r.unwanted_collisions && r.max_penetration_m && r.final_pose_error_m && r.final_pose_error_rad);
  EXPECT_EQ(*r.unwanted_collisions, 0u);
  EXPECT_EQ(*r.max_penetration_m, 0.0) << "the virtual world never interpenetrates";
  // The virtual wrist and the real flange end within a centimetre and a few degrees: the truth
  // moved the table by 2 mm, the trajectory filter's tunnel is 2 mm, the wrist is compliant.
  EXPECT_LT(*r.final_pose_error_m, 0.01);
  EXPECT_LT(*r.final_pose_error_rad, 0.05);
}

TEST(LiveRun, AMoveOutOfTheArmsReachIsRefusedAndTheFailedStepSaysWhy) {
  // table_slide.yaml with its first target 1.2 m in front of the robot, beyond the PUMA's reach
  // (~0.86 m to the wrist centre); the tool itself is free all the way there.
  std::ifstream in(kScenario);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = std::regex_replace(text.str(), std::regex(R"(xyz_m: \[0\.65, -0\.15, 0\.24\])"),
                                        "xyz_m: [1.2, -0.15, 0.24]");
  yaml = std::regex_replace(yaml, std::regex(R"(speed_m_per_s: 0\.05)"), "speed_m_per_s: 0.05\n    timeout_s: 15");
  ASSERT_NE(yaml, text.str()) << "the first target of table_slide.yaml changed";
  const std::string path = TELEPROG_BINARY_DIR "/live_test_reach.yaml";
  std::ofstream(path) << yaml;
  const auto r = run_scenario(options(path, "lan"));
  std::remove(path.c_str());
  EXPECT_FALSE(r.summary.success);
  ASSERT_TRUE(r.arm_refusals.has_value());
  EXPECT_EQ(*r.arm_refusals, 1u) << "one episode of refusals: the operator keeps pushing at the limit";
  EXPECT_EQ(r.unwanted_collisions.value_or(99), 0u);
  EXPECT_NE(r.summary.failure_reason.find("timeout"), std::string::npos) << r.summary.failure_reason;
  EXPECT_NE(r.summary.failure_reason.find("workspace"), std::string::npos) << r.summary.failure_reason;
  EXPECT_EQ(r.max_penetration_m.value_or(1), 0.0);
}

TEST(LiveRun, SameSeedGivesTheSameReportWallTimeAside) {
  auto a = run_scenario(options(kScenario, "leo_tdrss"));
  auto b = run_scenario(options(kScenario, "leo_tdrss"));
  a.wall_time_s = b.wall_time_s = 0;
  EXPECT_EQ(station::to_json(a), station::to_json(b));
}

/// The in-process rig of teleprog run with the station kept, so that its session can be inspected.
struct Driven {
  std::unique_ptr<station::Station> station;
  std::vector<supervisor::RemoteError> errors;
  bool finished = false;
  const session::StationSession& session() const { return *station->live(); }
};

Driven drive(const scenario::Scenario& s, const std::string& link) {
  const auto profile = link::load_profile(std::string(TELEPROG_SOURCE_DIR "/configs/links/") + link + ".yaml");
  Driven d;
  d.station = station::make_station(s, std::nullopt, station::options_for("teleprogramming", profile, &dds::link_frame_size));
  InProcessRig rig(s, profile, *d.station);
  d.finished = rig.run(300);
  d.errors = rig.errors();
  return d;
}

double table_top_z(const session::StationSession& session) {
  const auto* table = session.model().find("table");
  EXPECT_NE(table, nullptr);
  return table ? table->X_WO.translation().z() + 0.025 : 0.0;  // box 0.05 m high
}

TEST(LiveRun, TheSensedTablePoseCorrectsTheModelOnceTheToolHasLiftedOff) {
  const auto s = scenario::load_scenario(kScenario);
  EXPECT_NEAR(session::model_of(s).scene.find("table")->X_WO.translation().z() + 0.025, 0.07, 1e-12);
  const Driven d = drive(s, "lan");
  ASSERT_TRUE(d.finished);
  const session::StationSession& session = d.session();
  EXPECT_TRUE(session.summary().success) << session.summary().failure_reason;
  EXPECT_TRUE(d.errors.empty());
  // The guarded approach's EnvironmentUpdate carries the true table (2 mm lower); the session
  // applies it after lift-off (the last step moves away from the table). The workcell reports
  // the pose of its Bullet body (settled on the floor within a micrometre or so).
  EXPECT_NEAR(table_top_z(session), 0.068, 1e-4);
}

TEST(LiveRun, RollbackPutsTheVirtualWristWhereTheWorkcellStoppedAndTheTableWhereItWasSensed) {
  const std::string path = with_table_offset(-0.010, "model");
  const auto s = scenario::load_scenario(path);
  const Driven d = drive(s, "earth_moon");
  std::remove(path.c_str());
  ASSERT_TRUE(d.finished);
  const session::StationSession& session = d.session();
  const auto summary = session.summary();
  EXPECT_TRUE(summary.success) << summary.failure_reason;
  EXPECT_EQ(session.figures().recoveries, 1);
  ASSERT_EQ(d.errors.size(), 1u);
  const auto& e = d.errors.front();
  EXPECT_EQ(e.op, "Move");
  // The failed guarded move is the generated approach; it stopped at its maximum overtravel
  // (4 mm past the modelled top at z = 0.07), i.e. with the finger tips ~ 0.066 above a table
  // whose top is truly at 0.06: flange at 0.066 + 0.15125 (give or take the servo's 1 mm).
  EXPECT_NEAR(e.X_WE.p_m[2], 0.066 + 0.15125, 1.5e-3);
  EXPECT_NEAR(table_top_z(session), 0.06, 1e-4);
  // Commands sent after the failed one were dropped (the operator was ahead by a round trip);
  // every other command, including all generated after the resume, was done.
  std::uint64_t dropped = 0;
  for (const auto& c : session.commands()) {
    dropped += c.state == supervisor::CommandState::kDropped || c.state == supervisor::CommandState::kDiscarded;
  }
  EXPECT_EQ(dropped, e.dropped.size());
  EXPECT_EQ(summary.stats.commands_executed + 1 + dropped, summary.stats.commands_sent);
}

}  // namespace
}  // namespace teleprog::run

namespace teleprog::run {
namespace {

const station::ObjectError& final_error(const station::RunReport& r, const std::string& object) {
  static const station::ObjectError none{};
  if (!r.final_object_errors) return none;
  for (const auto& e : *r.final_object_errors) {
    if (e.object == object) return e;
  }
  return none;
}

// Each scenario's truth makes one generated guarded motion fail at the remote; the station must
// roll back (the grasped object still in the hand), update its model and finish the task.
void expect_one_recovery(const station::RunReport& r, const char* link) {
  EXPECT_TRUE(r.summary.success) << link << ": " << r.summary.failure_reason;
  EXPECT_EQ(r.summary.stats.errors_detected, 1u) << link;
  EXPECT_EQ(r.summary.stats.recoveries, 1u) << link;
  EXPECT_EQ(r.unwanted_collisions.value_or(99), 0u) << link;
}

TEST(LiveScenarios, PickAndPlacePutsTheBlockOnTheStandAfterOneRecoveryOverLanAndEarthMoon) {
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(TELEPROG_SOURCE_DIR "/scenarios/pick_and_place.yaml", link));
    expect_one_recovery(r, link);
    EXPECT_EQ(r.max_penetration_m.value_or(1), 0.0) << link;
    const auto& block = final_error(r, "block");
    ASSERT_EQ(block.object, "block") << link;
    // Really on the stand: the stand's true top is z = 0.098, the block's half height 0.025;
    // 2 mm covers the wrist's compliance and the release. And where the model has it.
    EXPECT_NEAR(block.true_xyz_m[0], 0.74, 0.005) << link;
    EXPECT_NEAR(block.true_xyz_m[2], 0.098 + 0.025, 0.002) << link;
    EXPECT_LT(block.position_error_m, 0.002) << link;
  }
}

TEST(LiveScenarios, PegInHoleTouchesTheSensedFixtureAndTheRemoteInsertsThePeg) {
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(TELEPROG_SOURCE_DIR "/scenarios/peg_in_hole.yaml", link));
    expect_one_recovery(r, link);
    const auto& peg = final_error(r, "peg");
    ASSERT_EQ(peg.object, "peg") << link;
    // In the hole (centre x = 0.73, y = -0.15, 0.5 mm clearance per side) and 15 mm below the
    // true plate top (z = 0.110): centre at 0.110 - 0.015 + 0.03, within the depth tolerance.
    EXPECT_NEAR(peg.true_xyz_m[0], 0.73, 0.001) << link;
    EXPECT_NEAR(peg.true_xyz_m[1], -0.15, 0.001) << link;
    EXPECT_NEAR(peg.true_xyz_m[2], 0.110 - 0.015 + 0.03, 0.002) << link;
  }
}

TEST(LiveScenarios, CornerSlideMeetsTheSensedWallAndLeavesTheBlockInTheTrueCorner) {
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(TELEPROG_SOURCE_DIR "/scenarios/corner_slide.yaml", link));
    expect_one_recovery(r, link);
    EXPECT_EQ(r.max_penetration_m.value_or(1), 0.0) << link;
    const auto& block = final_error(r, "block");
    ASSERT_EQ(block.object, "block") << link;
    // Against the true wall (face x = 0.72, half width 0.025) within 1 mm, on the table (top
    // 0.07), slid about 5 cm along the corner from y = -0.15 (the slide stops short by the
    // wrist's lag under friction: 5 mm allowed), flat.
    EXPECT_NEAR(block.true_xyz_m[0], 0.72 - 0.025, 0.001) << link;
    EXPECT_NEAR(block.true_xyz_m[1], -0.20, 0.005) << link;
    EXPECT_NEAR(block.true_xyz_m[2], 0.07 + 0.025, 0.001) << link;
    EXPECT_LT(block.orientation_error_rad, 0.01) << link;
  }
}

TEST(LiveScenarios, PushAlongWallPushesTheTrueBlockEightCentimetresAlongTheWall) {
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(TELEPROG_SOURCE_DIR "/scenarios/push_along_wall.yaml", link));
    expect_one_recovery(r, link);
    EXPECT_EQ(r.max_penetration_m.value_or(1), 0.0) << link;
    const auto& block = final_error(r, "block");
    ASSERT_EQ(block.object, "block") << link;
    // From its true x = 0.668 pushed 8 cm (3 mm: the finger's lag and the release), still by the
    // wall (centre 0.025 from its face at y = -0.20; 1 mm for the wall's friction turning it a
    // little), on the table; the model within 3 mm of it. The plan pushes in one stream (0.1 m/s):
    // a push split in two restarts from rest against the wall and sometimes walks the block
    // 2.8 mm off it (y -0.1722, 0.074 rad), which these bounds are meant to catch.
    EXPECT_NEAR(block.true_xyz_m[0], 0.668 + 0.08, 0.003) << link;
    EXPECT_NEAR(block.true_xyz_m[1], -0.175, 0.001) << link;
    EXPECT_NEAR(block.true_xyz_m[2], 0.095, 0.0005) << link;
    EXPECT_LT(block.position_error_m, 0.003) << link;
  }
}

TEST(LiveScenarios, TumbleTipsTheBlockOverAndLeavesItFlatOnTheTruePlate) {
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(TELEPROG_SOURCE_DIR "/scenarios/tumble.yaml", link));
    expect_one_recovery(r, link);
    EXPECT_EQ(r.max_penetration_m.value_or(1), 0.0) << link;
    const auto& block = final_error(r, "block");
    ASSERT_EQ(block.object, "block") << link;
    // Flat on the true plate (top 0.098, half height 0.025) near where it was set down, and where
    // the model has it (within 1 mm and 0.01 rad).
    EXPECT_NEAR(block.true_xyz_m[2], 0.098 + 0.025, 0.0005) << link;
    EXPECT_NEAR(block.true_xyz_m[0], 0.60, 0.005) << link;
    EXPECT_NEAR(block.true_xyz_m[1], -0.22, 0.01) << link;
    EXPECT_LT(block.position_error_m, 0.001) << link;
    EXPECT_LT(block.orientation_error_rad, 0.01) << link;
  }
}

TEST(LiveScenarios, PushWithBlockPushesTheTrueBlockWithAHeldBlock) {
  // The pusher is a grasped object: while pushing, the virtual world carries both blocks on the
  // hand with their contacts wanted (World::set_monitoring), and releases the pushed one on the
  // decisive pull.
  for (const char* link : {"lan", "earth_moon"}) {
    const auto r = run_scenario(options(TELEPROG_SOURCE_DIR "/scenarios/push_with_block.yaml", link));
    expect_one_recovery(r, link);
    const auto& block = final_error(r, "block");
    ASSERT_EQ(block.object, "block") << link;
    // From its true x = 0.668 pushed 4 cm (the pusher's lag and the release: 3 mm), on the
    // table, and where the model has it (3 mm: the kinematic model cannot predict the pushed
    // block's sideways slip, seed §6.4.1; with the decisive 0.1 m/s push the error stayed within
    // 2.3 mm over lan, earth_moon, seed_tau10 with delays and seeds varied, 3.3 mm at worst when
    // the operator's tremor seed was varied too, 1 run in 96).
    EXPECT_NEAR(block.true_xyz_m[0], 0.668 + 0.04, 0.003) << link;
    EXPECT_NEAR(block.true_xyz_m[2], 0.095, 0.0005) << link;
    EXPECT_LT(block.position_error_m, 0.003) << link;
    const auto& pusher = final_error(r, "pusher");
    ASSERT_EQ(pusher.object, "pusher") << link;
    EXPECT_NEAR(pusher.true_xyz_m[2], 0.095, 0.0005) << link;  // set back down on the table
  }
}

TEST(LiveScenarios, OverTheAcousticLinkALateEnvironmentAnswerDoesNotMoveTheBlockBackInTheModel) {
  // On acoustic_1mile the answer to the station's environment request is slow, so the station
  // asks again; the second answer arrives after the retried slide and the release. It is then
  // as old as any update and must not put the block back where the failed slide left it (48 mm
  // from where it really ended, before the mend).
  const auto r = run_scenario(options(TELEPROG_SOURCE_DIR "/scenarios/corner_slide.yaml", "acoustic_1mile"));
  EXPECT_TRUE(r.summary.success) << r.summary.failure_reason;
  const auto& block = final_error(r, "block");
  ASSERT_EQ(block.object, "block");
  EXPECT_NEAR(block.true_xyz_m[0], 0.72 - 0.025, 0.001);
  EXPECT_LT(block.position_error_m, 0.003);
}

}  // namespace
}  // namespace teleprog::run
