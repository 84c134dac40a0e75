// The live station and the workcell in one process over hard links (issue 19): heavy loss with
// duplication, reordering and outages; an 80 bit/s acoustic modem; a link that goes silent; a
// workcell restarted mid-task; a station restarted mid-task that joins the mission; thousands of
// commands. Short versions for CI; the long ones are
// tools/experiments/link_stress.py and `teleprog soak` (docs/architecture.md, "Slow and lossy links").
#include "common/link_profile/link_profile.h"
#include "common/scenario/scenario.h"
#include "idl/dds/dds_endpoint.h"
#include "operator_station/app/station_driver.h"
#include "remote_workcell/app/execution_log.h"
#include "remote_workcell/app/workcell_runner.h"
#include "tools/run/rig.h"
#include "tools/run/run.h"
#include "tools/run/soak.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

namespace teleprog::run {
namespace {

std::string scenario_path(const std::string& name) { return std::string(TELEPROG_SOURCE_DIR "/scenarios/") + name + ".yaml"; }
std::string link_path(const std::string& name) { return std::string(TELEPROG_SOURCE_DIR "/configs/links/") + name + ".yaml"; }

RunOptions options(const std::string& scenario, const std::string& link, std::uint64_t seed = 1) {
  RunOptions o;
  o.scenario = scenario_path(scenario);
  o.link = link_path(link);
  o.seed = seed;
  o.max_time_s = 3600;
  return o;
}

TEST(LinkStress, EveryLiveScenarioSucceedsOverHeavyLossDuplicationReorderingAndA60sOutage) {
  // ~33 % loss each way, 10 % duplicated, reordered, down 10-70 s (configs/links/lossy_outage.yaml);
  // one seed here, 20 per scenario in tools/experiments/link_stress.py.
  for (const char* s : {"table_slide", "corner_slide", "tumble", "push_with_block", "peg_in_hole",
                        "pick_and_place", "push_along_wall"}) {
    const auto r = run_scenario(options(s, "lossy_outage"));
    EXPECT_TRUE(r.summary.success) << s << ": " << r.summary.failure_reason;
  }
}

TEST(LinkStress, At80BitPerSecondTheDefaultScenarioSendsAtMost1Point2TimesTheBytesOfItsStreams) {
  const auto profile = link::load_profile(link_path("acoustic_80bps"));
  const auto s = scenario::load_scenario(scenario_path("table_slide"));
  auto station = station::make_station(s, std::nullopt,
                                       station::options_for("teleprogramming", profile, &dds::link_frame_size));
  InProcessRig rig(s, profile, *station);
  ASSERT_TRUE(rig.run(3600));
  const auto summary = station->summary();
  EXPECT_TRUE(summary.success) << summary.failure_reason;
  const auto& st = summary.stats;
  EXPECT_LE(static_cast<double>(st.uplink_bytes), 1.2 * static_cast<double>(st.stream_bytes))
      << st.uplink_bytes << " B up for " << st.stream_bytes << " B of streams, " << st.retransmissions
      << " retransmissions";
  // Set by the link's rate, not by resends: ~2.2 s of propagation per round trip against ~10 s
  // per 100 bytes each way (the 80 bit/s baseline protocol took 686 s and 124 resends).
  EXPECT_LT(summary.task_time_s.value_or(1e9), 200.0);
}

TEST(LinkStress, AWorkcellThatLosesTheLinkHoldsAndTheLiveSessionRecoversAfterTheOperatorsResume) {
  // Both ways down for 15 s from 6 s: the workcell's 4 s watchdog holds the robot mid-task.
  const std::string path = TELEPROG_BINARY_DIR "/link_stress_outage.yaml";
  std::ofstream(path) << "name: outage15\nuplink:\n  delay_s: 1.28\n  bandwidth_bps: 2.0e6\n"
                         "  outages: [{start_s: 6, duration_s: 15}]\ndownlink:\n  delay_s: 1.28\n"
                         "  bandwidth_bps: 2.0e6\n  outages: [{start_s: 6, duration_s: 15}]\n";
  const auto profile = link::load_profile(path);
  const auto s = scenario::load_scenario(scenario_path("table_slide"));
  auto o = station::options_for("teleprogramming", profile, &dds::link_frame_size);
  o.supervisor.heartbeat_s = 1.0;
  auto station = station::make_station(s, std::nullopt, o);
  RigOptions rig_options;
  rig_options.watchdog_s = 4.0;
  InProcessRig rig(s, profile, *station, rig_options);
  ASSERT_TRUE(rig.run(600));
  EXPECT_TRUE(station->summary().success) << station->summary().failure_reason;
  ASSERT_EQ(rig.errors().size(), 1u);
  EXPECT_NE(rig.errors()[0].reason.find("link lost"), std::string::npos) << rig.errors()[0].reason;
  EXPECT_EQ(station->summary().stats.recoveries, 1u);
  std::remove(path.c_str());
}

/// By the workcell's execution log at `log`: no command ran twice, and every command `station`
/// counts as done was done there. Returns the replay.
workcell::ExecutionReplay expect_done_once_by_the_log(const std::string& log, const station::Station& station) {
  const workcell::ExecutionReplay replay = workcell::replay_execution_log(log);
  for (const auto& [seq, n] : replay.executions) EXPECT_EQ(n, 1) << "seq " << seq;
  for (const auto& c : station.commands()) {
    if (c.state != supervisor::CommandState::kDone) continue;
    EXPECT_EQ(replay.commands.count(c.seq), 1u) << c.seq;
    if (replay.commands.count(c.seq) == 1) EXPECT_EQ(replay.commands.at(c.seq).final_event, 'D') << c.seq;
  }
  return replay;
}

/// table_slide over earth_moon with the workcell's execution log in the build tree (removed
/// before and after): the set-up of the restart tests.
struct LoggedTableSlide {
  explicit LoggedTableSlide(const std::string& log_name)
      : log(std::string(TELEPROG_BINARY_DIR "/") + log_name),
        profile(link::load_profile(link_path("earth_moon"))),
        scenario(scenario::load_scenario(scenario_path("table_slide"))) {
    std::remove(log.c_str());
  }
  ~LoggedTableSlide() { std::remove(log.c_str()); }
  /// A live station of the scenario's plan with `incarnation` (session::SessionConfig).
  std::unique_ptr<station::Station> station(std::uint64_t incarnation = 1) const {
    auto o = station::options_for("teleprogramming", profile, &dds::link_frame_size);
    o.incarnation = incarnation;
    return station::make_station(scenario, std::nullopt, o);
  }
  RigOptions rig_options() const {
    RigOptions o;
    o.execution_log = log;
    return o;
  }
  std::string log;
  link::LinkProfile profile;
  scenario::Scenario scenario;
};

TEST(LinkStress, AWorkcellRestartedMidTaskLosesNoAcknowledgedCommandAndExecutesNoneTwice) {
  const LoggedTableSlide t("link_stress_restart.log");
  auto station = t.station();
  InProcessRig rig(t.scenario, t.profile, *station, t.rig_options());
  // At 7 s the slide along the table is executing: the restart interrupts it, the station rolls
  // back and restarts the slide. (At 6 s it interrupts the first guarded Move, which covers both
  // the plan's move_to and its approach; the restarted arm is back at the start pose and the
  // scripted approach, restarted from there, runs out of its 5 cm: a limit of the recovery's
  // restart step, not of the transfer; see the issue 19 note.)
  ASSERT_FALSE(rig.run(7.0)) << "mid-task";
  rig.restart_workcell();
  ASSERT_TRUE(rig.run(600));
  EXPECT_TRUE(station->summary().success) << station->summary().failure_reason;
  ASSERT_EQ(rig.errors().size(), 1u) << "the restart interrupted a command";
  EXPECT_NE(rig.errors()[0].reason.find("restart"), std::string::npos) << rig.errors()[0].reason;
  EXPECT_EQ(expect_done_once_by_the_log(t.log, *station).boots, 2);
}

TEST(LinkStress, ARestartedStationJoinsMidTaskFromTheWorkcellsStateAndNothingRunsTwice) {
  const LoggedTableSlide t("link_stress_station_restart.log");
  auto first = t.station();
  InProcessRig rig(t.scenario, t.profile, *first, t.rig_options());
  // At 7 s the workcell has the whole task: the join stops the lift-off under way. (Joined where
  // the slide left the tool on the table, the plan, run again from its first step, a free
  // move_to, stays frozen in the contact: a scripted plan starts in free space; see the note.)
  ASSERT_FALSE(rig.run(7.0)) << "mid-task";
  // The station process restarts: a new one with a higher incarnation, the same scenario's plan.
  auto second = t.station(2);
  rig.replace_station(*second);
  const session::StationSession& session = *second->live();
  bool joining = false;
  bool done = false;
  while (!done && rig.now_s() < 60.0 && !(joining && session.output().phase == session::Phase::kRunning)) {
    joining = joining || session.output().phase == session::Phase::kJoining;
    done = rig.run(rig.now_s() + 0.01);
  }
  ASSERT_TRUE(joining) << "the workcell was mid-mission";
  ASSERT_EQ(session.output().phase, session::Phase::kRunning) << "joined";
  // The model is the workcell's as it holds still for the join (the resume is on its way).
  const geometry::Pose X_WE_remote = rig.workcell().observe().X_WE;
  EXPECT_LT((session.output().seen.X_WE.translation() - X_WE_remote.translation()).norm(), 1e-4);
  ASSERT_TRUE(rig.run(600));
  EXPECT_TRUE(second->summary().success) << second->summary().failure_reason;
  // Where the plan puts the flange, as closely as a run without the restart (3.6 mm there).
  EXPECT_LT(rig.report().final_pose_error_m.value_or(1.0), 0.01);
  expect_done_once_by_the_log(t.log, *second);
  ASSERT_FALSE(second->commands().empty());
  for (const auto& c : second->commands()) {
    EXPECT_GE(c.seq, std::uint64_t{1} << 32) << "numbered above anything the first station sent";
  }
}

/// corner_slide over earth_moon with outages aimed at what its recovery depends on. Its slide
/// fails at the workcell at 8.5 s (a guard not met); the station learns of it 1.28 s later.
supervisor::RunSummary corner_slide_with_outages(const std::string& name, const std::string& uplink_outages,
                                              const std::string& downlink_outages,
                                              std::vector<supervisor::RemoteError>& errors) {
  const std::string path = TELEPROG_BINARY_DIR "/link_stress_" + name + ".yaml";
  std::ofstream(path) << "name: " << name << "\nuplink:\n  delay_s: 1.28\n  bandwidth_bps: 2.0e6\n  outages: ["
                      << uplink_outages << "]\ndownlink:\n  delay_s: 1.28\n  bandwidth_bps: 2.0e6\n  outages: ["
                      << downlink_outages << "]\n";
  const auto profile = link::load_profile(path);
  const auto s = scenario::load_scenario(scenario_path("corner_slide"));
  auto station = station::make_station(s, std::nullopt,
                                       station::options_for("teleprogramming", profile, &dds::link_frame_size));
  InProcessRig rig(s, profile, *station);
  rig.run(900);
  errors = rig.errors();
  std::remove(path.c_str());
  return station->summary();
}

TEST(LinkStress, ARecoveryWhoseFailureReportRequestAndAnswerAreLostStillFinishes) {
  // The downlink is out while the slide fails: its failed status and its error report are lost,
  // and the station infers the failure from the next WorkcellState and asks for the environment.
  const std::string report_lost = "{start_s: 8.0, duration_s: 1.0}";
  double first_task_s = 0;
  struct Pattern {
    const char* name;
    std::string uplink, downlink;
  };
  for (const Pattern& p : {Pattern{"report_lost", "", report_lost},
                           // ... the request is lost on its way up: asked again;
                           Pattern{"request_lost", "{start_s: 10.0, duration_s: 1.5}", report_lost},
                           // ... the answer is lost on its way down: asked again.
                           Pattern{"answer_lost", "", report_lost + ", {start_s: 11.2, duration_s: 1.5}"}}) {
    std::vector<supervisor::RemoteError> errors;
    const supervisor::RunSummary summary = corner_slide_with_outages(p.name, p.uplink, p.downlink, errors);
    EXPECT_TRUE(summary.success) << p.name << ": " << summary.failure_reason;
    ASSERT_EQ(errors.size(), 1u) << p.name;
    EXPECT_TRUE(errors[0].inferred) << p.name << ": the outage took the failed status";
    EXPECT_EQ(summary.stats.recoveries, 1u) << p.name;
    // A lost request or answer is asked again one environment timeout (~7 s here) later.
    const double t_s = summary.task_time_s.value_or(0);
    if (p.uplink.empty() && p.downlink == report_lost) {
      first_task_s = t_s;
    } else {
      EXPECT_GT(t_s, first_task_s + 5.0) << p.name << ": the request went again";
    }
  }
}

/// corner_slide over lossy_outage (seed 1: a recovery, statuses inferred, resends) with the
/// station keeping `history_limit` commands (0: all): its report without the wall time, and its
/// motion counts.
std::pair<nlohmann::json, MotionCounts> corner_slide_keeping(std::size_t history_limit) {
  const auto profile = link::load_profile(link_path("lossy_outage"));
  const auto s = scenario::load_scenario(scenario_path("corner_slide"));
  auto o = station::options_for("teleprogramming", profile, &dds::link_frame_size);
  o.supervisor.history_limit = history_limit;
  auto station = station::make_station(s, std::nullopt, o);
  InProcessRig rig(s, profile, *station);
  rig.run(3600);
  if (history_limit > 0) EXPECT_GT(station->folded().commands, 0u) << "it did fold";
  nlohmann::json j = nlohmann::json::parse(station::to_json(rig.report()));
  j.erase("wall_time_s");
  return {j, count_motions(station->commands(), station->folded())};
}

TEST(LinkStress, AStationThatFoldsItsHistoryReportsExactlyWhatOneThatKeepsItAllDoes) {
  const auto [kept, kept_motions] = corner_slide_keeping(0);
  const auto [folded, folded_motions] = corner_slide_keeping(3);
  EXPECT_TRUE(kept.at("success").get<bool>());
  EXPECT_GT(kept.at("recoveries").get<int>(), 0) << "the folding crosses a recovery";
  EXPECT_EQ(folded.dump(1), kept.dump(1));
  EXPECT_EQ(folded_motions.done, kept_motions.done);
  EXPECT_EQ(folded_motions.failed, kept_motions.failed);
  EXPECT_DOUBLE_EQ(folded_motions.mean_s, kept_motions.mean_s);
}

TEST(LinkStress, FourHundredCommandsOverHeavyLossAndOutagesAreEachExecutedExactlyOnce) {
  SoakOptions o;
  o.commands = 400;  // `teleprog soak --commands 10000` for the long run
  const SoakResult r = run_soak(o);
  EXPECT_TRUE(r.station_done);
  EXPECT_EQ(r.lost, 0u);
  EXPECT_EQ(r.executed_twice, 0u);
  EXPECT_EQ(r.executed_once, r.commands);
  EXPECT_GT(r.retransmissions, 0u) << "the link did lose messages";
}

}  // namespace
}  // namespace teleprog::run
