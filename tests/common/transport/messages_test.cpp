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
  for (auto& c : big.commands) c.op = "Slide";
  EXPECT_GT(estimate_wire_size(Message{big}), estimate_wire_size(Message{small}) + 10 * 8);
}

TEST(Messages, HeaderIsReachableForEveryAlternative) {
  Message m{Alert{}};
  header_of(m).seq = 9;
  EXPECT_EQ(header_of(m).seq, 9u);
}

}  // namespace
}  // namespace teleprog::transport
