// The station session driven through its API alone, as any operator client drives it: a handle
// reading and events in, the output out; the link side with hand-made downlink messages (no
// workcell), so every remote reaction is the test's own.
#include "common/lang/printer.h"
#include "common/scenario/scenario.h"
#include "operator_station/session/station_session.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>
#include <stdexcept>

namespace teleprog::session {
namespace {

using geometry::Pose;
using geometry::Vector3;

// table_slide: the flange points down at (0.65, -0.15, 0.30); the tool box's bottom (the finger
// tips) is 0.15125 m below it, 0.07875 m above the table top (z = 0.07).
const std::string kTableSlide = TELEPROG_SOURCE_DIR "/scenarios/table_slide.yaml";
const std::string kPickAndPlace = TELEPROG_SOURCE_DIR "/scenarios/pick_and_place.yaml";

SessionConfig config_for_tests() {
  SessionConfig c;
  c.site.loop.period_s = 1.0 / 30.0;
  c.site.loop.device.half_extents_m = Vector3(0.6, 0.6, 0.6);  // no reindexing needed
  c.site.loop.device.max_twist_rad = 2.0;
  return c;
}

/// A session on a scenario's model with the clock in the test's hands.
struct Bench {
  explicit Bench(const std::string& scenario_path)
      : scenario(scenario::load_scenario(scenario_path)), session(model_of(scenario), config_for_tests()) {
    session.poll(now_s);  // starts the session's clock
  }
  /// Advances to the next cycle and runs it with `in` (now_s and the step mark filled in here).
  const SessionOutput& cycle(SessionInput in, int step_id = 0) {
    now_s = session.next_cycle_s();
    record(session.poll(now_s));
    in.now_s = now_s;
    in.step.id = step_id;
    const SessionOutput& out = session.step(in);
    record(out);
    return out;
  }
  void record(const SessionOutput& out) {
    for (const auto& s : out.streams) streams.push_back(s);
    for (const auto& c : out.command_changes) changes.emplace_back(c.seq, c.state);
  }
  /// A handle force along the handle's z [N]: with the flange pointing down, +z of H moves E
  /// down in W (E and H are aligned by the default scaling).
  static SessionInput push_z(double f_N) {
    SessionInput in;
    in.op.handle.wrench_H.f = Vector3(0, 0, f_N);
    return in;
  }
  /// Selects slide (a contact mode lets a decisive pull lift off, seed §6.3.6), then pulls up.
  void lift_off(int cycles) {
    SessionInput select = push_z(-5.5);
    select.op.events.push_back({master::OperatorEventKind::select_mode, filter::Mode::slide, "", {}});
    cycle(select);
    for (int k = 1; k < cycles; ++k) cycle(push_z(-5.5));
  }
  /// Cycles with a downward force until the tool touches something (at most max_cycles).
  const SessionOutput& approach(int step_id = 0, int max_cycles = 200) {
    for (int k = 0; k < max_cycles; ++k) {
      if (!cycle(push_z(5.5), step_id).seen.contacts.empty()) break;
    }
    return session.output();
  }
  /// The seq of the last guarded Move submitted (the approach into the contact).
  std::pair<std::uint64_t, std::uint64_t> guarded_move() const {
    std::pair<std::uint64_t, std::uint64_t> found{0, 0};
    for (const auto& s : streams) {
      for (std::size_t i = 0; i < s.stream.commands.size(); ++i) {
        if (s.stream.commands[i].op == lang::Op::kMove) found = {s.id, s.first_seq + i};
      }
    }
    return found;
  }

  scenario::Scenario scenario;
  StationSession session;
  double now_s = 0.0;
  std::vector<SubmittedStream> streams;
  std::vector<std::pair<std::uint64_t, supervisor::CommandState>> changes;  // as the outputs reported them
};

transport::CommandStatus failed_status(std::uint64_t stream_id, std::uint64_t seq, const Pose& X_WE) {
  transport::CommandStatus s;
  s.header = {"workcell", 1, 0.0};
  s.stream_id = stream_id;
  s.seq = seq;
  s.state = transport::CommandStatus::State::kFailed;
  s.ack_seq = seq;
  s.reason = "guard not met within max displacement";
  const Eigen::Quaterniond q(X_WE.linear());
  s.achieved_pose.p_m = {X_WE.translation().x(), X_WE.translation().y(), X_WE.translation().z()};
  s.achieved_pose.q_wxyz = {q.w(), q.x(), q.y(), q.z()};
  return s;
}

transport::EnvironmentUpdate table_sensed(double dz_m, const std::string& reason, std::uint64_t related_seq) {
  transport::EnvironmentUpdate u;
  u.header = {"workcell", 1, 0.0};
  u.reason = reason;
  u.related_seq = related_seq;
  transport::ObjectPose o;
  o.name = "table";
  o.X_WO.p_m = {0.65, -0.15, 0.045 + dz_m};
  o.sensed = true;
  u.objects.push_back(o);
  return u;
}

bool has_control(const std::vector<transport::Message>& messages, transport::OperatorControl::Kind kind) {
  for (const auto& m : messages) {
    if (const auto* c = std::get_if<transport::OperatorControl>(&m); c && c->kind == kind) return true;
  }
  return false;
}

double table_z(const StationSession& s) { return s.model().find("table")->X_WO.translation().z(); }

TEST(StationSession, AHandleForceMovesTheToolDownUntilItTouchesTheTableAndTheModeFreezes) {
  Bench b(kTableSlide);
  const double z0 = b.session.output().seen.X_WE.translation().z();
  const SessionOutput& out = b.approach();
  ASSERT_FALSE(out.seen.contacts.empty());
  EXPECT_EQ(out.seen.body_names[static_cast<std::size_t>(out.seen.contacts.front().f2.object)], "table");
  EXPECT_EQ(out.seen.mode, filter::Mode::freeze);  // a new contact freezes (seed §6.3.5)
  // Stopped at epsilon (1e-4 m) above the table top; the contact tolerance is 1e-7 m.
  EXPECT_NEAR(z0 - out.seen.X_WE.translation().z(), 0.07875 - 1e-4, 1e-6);
  // The approach went out as a guarded Move (the stream closes when the contact is added).
  bool guarded = false;
  for (const auto& s : b.streams) {
    for (const auto& c : s.stream.commands) guarded = guarded || c.op == lang::Op::kGuardForce;
  }
  EXPECT_TRUE(guarded);
}

TEST(StationSession, StepWithoutACycleDueThrows) {
  Bench b(kTableSlide);
  SessionInput in;
  in.now_s = b.now_s;  // the first cycle is one period later
  EXPECT_FALSE(b.session.cycle_due(b.now_s));
  EXPECT_THROW(b.session.step(in), std::logic_error);
}

TEST(StationSession, EveryStreamIsReportedByExactlyOneCallAndEveryCommandChangeOnce) {
  Bench b(kTableSlide);
  b.approach();
  b.lift_off(30);
  SessionInput done;
  done.task_done = true;  // flushes the lift-off's open stream
  b.cycle(done);
  EXPECT_EQ(b.session.output().phase, Phase::kFinished);
  ASSERT_GE(b.streams.size(), 2u);
  std::set<std::uint64_t> ids;
  for (const auto& s : b.streams) EXPECT_TRUE(ids.insert(s.id).second) << "stream " << s.id << " reported twice";
  // Every command was reported as sent, once: no workcell answers, so nothing else changed.
  std::set<std::uint64_t> sent;
  for (const auto& [seq, state] : b.changes) {
    EXPECT_EQ(state, supervisor::CommandState::kSent) << "seq " << seq;
    EXPECT_TRUE(sent.insert(seq).second) << "seq " << seq << " reported twice";
  }
  EXPECT_EQ(sent.size(), b.session.commands().size());
}

TEST(StationSession, ASensedPoseIsAppliedOnlyOnceTheToolTouchesNothing) {
  Bench b(kTableSlide);
  b.approach();
  const double z_model = table_z(b.session);
  b.session.receive(table_sensed(-0.002, "contact", 1000), b.now_s);
  for (int k = 0; k < 3; ++k) b.cycle(SessionInput{});  // resting on the table: still in contact
  ASSERT_FALSE(b.session.output().seen.contacts.empty());
  EXPECT_EQ(table_z(b.session), z_model) << "moving the surface under the contact would break it";
  b.lift_off(20);
  ASSERT_TRUE(b.session.output().seen.contacts.empty());
  EXPECT_NEAR(table_z(b.session), z_model - 0.002, 1e-12);
}

/// The workcell's error report of a failed command: the failure's alert with the sensed table.
transport::Alert error_report(std::uint64_t stream_id, std::uint64_t seq, const Pose& X_WE, double table_dz_m) {
  transport::Alert a;
  a.header = {"workcell", 1, 0.0};
  a.severity = transport::Alert::Severity::kError;
  a.code = "guard_not_met";
  a.stream_id = stream_id;
  a.seq = seq;
  a.X_WE = failed_status(stream_id, seq, X_WE).achieved_pose;
  a.environment = true;
  a.objects = table_sensed(table_dz_m, "error", seq).objects;
  return a;
}

/// A session whose guarded approach into the table failed at the remote 4 mm below where the
/// model put the contact (the table is lower), before the station has heard of it.
struct FailedApproach {
  FailedApproach() : b(kTableSlide) {
    b.approach(/*step_id=*/1);
    std::tie(stream_id, seq) = b.guarded_move();
    X_WE_remote = b.session.output().seen.X_WE;
    X_WE_remote.translation().z() -= 0.004;
  }
  /// The recovery is complete: the operator restarts step 1 from the remote's pose, the table
  /// where it was sensed (dz below the model).
  void expect_recovered(const SessionOutput& out, double table_dz_m) const {
    EXPECT_EQ(out.phase, Phase::kRunning);
    EXPECT_EQ(out.recoveries, 1);
    ASSERT_TRUE(out.restart_step.has_value());
    EXPECT_EQ(*out.restart_step, 1);
    EXPECT_TRUE(has_control(out.uplink, transport::OperatorControl::Kind::kResume));
    EXPECT_NEAR(table_z(b.session), 0.045 + table_dz_m, 1e-12);
    EXPECT_LT((out.seen.X_WE.translation() - X_WE_remote.translation()).norm(), 1e-9);
  }
  Bench b;
  std::uint64_t stream_id = 0, seq = 0;
  Pose X_WE_remote;
};

TEST(StationSession, ARemoteErrorWithItsErrorReportRollsBackAndReleasesTheOperatorInTheSamePoll) {
  FailedApproach f;
  ASSERT_NE(f.seq, 0u);
  f.b.session.receive(failed_status(f.stream_id, f.seq, f.X_WE_remote), f.b.now_s);
  f.b.session.receive(error_report(f.stream_id, f.seq, f.X_WE_remote, -0.010), f.b.now_s);
  const SessionOutput& out = f.b.session.poll(f.b.now_s);
  ASSERT_TRUE(out.remote_error.has_value());
  EXPECT_EQ(out.remote_error->seq, f.seq);
  EXPECT_FALSE(has_control(out.uplink, transport::OperatorControl::Kind::kRequestEnvironment))
      << "the report carries the environment: no second round trip";
  f.expect_recovered(out, -0.010);
}

TEST(StationSession, AnErrorReportThatArrivesBeforeTheFailedStatusIsKeptForIt) {
  FailedApproach f;
  f.b.session.receive(error_report(f.stream_id, f.seq, f.X_WE_remote, -0.010), f.b.now_s);
  EXPECT_EQ(f.b.session.poll(f.b.now_s).phase, Phase::kRunning) << "no error before its status";
  f.b.session.receive(failed_status(f.stream_id, f.seq, f.X_WE_remote), f.b.now_s + 0.01);
  f.expect_recovered(f.b.session.poll(f.b.now_s + 0.01), -0.010);
}

TEST(StationSession, AFailedStatusWaitsForItsErrorReportAndTheReportReleasesTheOperator) {
  FailedApproach f;
  f.b.session.receive(failed_status(f.stream_id, f.seq, f.X_WE_remote), f.b.now_s);
  const SessionOutput& held = f.b.session.poll(f.b.now_s);
  EXPECT_EQ(held.phase, Phase::kAwaitingEnvironment);
  EXPECT_FALSE(has_control(held.uplink, transport::OperatorControl::Kind::kRequestEnvironment));
  EXPECT_FALSE(f.b.session.cycle_due(f.b.now_s + 1.0)) << "the operator is held";
  const double later_s = f.b.now_s + 0.5 * SessionConfig{}.report_timeout_s;  // the report trails its status
  EXPECT_FALSE(has_control(f.b.session.poll(later_s).uplink, transport::OperatorControl::Kind::kRequestEnvironment));
  f.b.session.receive(error_report(f.stream_id, f.seq, f.X_WE_remote, -0.010), later_s);
  f.expect_recovered(f.b.session.poll(later_s), -0.010);
}

TEST(StationSession, WithoutItsErrorReportTheSessionAsksForTheEnvironmentAndRecoversOnTheAnswer) {
  FailedApproach f;
  f.b.session.receive(failed_status(f.stream_id, f.seq, f.X_WE_remote), f.b.now_s);
  f.b.session.poll(f.b.now_s);
  const double timeout_s = f.b.now_s + SessionConfig{}.report_timeout_s + 0.001;  // the report was lost
  const SessionOutput& asked = f.b.session.poll(timeout_s);
  EXPECT_EQ(asked.phase, Phase::kAwaitingEnvironment);
  EXPECT_TRUE(has_control(asked.uplink, transport::OperatorControl::Kind::kRequestEnvironment));
  f.b.session.receive(table_sensed(-0.010, "request", f.seq), timeout_s + 2.56);
  f.expect_recovered(f.b.session.poll(timeout_s + 2.56), -0.010);
}

TEST(StationSession, AFailureInferredFromTheWorkcellStateAsksForTheEnvironmentAtOnce) {
  FailedApproach f;
  transport::WorkcellState state;  // status and report lost: the workcell is in error after seq - 1
  state.header = {"workcell", 1, 0.0};
  state.controller = transport::WorkcellState::Controller::kError;
  state.last_done_seq = f.seq - 1;
  state.X_WE = failed_status(f.stream_id, f.seq, f.X_WE_remote).achieved_pose;
  f.b.session.receive(state, f.b.now_s);
  const SessionOutput& asked = f.b.session.poll(f.b.now_s);
  ASSERT_TRUE(asked.remote_error.has_value());
  EXPECT_TRUE(asked.remote_error->inferred);
  EXPECT_TRUE(has_control(asked.uplink, transport::OperatorControl::Kind::kRequestEnvironment));
  f.b.session.receive(table_sensed(-0.010, "request", f.seq), f.b.now_s + 2.56);
  f.expect_recovered(f.b.session.poll(f.b.now_s + 2.56), -0.010);
}

TEST(StationSession, ARollbackThatLeavesAContactStepWithoutItsContactRestartsFromItsFallback) {
  Bench b(kTableSlide);
  for (int k = 0; k < 5; ++k) b.cycle(Bench::push_z(5.5), /*step_id=*/0);  // the approach begins
  SessionInput sliding = Bench::push_z(5.5);
  sliding.step = {1, /*needs_contact=*/true, /*fallback=*/0};
  for (int k = 0; k < 200 && b.session.output().seen.contacts.empty(); ++k) {
    sliding.now_s = b.session.next_cycle_s();
    b.now_s = sliding.now_s;
    b.session.poll(b.now_s);
    for (const auto& s : b.session.step(sliding).streams) b.streams.push_back(s);
  }
  const auto [stream_id, seq] = b.guarded_move();
  ASSERT_NE(seq, 0u);
  Pose X_WE_remote = b.session.output().seen.X_WE;
  X_WE_remote.translation().z() += 0.003;  // stopped 3 mm above the model: no contact there
  b.session.receive(failed_status(stream_id, seq, X_WE_remote), b.now_s);
  b.session.poll(b.now_s);
  b.session.receive(error_report(stream_id, seq, X_WE_remote, 0.0), b.now_s + 1);
  const SessionOutput& out = b.session.poll(b.now_s + 1);
  ASSERT_TRUE(out.restart_step.has_value());
  EXPECT_EQ(*out.restart_step, 0) << "a slide cannot restart without its contact: back to the approach";
}

TEST(StationSession, AGraspSendsTheFingerFeaturesTheLanguageNamesAndTheBlockRidesOnE) {
  Bench b(kPickAndPlace);
  SessionInput grasp;
  grasp.op.events.push_back({master::OperatorEventKind::grasp, filter::Mode::free_general, "block", {}});
  const SessionOutput& out = b.cycle(grasp);
  EXPECT_EQ(out.seen.held, "block");
  std::string text;
  for (const auto& s : b.streams) {
    for (const auto& c : s.stream.commands) text += lang::print(c) + "\n";
  }
  EXPECT_NE(text.find("Grasp (block.side1, block.side2)"), std::string::npos) << text;
  const Pose X_WO0 = out.seen.pose_of("block");
  for (int k = 0; k < 10; ++k) b.cycle(Bench::push_z(-5.5));  // lift
  const Pose X_WO1 = b.session.output().seen.pose_of("block");
  EXPECT_GT(X_WO1.translation().z() - X_WO0.translation().z(), 0.005);
}

TEST(StationSession, AScenarioObjectNamedLikeTheToolIsRejected) {
  SessionModel m = model_of(scenario::load_scenario(kTableSlide));
  m.scene.objects.front().name = kToolName;
  EXPECT_THROW(StationSession(m, config_for_tests()), std::invalid_argument);
}

TEST(StationSession, ANegativeRecoveryLimitIsRejectedNamingTheField) {
  SessionConfig c = config_for_tests();
  c.max_recoveries = -1;
  try {
    StationSession s(model_of(scenario::load_scenario(kTableSlide)), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_recoveries"), std::string::npos) << e.what();
  }
}

/// A WorkcellState sent at sent_s with the flange pointing down at p_W and ack_seq.
transport::WorkcellState workcell_state(double sent_s, std::uint64_t ack_seq, const Vector3& p_W) {
  transport::WorkcellState st;
  st.header = {"workcell", 1, sent_s};
  st.ack_seq = ack_seq;
  st.last_done_seq = ack_seq > 2 ? ack_seq - 2 : 0;
  st.X_WE.p_m = {p_W.x(), p_W.y(), p_W.z()};
  st.X_WE.q_wxyz = {0, 1, 0, 0};  // rpy (pi, 0, 0): the flange down
  return st;
}

const transport::OperatorControl* find_control(const std::vector<transport::Message>& messages,
                                               transport::OperatorControl::Kind kind) {
  for (const auto& m : messages) {
    if (const auto* c = std::get_if<transport::OperatorControl>(&m); c && c->kind == kind) return c;
  }
  return nullptr;
}

TEST(StationSession, AStationThatFindsTheWorkcellMidMissionHoldsTheOperatorAndJoinsFromTheWorkcellsState) {
  using Kind = transport::OperatorControl::Kind;
  Bench b(kTableSlide);
  const Vector3 p_W(0.60, -0.10, 0.25);  // where the old station's commands left the flange
  b.session.receive(workcell_state(0.4, 7, p_W), 0.5);
  const SessionOutput* out = &b.session.poll(0.5);
  EXPECT_EQ(out->phase, Phase::kJoining);
  const transport::OperatorControl* ask = find_control(out->uplink, Kind::kResync);
  ASSERT_NE(ask, nullptr);
  EXPECT_EQ(ask->stream_id, SessionConfig{}.incarnation);
  EXPECT_FALSE(b.session.cycle_due(5.0)) << "the operator is held";
  EXPECT_EQ(find_control(b.session.poll(5.0).uplink, Kind::kResync), nullptr) << "not before the timeout";
  EXPECT_NE(find_control(b.session.poll(10.6).uplink, Kind::kResync), nullptr) << "asked again (no answer)";
  // The answer: the table sensed 2 mm low, then the state taken with it. A state older than the
  // answer does not complete it.
  transport::EnvironmentUpdate answer = table_sensed(-0.002, "resync", 7);
  answer.header.sent_s = 11.0;
  b.session.receive(workcell_state(10.9, 7, p_W), 12.0);
  b.session.receive(answer, 12.0);
  EXPECT_EQ(b.session.poll(12.0).phase, Phase::kJoining);
  b.session.receive(workcell_state(11.0, 7, p_W), 12.1);
  out = &b.session.poll(12.1);
  EXPECT_EQ(out->phase, Phase::kRunning);
  const transport::OperatorControl* resume = find_control(out->uplink, Kind::kResume);
  ASSERT_NE(resume, nullptr);
  EXPECT_EQ(resume->seq, std::uint64_t{1} << 32) << "above anything the old station can have in the link";
  EXPECT_LT((out->seen.X_WE.translation() - p_W).norm(), 1e-9) << "E is where the workcell holds it";
  EXPECT_NEAR(table_z(b.session), 0.043, 1e-12);
  bool told = false;
  for (const auto& a : out->alerts) told = told || a.code == "joined";
  EXPECT_TRUE(told);
  // The operator goes on; her first command is numbered from the join.
  b.now_s = 12.1;
  b.approach();
  ASSERT_FALSE(b.streams.empty());
  EXPECT_EQ(b.streams.front().first_seq, std::uint64_t{1} << 32);
}

TEST(StationSession, AStationThatSubmittedAlreadyFailsAtOnceWhenTheWorkcellAcknowledgesAnotherStationsSeqs) {
  Bench b(kTableSlide);
  b.approach();
  ASSERT_FALSE(b.streams.empty());
  const std::uint64_t next = b.session.commands().back().seq + 1;
  b.session.receive(workcell_state(b.now_s, next, Vector3(0.65, -0.15, 0.30)), b.now_s);
  const SessionOutput& out = b.session.poll(b.now_s);
  EXPECT_EQ(out.phase, Phase::kFailed);
  EXPECT_NE(out.failure.find("another station's mission"), std::string::npos) << out.failure;
  EXPECT_TRUE(out.uplink.empty()) << "nothing more goes up";
  EXPECT_TRUE(b.session.done());
  EXPECT_TRUE(b.session.poll(b.now_s + 60.0).uplink.empty()) << "not even a resend of what it sent";
}

TEST(StationSession, AStationThatFindsAFreshWorkcellStartsAtSeqOneWithoutJoining) {
  Bench b(kTableSlide);
  b.session.receive(workcell_state(0.4, 0, Vector3(0.65, -0.15, 0.30)), 0.5);
  const SessionOutput& out = b.session.poll(0.5);
  EXPECT_EQ(out.phase, Phase::kRunning);
  EXPECT_EQ(find_control(out.uplink, transport::OperatorControl::Kind::kResync), nullptr);
  b.approach();
  ASSERT_FALSE(b.streams.empty());
  EXPECT_EQ(b.streams.front().first_seq, 1u);
}

}  // namespace
}  // namespace teleprog::session
