#include "common/transport/messages.h"

#include <gtest/gtest.h>

namespace teleprog::transport {
namespace {

TEST(Messages, TopicsAreNamedAndRoutedOneWay) {
  EXPECT_EQ(topic_of(Message{CommandStream{}}), Topic::kCommandStream);
  EXPECT_STREQ(topic_name(Topic::kAlert), "teleprog/Alert");
  EXPECT_EQ(direction_of(Topic::kCommandStream), Direction::kUplink);
  EXPECT_EQ(direction_of(Topic::kOperatorControl), Direction::kUplink);
  EXPECT_EQ(direction_of(Topic::kWorkcellState), Direction::kDownlink);
  EXPECT_EQ(direction_of(Topic::kLinkStatistics), Direction::kLocal);
}

TEST(Messages, SizeEstimateGrowsWithContent) {
  CommandStream small;
  CommandStream big;
  big.commands.resize(10);
  for (std::size_t i = 0; i < big.commands.size(); ++i) {
    big.commands[i].seq = i;  // consecutive from first_seq 0: no per-command seq is sent
    big.commands[i].op = "Slide";  // one byte of op and one of counts each
  }
  EXPECT_EQ(estimate_wire_size(Message{big}), estimate_wire_size(Message{small}) + 10 * 2);
  big.commands[0].op = "a word outside the dictionary";
  EXPECT_EQ(estimate_wire_size(Message{big}), estimate_wire_size(Message{small}) + 10 * 2 + 1 + 29);  // a two-byte length code for the one-byte word, and the literal
}

TEST(Messages, HeaderIsReachableForEveryAlternative) {
  Message m{Alert{}};
  header_of(m).seq = 9;
  EXPECT_EQ(header_of(m).seq, 9u);
}

}  // namespace
}  // namespace teleprog::transport
