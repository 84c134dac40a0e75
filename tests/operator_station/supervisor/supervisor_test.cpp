#include "operator_station/supervisor/supervisor.h"
#include "operator_station/supervisor/run_summary.h"

#include "common/lang/parser.h"
#include "common/lang/wire.h"

#include <gtest/gtest.h>

namespace teleprog::supervisor {
namespace {

using transport::CommandStatus;

lang::Command cmd(const std::string& text) {
  auto r = lang::parse_command(text);
  EXPECT_TRUE(r.ok()) << text;
  return r.command;
}

std::vector<lang::Command> slide_stream() {
  return {cmd("AssignMode (P, P, F, F, P, P)"), cmd("Force (<0, 0, -F_slide>, 0)"),
          cmd("Slide (<0, 0.05, 0>)")};
}

CommandStatus status(std::uint64_t seq, CommandStatus::State state, std::uint64_t ack) {
  CommandStatus s;
  s.seq = seq;
  s.state = state;
  s.ack_seq = ack;
  return s;
}

std::vector<transport::CommandStream> streams(const std::vector<transport::Message>& messages) {
  std::vector<transport::CommandStream> out;
  for (const auto& m : messages) {
    if (const auto* s = std::get_if<transport::CommandStream>(&m)) out.push_back(*s);
  }
  return out;
}

TEST(Supervisor, TeleprogrammingSendsEveryStreamAtOnceWithoutWaiting) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  EXPECT_EQ(sup.submit(slide_stream(), 0.0), 1u);
  EXPECT_EQ(sup.submit(slide_stream(), 0.1), 2u);
  const auto sent = streams(sup.step(0.1));
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0].first_seq, 1u);
  EXPECT_EQ(sent[1].first_seq, 4u);
  EXPECT_EQ(sent[1].commands.size(), 3u);
  EXPECT_TRUE(sent[0].closes_stream);
  // The wire form decodes back to the commands submitted.
  auto decoded = lang::from_wire(sent[0].commands[2]);
  ASSERT_TRUE(decoded.ok()) << decoded.error;
  EXPECT_EQ(decoded.value->op, lang::Op::kSlide);
  EXPECT_EQ(sup.stats().commands_sent, 6u);
  EXPECT_EQ(sup.stats().streams_sent, 2u);
}

TEST(Supervisor, MoveAndWaitSendsOneElementaryCommandThenWaitsForItsResult) {
  Supervisor sup({Policy::kMoveAndWait, 5.0, "station", {}, {}});
  sup.submit({cmd("Move (<0.1, 0, 0>, 0)"), cmd("Move (<0.2, 0, 0>, 0)")}, 0.0);
  auto sent = streams(sup.step(0.0));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].commands.size(), 1u);
  EXPECT_FALSE(sent[0].closes_stream);
  EXPECT_TRUE(streams(sup.step(1.0)).empty()) << "must wait for the first move's result";
  sup.on_message(status(1, CommandStatus::State::kDone, 1), 2.0);
  sent = streams(sup.step(2.0));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].first_seq, 2u);
  EXPECT_TRUE(sent[0].closes_stream);
}

TEST(Supervisor, MoveAndWaitGroupsSetupCommandsWithTheirMotion) {
  Supervisor sup({Policy::kMoveAndWait, 5.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  const auto sent = streams(sup.step(0.0));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].commands.size(), 3u) << "AssignMode and Force go with their Slide";
}

TEST(Supervisor, ARemoteFailureHaltsDropsWhatFollowsAndReportsWhatTheOperatorNeeds) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  sup.submit(slide_stream(), 0.0);
  sup.step(0.0);
  sup.on_message(status(1, CommandStatus::State::kDone, 3), 1.0);
  sup.on_message(status(2, CommandStatus::State::kDone, 3), 1.0);
  auto fail = status(3, CommandStatus::State::kFailed, 6);
  fail.reason = "guard not met within 0.02 m";
  fail.achieved_pose.p_m = {0.4, 0.1, 0.2};
  fail.wrench_E = {0, 0, -3, 0, 0, 0};
  sup.on_message(fail, 1.5);
  EXPECT_TRUE(sup.halted());
  const auto error = sup.take_error();
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->seq, 3u);
  EXPECT_EQ(error->op, "Slide");
  EXPECT_EQ(error->reason, "guard not met within 0.02 m");
  EXPECT_EQ(error->X_WE.p_m[0], 0.4);
  EXPECT_EQ(error->dropped, (std::vector<std::uint64_t>{4, 5, 6}));
  EXPECT_FALSE(sup.take_error().has_value()) << "handed over once";
  EXPECT_EQ(sup.find(5)->state, CommandState::kDropped);
  EXPECT_EQ(sup.submit(slide_stream(), 1.6), 0u) << "no new commands while halted";
  EXPECT_TRUE(sup.idle());
  EXPECT_EQ(sup.last_done_seq(), 2u);
}

TEST(Supervisor, ResumeResynchronisesTheWorkcellAndARecoveryIsCounted) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  sup.step(0.0);
  sup.on_message(status(3, CommandStatus::State::kFailed, 3), 1.0);
  const auto control = sup.resume(2.0);
  EXPECT_EQ(control.kind, transport::OperatorControl::Kind::kResume);
  EXPECT_EQ(control.seq, 4u);
  EXPECT_THROW(sup.resume(2.0), std::logic_error);
  sup.submit(slide_stream(), 2.0);
  const auto sent = streams(sup.step(2.0));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].first_seq, 4u);
  sup.on_message(status(6, CommandStatus::State::kDone, 6), 3.0);
  const auto s = sup.stats();
  EXPECT_EQ(s.errors_detected, 1u);
  EXPECT_EQ(s.recoveries, 1u);
  EXPECT_EQ(s.commands_executed, 1u);
}

TEST(Supervisor, UnacknowledgedStreamsAreRetransmittedUntilAcked) {
  Supervisor sup({Policy::kTeleprogramming, 3.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  sup.step(0.0);
  EXPECT_TRUE(sup.step(2.9).empty());
  const auto resent = streams(sup.step(3.0));
  ASSERT_EQ(resent.size(), 1u);
  EXPECT_TRUE(resent[0].retransmission);
  sup.on_message(status(0, CommandStatus::State::kAccepted, 3), 3.5);
  EXPECT_TRUE(sup.step(10.0).empty());
  EXPECT_EQ(sup.stats().retransmissions, 1u);
  EXPECT_EQ(sup.stats().commands_sent, 3u) << "retransmissions are not new commands";
}

TEST(Supervisor, AbortDropsEverythingAndRefusesNewWork) {
  Supervisor sup({Policy::kTeleprogramming, 3.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  const auto control = sup.abort(0.5);
  EXPECT_EQ(control.kind, transport::OperatorControl::Kind::kAbort);
  EXPECT_TRUE(sup.step(1.0).empty());
  EXPECT_TRUE(sup.idle());
  EXPECT_EQ(sup.submit(slide_stream(), 1.0), 0u);
}

TEST(Supervisor, PolicyNamesRoundTripAndUnknownNamesAreRejected) {
  EXPECT_EQ(policy_from_name("move-and-wait"), Policy::kMoveAndWait);
  EXPECT_STREQ(policy_name(Policy::kTeleprogramming), "teleprogramming");
  try {
    policy_from_name("fast");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown policy 'fast' (expected teleprogramming or move-and-wait)");
  }
}

}  // namespace
}  // namespace teleprog::supervisor

namespace teleprog::supervisor {
namespace {

TEST(Supervisor, AWorkcellStateCompletesCommandsWhoseStatusWasLost) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  sup.step(0.0);
  transport::WorkcellState state;
  state.last_done_seq = 2;
  sup.on_message(state, 4.0);
  EXPECT_EQ(sup.find(2)->state, CommandState::kDone);
  EXPECT_EQ(sup.find(3)->state, CommandState::kSent);
  EXPECT_EQ(sup.stats().statuses_inferred, 2u);
  EXPECT_FALSE(sup.idle());
  state.last_done_seq = 3;
  sup.on_message(state, 5.0);
  EXPECT_TRUE(sup.idle());
  EXPECT_EQ(sup.last_done_seq(), 3u);
}

TEST(Supervisor, AWorkcellStateInErrorFailsTheCommandWhoseStatusAndAlertWereLost) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  sup.submit(slide_stream(), 0.0);
  sup.step(0.0);
  transport::WorkcellState state;
  state.last_done_seq = 2;
  state.controller = transport::WorkcellState::Controller::kError;
  state.X_WE.p_m = {0.5, -0.1, 0.2};
  sup.on_message(state, 4.0);
  EXPECT_TRUE(sup.halted());
  EXPECT_EQ(sup.find(3)->state, CommandState::kFailed);
  const auto error = sup.take_error();
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->seq, 3u);
  EXPECT_EQ(error->op, "Slide");
  EXPECT_EQ(error->X_WE.p_m[0], 0.5);
  EXPECT_NE(error->reason.find("status and alert lost"), std::string::npos) << error->reason;
  EXPECT_EQ(error->dropped, (std::vector<std::uint64_t>{4, 5, 6}));
  // The same state again after the resume (still in flight) must not raise a second error.
  sup.resume(5.0);
  sup.on_message(state, 5.5);
  EXPECT_FALSE(sup.halted());
  EXPECT_FALSE(sup.take_error().has_value());
}

std::vector<transport::OperatorControl> resumes(const std::vector<transport::Message>& messages) {
  std::vector<transport::OperatorControl> out;
  for (const auto& m : messages) {
    const auto* c = std::get_if<transport::OperatorControl>(&m);
    if (c != nullptr && c->kind == transport::OperatorControl::Kind::kResume) out.push_back(*c);
  }
  return out;
}

// The loss pattern of peg_in_hole over lossy_outage, seed 14, by hand: the resume is lost, the
// copy of it that the halted workcell's first held acknowledgement brings is lost too, and a
// second held acknowledgement (of a duplicated stream) arrives before that copy's timeout and
// marks the stream held far side, so the stream is never resent and nothing asks the workcell
// again. The resume must come back on its own timer until the workcell acknowledges a command
// after it.
TEST(Supervisor, ALostResumeIsResentOnItsOwnTimerUntilACommandAfterItIsAcknowledged) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(slide_stream(), 0.0);
  sup.step(0.0);
  sup.on_message(status(1, CommandStatus::State::kDone, 3), 1.0);
  sup.on_message(status(2, CommandStatus::State::kDone, 3), 1.0);
  sup.on_message(status(3, CommandStatus::State::kFailed, 3), 1.0);
  ASSERT_EQ(sup.resume(2.0).seq, 4u);  // lost on the uplink
  sup.submit(slide_stream(), 2.0);
  ASSERT_EQ(streams(sup.step(2.0)).size(), 1u);  // held by the halted workcell, unanswered
  ASSERT_EQ(streams(sup.step(7.0)).size(), 1u) << "the stream's timeout (5 s)";  // and whatever else: lost
  // The workcell holds the copy and says so (seq 6 held, nothing after 3 delivered).
  sup.on_message(status(6, CommandStatus::State::kAccepted, 3), 8.0);
  sup.step(8.0);  // a resume copy this may bring is lost too
  sup.on_message(status(6, CommandStatus::State::kAccepted, 3), 8.5);  // a duplicate's answer
  // Nothing else arrives: an executor that jumps idle time must still find the resume's timer.
  std::vector<transport::OperatorControl> again;
  double t = 8.5;
  while (again.empty() && t < 300.0) {
    const auto next = sup.next_event_s(t);
    ASSERT_TRUE(next.has_value()) << "nothing left to do at " << t << " s, with the workcell halted";
    t = std::max(*next, t + 1e-3);
    again = resumes(sup.step(t));
  }
  ASSERT_EQ(again.size(), 1u) << "no resume within 300 s";
  EXPECT_EQ(again[0].seq, 4u);
  EXPECT_LT(t, 8.5 + 60.0) << "within one capped timeout";
  // Lost again: the next copy waits longer (back-off).
  const double first_resend_s = t;
  again.clear();
  while (again.empty() && t < 600.0) {
    t = std::max(*sup.next_event_s(t), t + 1e-3);
    again = resumes(sup.step(t));
  }
  ASSERT_EQ(again.size(), 1u);
  EXPECT_GT(t - first_resend_s, 5.0) << "backed off beyond one timeout";
  // This one arrives: the workcell delivers what it held and acknowledges it; no more resumes.
  for (std::uint64_t seq = 4; seq <= 6; ++seq) sup.on_message(status(seq, CommandStatus::State::kDone, 6), t + 1.0);
  for (double u = t + 1.0; u < t + 400.0; u += 10.0) EXPECT_TRUE(resumes(sup.step(u)).empty()) << u;
  EXPECT_TRUE(sup.idle());
  EXPECT_EQ(sup.stats().recoveries, 1u);
}

TEST(Supervisor, AJoiningStationNumbersAboveTheWorkcellsAckAndSendsTheArgumentsOnlyOnce) {
  Supervisor sup({});
  const transport::OperatorControl ask = sup.join_request(7, 0.0);
  EXPECT_EQ(ask.kind, transport::OperatorControl::Kind::kResync);
  EXPECT_EQ(ask.stream_id, 7u) << "the incarnation";
  const transport::OperatorControl resume = sup.join(20, 1.0);
  EXPECT_EQ(resume.kind, transport::OperatorControl::Kind::kResume);
  EXPECT_EQ(resume.seq, std::uint64_t{1} << 32);
  EXPECT_GT(sup.stats().uplink_bytes, 0u) << "both controls counted";
  sup.submit(slide_stream(), 1.0);
  const auto sent = streams(sup.step(1.0));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].first_seq, std::uint64_t{1} << 32);
  EXPECT_EQ(sent[0].commands[2].op, "Slide");
  EXPECT_EQ(sent[0].commands[2].args.size(), 1u) << "the wire copy has the arguments";
  // The tracked command keeps what the report and the display read; the sender keeps the rest.
  EXPECT_EQ(sup.commands()[2].command.op, lang::Op::kSlide);
  EXPECT_TRUE(sup.commands()[2].command.args.empty());
  EXPECT_THROW(sup.join(20, 2.0), std::logic_error) << "too late once commands were submitted";
}

TEST(Supervisor, AMissionOfAnyLengthKeepsABoundedHistoryAndFoldsTheRestIntoItsCounts) {
  SupervisorConfig c;
  c.history_limit = 10;
  Supervisor sup(c);
  for (int k = 0; k < 100; ++k) {  // 300 commands, each stream done a second after it went
    sup.submit(slide_stream(), k);
    sup.step(k);
    const std::uint64_t last = 3 * static_cast<std::uint64_t>(k) + 3;
    sup.on_message(status(last - 2, CommandStatus::State::kStarted, last), k + 0.5);
    for (std::uint64_t seq = last - 2; seq <= last; ++seq) sup.on_message(status(seq, CommandStatus::State::kDone, last), k + 1.0);
    EXPECT_LE(sup.commands().size(), 2 * c.history_limit + 3);
  }
  EXPECT_EQ(sup.folded().commands + sup.commands().size(), 300u);
  EXPECT_EQ(sup.folded().through_seq + 1, sup.commands().front().seq);
  EXPECT_EQ(sup.stats().commands_executed, 300u) << "the counters count the folded commands";
  EXPECT_GT(sup.folded().motions_done, 0u);
  EXPECT_TRUE(sup.idle());
  RunEnd end;
  end.finished = true;
  EXPECT_TRUE(summarize(sup, end).success);
  EXPECT_DOUBLE_EQ(summarize(sup, end).last_confirmation_s, 100.0);
}

}  // namespace
}  // namespace teleprog::supervisor
