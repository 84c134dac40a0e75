#include "remote_workcell/app/workcell_runner.h"

#include "common/lang/parser.h"
#include "common/lang/wire.h"
#include "common/robot/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

namespace teleprog::workcell {
namespace {

using State = transport::CommandStatus::State;

// A table whose top is at z = 0.07 m in front of the robot; `truth` is appended as written.
scenario::Scenario table_scenario(const std::string& name, const std::string& truth = "") {
  const std::string path = std::string(TELEPROG_BINARY_DIR) + "/" + name + ".yaml";
  std::ofstream(path) << "robot: " << TELEPROG_SOURCE_DIR << "/configs/robots/puma560.yaml\n"
                      << "scene:\n  objects:\n    - name: table\n"
                      << "      shape: {type: box, size_m: [0.6, 0.6, 0.05]}\n"
                      << "      pose: {xyz_m: [0.65, -0.15, 0.045]}\n      fixed: true\n"
                      << truth;
  return scenario::load_scenario(path);
}

robot::RobotModel puma() {
  return robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
}

std::vector<transport::Message> run_program(WorkcellRunner& runner, const std::string& text,
                                            double max_s = 20) {
  const auto parsed = lang::parse(text);
  EXPECT_TRUE(parsed.ok());
  std::vector<transport::Message> out;
  runner.step(0.2);
  for (const auto& stream : parsed.program.streams) {
    std::uint32_t index = 0;
    for (const auto& c : stream.commands) {
      auto m = runner.feed(stream.id, index++, c);
      out.insert(out.end(), m.begin(), m.end());
    }
  }
  while (!runner.idle() && !runner.halted() && runner.time_s() < max_s) {
    auto m = runner.step(0.01);
    out.insert(out.end(), m.begin(), m.end());
  }
  return out;
}

const char* kGuardedTouch =
    "Move (<0, 0, -0.05>, 0)\nGuardForce (<0, 0, F_contact>, 0)\nMove (<0, 0, -0.2>, 0)\n"
    "Move (<0, 0, 0.05>, 0)\n";

TEST(WorkcellRunner, AGuardedMoveDownStopsOnTheTableAtTheContactForce) {
  WorkcellRunner runner(table_scenario("runner_touch"), puma());
  const auto out = run_program(runner, kGuardedTouch);
  const auto& results = runner.results();
  ASSERT_EQ(results.size(), 4u);
  for (const auto& r : results) EXPECT_EQ(r.status, "done") << r.text << ": " << r.reason;
  EXPECT_EQ(results[2].termination, "guard");
  // F_contact defaults to 5 N: the guard fired at about that force (sign: tool on environment).
  EXPECT_GT(std::abs(results[2].peak_wrench[2]), 5.0);
  EXPECT_LT(std::abs(results[2].peak_wrench[2]), 15.0);
  bool env_update = false;
  for (const auto& m : out) {
    if (const auto* u = std::get_if<transport::EnvironmentUpdate>(&m)) {
      env_update = env_update || (u->reason == "contact" && !u->objects.empty() &&
                                  u->objects[0].name == "table");
    }
  }
  EXPECT_TRUE(env_update) << "the sensed table is reported after the guarded contact";
}

TEST(WorkcellRunner, AnEnvironmentRequestIsAnsweredWithTheRequestsSeq) {
  // The station matches the answer to the request it is waiting for (a late answer to a
  // repeated request is stale), so the answer echoes the request's seq.
  WorkcellRunner runner(table_scenario("runner_request"), puma());
  transport::OperatorControl c;
  c.kind = transport::OperatorControl::Kind::kRequestEnvironment;
  c.seq = 17;
  const auto out = runner.on_message(c);
  ASSERT_EQ(out.size(), 1u);
  const auto* u = std::get_if<transport::EnvironmentUpdate>(&out[0]);
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->reason, "request");
  EXPECT_EQ(u->related_seq, 17u);
  ASSERT_FALSE(u->objects.empty());
  EXPECT_EQ(u->objects[0].name, "table");
}

TEST(WorkcellRunner, AGuardedMoveThatMissesFailsDiscardsTheRestAndAlerts) {
  // In truth the table is 0.3 m lower than modelled: the guard is never met.
  WorkcellRunner runner(table_scenario("runner_miss",
                                       "truth:\n  offsets:\n    - {object: table, dxyz_m: [0, 0, -0.3]}\n"),
                        puma());
  const auto out = run_program(runner,
                               "Move (<0, 0, -0.05>, 0)\nGuardForce (<0, 0, F_contact>, 0)\n"
                               "Move (<0, 0, -0.1>, 0)\nMove (<0, 0, 0.05>, 0)\n");
  const auto& results = runner.results();
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[2].status, "failed");
  EXPECT_EQ(results[2].termination, control::to_string(control::Termination::kGuardNotMet));
  EXPECT_EQ(results[3].status, "discarded");
  EXPECT_TRUE(runner.halted());
  bool alerted = false;
  for (const auto& m : out) {
    if (const auto* a = std::get_if<transport::Alert>(&m)) {
      alerted = a->seq == 3 && a->message.find("Move (<0, 0, -0.1>, 0) failed") != std::string::npos;
    }
  }
  EXPECT_TRUE(alerted);
}

TEST(WorkcellRunner, AFailuresAlertIsTheErrorReportWithTheSensedContactAndEveryObject) {
  // The table is 8 mm lower than modelled and a block the model lacks stands on it, under the
  // gripper and wider than its open fingers: a free-space move down meets the block's top, an
  // unexpected force (safety stop).
  WorkcellRunner runner(table_scenario("runner_report",
                                       "truth:\n  offsets:\n    - {object: table, dxyz_m: [0, 0, -0.008]}\n"
                                       "  extra_objects:\n    - name: block\n"
                                       "      shape: {type: box, size_m: [0.12, 0.12, 0.06]}\n"
                                       "      pose: {xyz_m: [0.65, -0.15, 0.092]}\n      fixed: true\n"),
                        puma());
  const auto out = run_program(runner, "Move (<0, 0, -0.1>, 0)\n");
  const transport::Alert* report = nullptr;
  const transport::CommandStatus* failed = nullptr;
  for (const auto& m : out) {
    if (const auto* a = std::get_if<transport::Alert>(&m)) report = a;
    if (const auto* st = std::get_if<transport::CommandStatus>(&m); st && st->state == State::kFailed) failed = st;
  }
  ASSERT_NE(failed, nullptr);
  ASSERT_NE(report, nullptr);
  EXPECT_EQ(report->seq, failed->seq);
  EXPECT_TRUE(report->environment);
  ASSERT_EQ(report->objects.size(), 2u) << "every object of the remote site, not only the one touched";
  EXPECT_EQ(report->objects[0].name, "table");
  EXPECT_NEAR(report->objects[0].X_WO.p_m[2], 0.045 - 0.008, 1e-6);
  EXPECT_EQ(report->objects[1].name, "block");
  EXPECT_NEAR(report->objects[1].X_WO.p_m[2], 0.092, 1e-6);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(report->X_WE.p_m[i], failed->achieved_pose.p_m[i]);
  EXPECT_TRUE(report->contact.in_contact);
  EXPECT_NEAR(report->contact.p_W[2], 0.122, 0.002) << "on the block's top";
  EXPECT_GT(report->contact.n_W[2], 0.9) << "from the block up towards the tool";
}

TEST(WorkcellRunner, AnInjectedFaultFailsAMotionThatWouldSucceedAndReportsItAsAnError) {
  scenario::Scenario s = table_scenario("runner_fault");
  s.workcell.faults.probability = 0.999;
  s.workcell.faults.kinds = {scenario::FaultKind::kUnexpectedContact};
  WorkcellRunner runner(s, puma());
  const double z0_m = runner.observe().X_WE.translation().z();
  const auto out = run_program(runner, "Move (<0, 0, 0.05>, 0)\nMove (<0, 0, 0.05>, 0)\n");
  const auto& results = runner.results();
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].status, "failed");
  EXPECT_EQ(results[0].termination, control::to_string(control::Termination::kSafetyHold));
  EXPECT_NE(results[0].reason.find("injected fault: unexpected contact"), std::string::npos) << results[0].reason;
  EXPECT_EQ(results[1].status, "discarded");
  EXPECT_EQ(runner.faults().injected(), 1u);
  // It stopped part way up (between 20 % and 80 % of its planned time: the trapezoid covers less
  // of the 5 cm early on and more late) and holds there.
  const double risen_m = results[0].achieved_pose.p_m[2] - z0_m;
  EXPECT_GT(risen_m, 0.002);
  EXPECT_LT(risen_m, 0.048);
  EXPECT_NEAR(runner.observe().X_WE.translation().z(), results[0].achieved_pose.p_m[2], 1e-3);
  bool reported = false;
  for (const auto& m : out) {
    if (const auto* a = std::get_if<transport::Alert>(&m)) reported = a->environment && a->seq == results[0].seq;
  }
  EXPECT_TRUE(reported) << "an injected fault goes out with the error report like any failure";
}

TEST(WorkcellRunner, InvalidAndMalformedCommandsAreRejectedAndTheRobotDoesNotMove) {
  WorkcellRunner runner(table_scenario("runner_reject"), puma());
  runner.step(0.2);
  const auto X0 = runner.observe().X_WE;
  transport::CommandStream stream;
  stream.stream_id = 1;
  stream.first_seq = 1;
  auto slide = lang::parse_command("Slide (<0, 0.05, 0>)");
  slide.command.seq = 1;
  stream.commands.push_back(lang::to_wire(slide.command));
  auto move = lang::parse_command("Move (<0.01, 0, 0>, 0)");
  move.command.seq = 2;
  auto bad = lang::to_wire(move.command);
  bad.args[0].scalars[0].coef = std::numeric_limits<double>::quiet_NaN();
  stream.commands.push_back(bad);
  const auto out = runner.on_message(stream);
  std::vector<transport::CommandStatus> statuses;
  for (const auto& m : out) {
    if (const auto* s = std::get_if<transport::CommandStatus>(&m)) statuses.push_back(*s);
  }
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_EQ(statuses[0].state, State::kRejected);
  EXPECT_NE(statuses[0].reason.find("contact"), std::string::npos) << statuses[0].reason;
  EXPECT_EQ(statuses[1].state, State::kRejected);
  EXPECT_FALSE(statuses[1].reason.empty());
  EXPECT_EQ(statuses[1].ack_seq, 2u) << "rejected commands are still acknowledged";
  runner.step(1.0);
  EXPECT_LT((runner.observe().X_WE.translation() - X0.translation()).norm(), 1e-3);
}

TEST(WorkcellRunner, ResumeAfterAFailureExecutesTheNextStream) {
  WorkcellRunner runner(table_scenario("runner_resume",
                                       "truth:\n  offsets:\n    - {object: table, dxyz_m: [0, 0, -0.3]}\n"),
                        puma());
  run_program(runner, "GuardForce (<0, 0, F_contact>, 0)\nMove (<0, 0, -0.05>, 0)\n");
  ASSERT_TRUE(runner.halted());
  transport::OperatorControl resume;
  resume.kind = transport::OperatorControl::Kind::kResume;
  resume.seq = 3;
  runner.on_message(resume);
  EXPECT_FALSE(runner.halted());
  auto up = lang::parse_command("Move (<0, 0, 0.03>, 0)");
  up.command.seq = 3;
  runner.feed(2, 0, up.command);
  while (!runner.idle() && runner.time_s() < 20) runner.step(0.01);
  EXPECT_EQ(runner.results().back().status, "done");
}

}  // namespace
}  // namespace teleprog::workcell
