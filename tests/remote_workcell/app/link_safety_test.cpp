// The workcell over a link that loses, reorders and goes silent: a halted workcell holds what
// arrives until the operator's resume (stale copies of a resume ignored), an unanswered failure
// goes again, the link-loss watchdog holds the robot until the operator resumes, and a restart on
// the execution log loses no acknowledged command and executes none twice; a restarted station
// joins mid-mission and nothing of the old one still in the link runs.
#include "remote_workcell/app/workcell_runner.h"

#include "common/lang/parser.h"
#include "common/lang/wire.h"
#include "common/robot/robot_model.h"
#include "remote_workcell/app/execution_log.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace teleprog::workcell {
namespace {

using State = transport::CommandStatus::State;
using transport::Message;

scenario::Scenario table_scenario() {
  const std::string path = std::string(TELEPROG_BINARY_DIR) + "/link_safety_table.yaml";
  std::ofstream(path) << "robot: " << TELEPROG_SOURCE_DIR << "/configs/robots/puma560.yaml\n"
                      << "scene:\n  objects:\n    - name: table\n"
                      << "      shape: {type: box, size_m: [0.6, 0.6, 0.05]}\n"
                      << "      pose: {xyz_m: [0.65, -0.15, 0.045]}\n      fixed: true\n";
  return scenario::load_scenario(path);
}

robot::RobotModel puma() {
  return robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
}

/// A stream message of the given commands (text), numbered from first_seq.
transport::CommandStream stream(std::uint64_t id, std::uint64_t first_seq, const std::vector<std::string>& text) {
  transport::CommandStream s;
  s.stream_id = id;
  s.first_seq = first_seq;
  for (std::size_t i = 0; i < text.size(); ++i) {
    auto parsed = lang::parse_command(text[i]);
    EXPECT_TRUE(parsed.ok()) << text[i];
    parsed.command.seq = first_seq + i;
    s.commands.push_back(lang::to_wire(parsed.command));
  }
  return s;
}

transport::OperatorControl control(transport::OperatorControl::Kind kind, std::uint64_t seq) {
  transport::OperatorControl c;
  c.kind = kind;
  c.seq = seq;
  return c;
}

/// A restarted station's request to join (its incarnation in stream_id).
transport::OperatorControl join_request(std::uint64_t incarnation) {
  transport::OperatorControl c = control(transport::OperatorControl::Kind::kResync, 0);
  c.stream_id = incarnation;
  return c;
}

/// The "resync" answer among `ms` (nullptr: none).
const transport::EnvironmentUpdate* join_answer(const std::vector<Message>& ms) {
  for (const auto& m : ms) {
    if (const auto* u = std::get_if<transport::EnvironmentUpdate>(&m); u && u->reason == "resync") return u;
  }
  return nullptr;
}

std::vector<transport::CommandStatus> statuses(const std::vector<Message>& ms) {
  std::vector<transport::CommandStatus> out;
  for (const auto& m : ms) {
    if (const auto* s = std::get_if<transport::CommandStatus>(&m)) out.push_back(*s);
  }
  return out;
}

/// Steps the workcell for `seconds`; with `ping_s` > 0 the station's heartbeat arrives that often.
std::vector<Message> run_for(WorkcellRunner& w, double seconds, double ping_s = 0) {
  std::vector<Message> out;
  const double end = w.time_s() + seconds;
  double next_ping = w.time_s() + ping_s;
  while (w.time_s() < end - 1e-9) {
    if (ping_s > 0 && w.time_s() >= next_ping) {
      w.on_message(control(transport::OperatorControl::Kind::kPing, 0));
      next_ping += ping_s;
    }
    auto m = w.step(0.01);
    out.insert(out.end(), m.begin(), m.end());
  }
  return out;
}

const std::string kMiss = "GuardForce (<0, 0, F_contact>, 0)";  // with a Move up: a guard never met

TEST(LinkSafety, AHaltedWorkcellHoldsWhatArrivesAndTheResumeSaysWhereExecutionContinues) {
  WorkcellRunner w(table_scenario(), puma());
  run_for(w, 0.2);
  w.on_message(stream(1, 1, {kMiss, "Move (<0, 0, 0.01>, 0)"}));
  run_for(w, 3.0);
  ASSERT_TRUE(w.halted()) << "the guard was never met";
  // Sent before the station knew (seq 3-4), and after its resume at 5 (overtook the resume).
  EXPECT_TRUE(statuses(w.on_message(stream(2, 3, {"Move (<0, 0, 0.01>, 0)", "Move (<0, 0, 0.01>, 0)"}))).empty());
  EXPECT_TRUE(statuses(w.on_message(stream(3, 5, {"Move (<0.01, 0, 0>, 0)"}))).empty());
  // A copy of an already held message is acknowledged by its last seq (not resent).
  const auto dup = statuses(w.on_message(stream(3, 5, {"Move (<0.01, 0, 0>, 0)"})));
  ASSERT_EQ(dup.size(), 1u);
  EXPECT_EQ(dup[0].state, State::kAccepted);
  EXPECT_EQ(dup[0].seq, 5u);
  EXPECT_EQ(dup[0].ack_seq, 2u);
  const auto resumed = statuses(w.on_message(control(transport::OperatorControl::Kind::kResume, 5)));
  ASSERT_EQ(resumed.size(), 3u);
  EXPECT_EQ(resumed[0].state, State::kDiscarded);
  EXPECT_EQ(resumed[1].state, State::kDiscarded);
  EXPECT_EQ(resumed[2].seq, 5u);
  EXPECT_EQ(resumed[2].state, State::kAccepted) << "the overtaking stream runs after the resume";
  run_for(w, 2.0);
  EXPECT_EQ(w.results().back().status, "done");
}

TEST(LinkSafety, AStaleCopyOfAResumeDoesNotLiftALaterHalt) {
  WorkcellRunner w(table_scenario(), puma());
  run_for(w, 0.2);
  w.on_message(stream(1, 1, {kMiss, "Move (<0, 0, 0.01>, 0)"}));
  run_for(w, 3.0);
  w.on_message(control(transport::OperatorControl::Kind::kResume, 3));
  w.on_message(stream(2, 3, {kMiss, "Move (<0, 0, 0.01>, 0)"}));
  run_for(w, 3.0);
  ASSERT_TRUE(w.halted()) << "the second miss";
  w.on_message(control(transport::OperatorControl::Kind::kResume, 3));  // the first one, duplicated
  EXPECT_TRUE(w.halted());
  w.on_message(control(transport::OperatorControl::Kind::kResume, 5));
  EXPECT_FALSE(w.halted());
}

TEST(LinkSafety, AnUnansweredFailureGoesAgainWithBackOffUntilTheStationAsksAboutIt) {
  RunnerOptions o;
  o.failure_repeat_s = 2.0;
  WorkcellRunner w(table_scenario(), puma(), o);
  run_for(w, 0.2);
  w.on_message(stream(1, 1, {kMiss, "Move (<0, 0, 0.01>, 0)"}));
  std::vector<double> failed_at;
  for (const auto& s : statuses(run_for(w, 12.0))) {
    if (s.state == State::kFailed) failed_at.push_back(s.header.sent_s);
  }
  ASSERT_EQ(failed_at.size(), 3u) << "the failure, 2 s and 4 s later (the next after 8 s more)";
  EXPECT_NEAR(failed_at[1] - failed_at[0], 2.0, 0.02);
  EXPECT_NEAR(failed_at[2] - failed_at[1], 4.0, 0.02);
  w.on_message(control(transport::OperatorControl::Kind::kRequestEnvironment, 2));
  for (const auto& s : statuses(run_for(w, 20.0))) EXPECT_NE(s.state, State::kFailed) << "answered";
}

TEST(LinkSafety, TheWatchdogHoldsTheRobotAfterSilenceAndOnlyTheOperatorsResumeLiftsTheHold) {
  RunnerOptions o;
  o.watchdog_s = 1.0;
  WorkcellRunner w(table_scenario(), puma(), o);
  run_for(w, 0.2);
  w.on_message(stream(1, 1, {"Move (<0, 0.15, 0>, 0)"}));  // seconds of motion
  run_for(w, 0.5);
  const auto tripped = run_for(w, 1.0);  // silent since 0.2 s: trips at 1.2 s
  bool alert = false;
  for (const auto& m : tripped) {
    if (const auto* a = std::get_if<transport::Alert>(&m)) alert = alert || a->code == "link_lost";
  }
  EXPECT_TRUE(alert);
  ASSERT_TRUE(w.halted());
  EXPECT_EQ(w.results()[0].status, "failed");
  EXPECT_NE(w.results()[0].reason.find("link lost"), std::string::npos) << w.results()[0].reason;
  const geometry::Vector3 held = w.observe().X_WE.translation();
  // The link comes back: what arrives is held, the robot stays.
  w.on_message(stream(2, 2, {"Move (<0, -0.02, 0>, 0)"}));
  run_for(w, 2.0, 0.25);
  EXPECT_LT((w.observe().X_WE.translation() - held).norm(), 2e-3);
  EXPECT_EQ(w.results().size(), 1u) << "nothing executed before the resume";
  w.on_message(control(transport::OperatorControl::Kind::kResume, 2));
  run_for(w, 3.0, 0.25);
  ASSERT_EQ(w.results().size(), 2u);
  EXPECT_EQ(w.results()[1].status, "done") << w.results()[1].reason;
}

TEST(LinkSafety, ACopyOfAResumeAlreadyActedOnDoesNotLiftALaterLinkLossHold) {
  RunnerOptions o;
  o.watchdog_s = 1.0;
  WorkcellRunner w(table_scenario(), puma(), o);
  run_for(w, 0.2);
  w.on_message(stream(1, 1, {"Move (<0, 0.15, 0>, 0)"}));
  run_for(w, 1.5);  // silent: the watchdog fails seq 1
  ASSERT_TRUE(w.halted());
  w.on_message(control(transport::OperatorControl::Kind::kResume, 2));
  ASSERT_FALSE(w.halted());
  run_for(w, 2.0);  // silent and idle again: the watchdog holds once more
  // The station, not yet seeing a command after its resume acknowledged, resends it.
  w.on_message(control(transport::OperatorControl::Kind::kResume, 2));
  const geometry::Vector3 at = w.observe().X_WE.translation();
  w.on_message(stream(2, 2, {"Move (<0, 0, 0.03>, 0)"}));
  run_for(w, 2.0);
  ASSERT_EQ(w.results().size(), 2u);
  EXPECT_EQ(w.results()[1].status, "failed") << "still held: only a new resume lifts it";
  EXPECT_LT((w.observe().X_WE.translation() - at).norm(), 1e-3) << "unmoved";
}

TEST(LinkSafety, IdleWhenTheLinkWentSilentTheNextCommandToMoveIsHeldUntilTheResume) {
  RunnerOptions o;
  o.watchdog_s = 1.0;
  WorkcellRunner w(table_scenario(), puma(), o);
  run_for(w, 2.0);  // silent and idle: trips
  const geometry::Vector3 at = w.observe().X_WE.translation();
  w.on_message(stream(1, 1, {"Move (<0, 0, 0.03>, 0)"}));
  run_for(w, 2.0);
  ASSERT_EQ(w.results().size(), 1u);
  EXPECT_EQ(w.results()[0].status, "failed");
  EXPECT_LT((w.observe().X_WE.translation() - at).norm(), 1e-3) << "unmoved";
}

TEST(LinkSafety, ARestartOnTheExecutionLogLosesNoAcknowledgedCommandAndExecutesNoneTwice) {
  const std::string log = std::string(TELEPROG_BINARY_DIR) + "/link_safety_exec.log";
  std::remove(log.c_str());
  RunnerOptions o;
  o.execution_log = log;
  geometry::Vector3 before;
  {
    WorkcellRunner w(table_scenario(), puma(), o);
    run_for(w, 0.2);
    w.on_message(stream(1, 1, {"Move (<0, 0.02, 0>, 0)", "Move (<0, 0.2, 0>, 0)", "Move (<0, -0.02, 0>, 0)",
                               "Move (<0, -0.02, 0>, 0)"}));
    run_for(w, 1.5);  // the first done, the second under way
    before = w.observe().X_WE.translation();
  }  // the process dies
  const ExecutionReplay first = replay_execution_log(log);
  EXPECT_EQ(first.delivered_through, 4u);
  EXPECT_EQ(first.open(), (std::vector<std::uint64_t>{2, 3, 4}));
  WorkcellRunner w(table_scenario(), puma(), o);
  // Where the log left the arm (after seq 1), not at the scenario's start.
  EXPECT_LT((w.observe().X_WE.translation() - before).norm(), 0.1);
  const auto said = statuses(run_for(w, 0.2));
  ASSERT_EQ(said.size(), 3u);
  EXPECT_EQ(said[0].seq, 2u);
  EXPECT_EQ(said[0].state, State::kFailed) << "interrupted: it may have moved";
  EXPECT_EQ(said[1].state, State::kDiscarded);
  EXPECT_EQ(said[2].state, State::kDiscarded);
  EXPECT_TRUE(w.halted());
  // The station's resume; a copy of the old stream is a duplicate, the next one runs.
  w.on_message(control(transport::OperatorControl::Kind::kResume, 5));
  EXPECT_EQ(statuses(w.on_message(stream(1, 1, {"Move (<0, 0.02, 0>, 0)"})))[0].state, State::kAccepted);
  w.on_message(stream(2, 5, {"Move (<0, -0.01, 0>, 0)"}));
  run_for(w, 2.0);
  const ExecutionReplay after = replay_execution_log(log);
  EXPECT_EQ(after.boots, 2);
  for (const auto& [seq, n] : after.executions) EXPECT_EQ(n, 1) << "seq " << seq;
  EXPECT_EQ(after.commands.at(5).final_event, 'D');
  EXPECT_EQ(after.commands.at(1).final_event, 'D');
  EXPECT_EQ(after.commands.at(2).final_event, 'F');
}

}  // namespace
}  // namespace teleprog::workcell

namespace teleprog::workcell {
namespace {

TEST(LinkSafety, ARestartedStationJoinsMidMissionAndNothingOfTheOldStationStillInTheLinkRuns) {
  WorkcellRunner w(table_scenario(), puma());
  run_for(w, 0.2);
  // The old station: a long motion running, two more queued.
  w.on_message(stream(1, 1, {"Move (<0, 0.15, 0>, 0)", "Move (<0, 0, 0.01>, 0)", "Move (<0, 0, 0.01>, 0)"}));
  run_for(w, 0.5);
  // It dies; the new station (incarnation 2) asks to join.
  const auto joined = w.on_message(join_request(2));
  const transport::EnvironmentUpdate* answer = join_answer(joined);
  ASSERT_NE(answer, nullptr);
  EXPECT_EQ(answer->related_seq, 3u) << "the workcell's ack_seq";
  EXPECT_FALSE(answer->objects.empty()) << "the whole site";
  const transport::WorkcellState* state = nullptr;
  for (const auto& m : joined) state = state ? state : std::get_if<transport::WorkcellState>(&m);
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->ack_seq, 3u);
  EXPECT_TRUE(w.halted());
  for (const auto& m : run_for(w, 0.5)) {
    const auto* a = std::get_if<transport::Alert>(&m);
    EXPECT_FALSE(a && a->severity == transport::Alert::Severity::kError)
        << "the join's own stop is no error for the new station to recover from: " << a->code;
  }
  EXPECT_EQ(w.results()[0].status, "failed") << "the running motion stopped where it was";
  EXPECT_EQ(w.results()[1].status, "discarded");
  EXPECT_EQ(w.results()[2].status, "discarded");
  const geometry::Vector3 held = w.observe().X_WE.translation();
  // The old station's last message, still in the link, arrives: held, never run.
  EXPECT_TRUE(statuses(w.on_message(stream(2, 4, {"Move (<0, 0, 0.02>, 0)"}))).empty());
  // A copy of the join request repeats the answer (the first may be lost) and changes nothing.
  EXPECT_NE(join_answer(w.on_message(join_request(2))), nullptr);
  const std::uint64_t first = transport::join_seq(3);
  EXPECT_EQ(first, std::uint64_t{1} << 32);
  w.on_message(control(transport::OperatorControl::Kind::kResume, first));
  EXPECT_FALSE(w.halted());
  run_for(w, 1.0);
  EXPECT_LT((w.observe().X_WE.translation() - held).norm(), 1e-3) << "the old station's seq 4 never ran";
  // Late copies: of the old station's stream, its abort, the join request; an older incarnation.
  w.on_message(stream(2, 4, {"Move (<0, 0, 0.02>, 0)"}));
  w.on_message(control(transport::OperatorControl::Kind::kAbort, 5));
  EXPECT_EQ(join_answer(w.on_message(join_request(2))), nullptr) << "joined and resumed: a stale copy";
  EXPECT_EQ(join_answer(w.on_message(join_request(1))), nullptr) << "an earlier incarnation";
  EXPECT_FALSE(w.halted());
  // The new station's first command runs.
  w.on_message(stream(1, first, {"Move (<0, 0, 0.02>, 0)"}));
  run_for(w, 3.0);
  ASSERT_EQ(w.results().back().seq, first);
  EXPECT_EQ(w.results().back().status, "done") << w.results().back().reason;
  EXPECT_NEAR((w.observe().X_WE.translation() - held).z(), 0.02, 2e-3);
  for (const auto& r : w.results()) {
    if (r.seq == 4) EXPECT_EQ(r.status, "discarded") << "the old in-flight command never ran";
  }
}

TEST(LinkSafety, AWorkcellServingALongMissionKeepsNoRowOfAFinishedCommand) {
  RunnerOptions o;
  o.keep_results = false;
  WorkcellRunner w(table_scenario(), puma(), o);
  run_for(w, 0.2);
  w.on_message(stream(1, 1, {"Move (<0, 0, 0.01>, 0)", "Move (<0, 0, 0.01>, 0)", "Move (<0, 0.1, 0>, 0)"}));
  run_for(w, 1.5);
  ASSERT_EQ(w.results().size(), 1u) << "the two short moves are done; the long one runs";
  EXPECT_EQ(w.results()[0].seq, 3u);
  EXPECT_EQ(w.results()[0].status, "started");
  run_for(w, 4.0);
  EXPECT_TRUE(w.results().empty());
  EXPECT_TRUE(w.idle());
}

}  // namespace
}  // namespace teleprog::workcell
