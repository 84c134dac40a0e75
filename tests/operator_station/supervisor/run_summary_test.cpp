#include "operator_station/supervisor/run_summary.h"

#include "common/lang/parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace teleprog::supervisor {
namespace {

using transport::CommandStatus;

std::vector<lang::Command> two_moves() {
  return {lang::parse_command("Move (<0, 0, 0.01>, 0)").command, lang::parse_command("Move (<0, 0, -0.01>, 0)").command};
}

CommandStatus status(std::uint64_t seq, CommandStatus::State state) {
  CommandStatus s;
  s.seq = seq;
  s.state = state;
  s.ack_seq = seq;
  s.reason = state == CommandStatus::State::kFailed ? "guard not met" : "";
  return s;
}

TEST(RunSummary, EveryCommandDoneIsASuccessTimedFromTheFirstInputToTheLastConfirmation) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(two_moves(), 1.0);
  sup.step(1.0);
  sup.on_message(status(1, CommandStatus::State::kDone), 3.5);
  sup.on_message(status(2, CommandStatus::State::kDone), 4.25);
  RunEnd end;
  end.start_s = 1.0;
  end.operator_time_s = 0.5;
  end.finished = true;
  const RunSummary s = summarize(sup, end);
  EXPECT_TRUE(s.success);
  EXPECT_EQ(s.failure_reason, "");
  ASSERT_TRUE(s.task_time_s.has_value());
  EXPECT_DOUBLE_EQ(*s.task_time_s, 3.25);
  EXPECT_DOUBLE_EQ(s.last_confirmation_s, 4.25);
}

TEST(RunSummary, AFailedCommandNamesItselfAndLeavesNoTaskTime) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(two_moves(), 0.0);
  sup.step(0.0);
  sup.on_message(status(1, CommandStatus::State::kFailed), 2.0);
  RunEnd end;
  end.finished = true;
  const RunSummary s = summarize(sup, end);
  EXPECT_FALSE(s.success);
  EXPECT_FALSE(s.task_time_s.has_value());
  EXPECT_EQ(s.failure_reason, "seq 1 Move failed: guard not met");
}

TEST(RunSummary, NotFinishedIsUnfinishedAndTheStationsOwnFailureWins) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(two_moves(), 0.0);
  sup.step(0.0);
  sup.on_message(status(1, CommandStatus::State::kDone), 2.0);
  sup.on_message(status(2, CommandStatus::State::kDone), 2.0);
  RunEnd end;
  EXPECT_EQ(summarize(sup, end).failure_reason, "unfinished");
  end.finished = true;
  end.failure = "the operator's plan failed";
  const RunSummary s = summarize(sup, end);
  EXPECT_FALSE(s.success);
  EXPECT_EQ(s.failure_reason, "the operator's plan failed");
}

TEST(RunSummary, CommandsBeforeARecoveryNeedOnlyAFinalState) {
  Supervisor sup({Policy::kTeleprogramming, 5.0, "station", {}, {}});
  sup.submit(two_moves(), 0.0);
  sup.step(0.0);
  sup.on_message(status(1, CommandStatus::State::kFailed), 1.0);  // 2 is dropped
  sup.take_error();
  sup.resume(2.0);
  sup.submit(two_moves(), 2.0);
  sup.step(2.0);
  sup.on_message(status(3, CommandStatus::State::kDone), 3.0);
  sup.on_message(status(4, CommandStatus::State::kDone), 3.0);
  RunEnd end;
  end.finished = true;
  end.recovered_below_seq = 3;
  EXPECT_TRUE(summarize(sup, end).success);
  end.recovered_below_seq = 0;
  EXPECT_FALSE(summarize(sup, end).success);
}

TEST(RetransmitTimeout, IsTwoRoundTripsAndTwoSecondsAndRejectsABadRoundTrip) {
  EXPECT_DOUBLE_EQ(retransmit_timeout_for(2.56), 7.12);
  EXPECT_DOUBLE_EQ(retransmit_timeout_for(0.0), 2.0);
  EXPECT_THROW(retransmit_timeout_for(-1.0), std::invalid_argument);
  EXPECT_THROW(retransmit_timeout_for(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::supervisor
