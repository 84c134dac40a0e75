#include "link_emulator/link/stats.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace teleprog::link {
namespace {

TEST(StatsCsv, WritesTheHeaderThenOneRowPerRecordWithMicrosecondTimes) {
  std::ostringstream out;
  StatsCsvWriter writer(out);
  MessageRecord delivered{"uplink", "teleprog/CommandStream", 7, 120, 1.0, 2.2800004, ""};
  MessageRecord dropped{"downlink", "teleprog/CommandStatus", 8, 64, 3.1234565, std::nullopt,
                        "queue_full"};
  writer.write(delivered);
  writer.write(dropped);
  EXPECT_EQ(writer.rows_written(), 2u);
  EXPECT_EQ(out.str(),
            "direction,topic,sequence,bytes,sent_s,delivered_s,drop_reason\n"
            "uplink,teleprog/CommandStream,7,120,1.000000,2.280000,\n"
            "downlink,teleprog/CommandStatus,8,64,3.123457,,queue_full\n");
}

TEST(StatsCsv, QuotesFieldsThatWouldBreakTheCsv) {
  MessageRecord r{"uplink", "a,\"b\"", 1, 2, 0.0, std::nullopt, "loss"};
  EXPECT_EQ(format_csv_row(r), "uplink,\"a,\"\"b\"\"\",1,2,0.000000,,loss");
}

TEST(StatsCsv, WritesToAFileAndNamesAPathItCannotOpen) {
  const auto path = std::filesystem::path(TELEPROG_BINARY_DIR) / "test_link_stats.csv";
  {
    StatsCsvWriter writer(path.string());
    writer.write({"uplink", "t", 1, 2, 0.5, 1.5, ""});
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, StatsCsvWriter::header_line());
  EXPECT_EQ(row, "uplink,t,1,2,0.500000,1.500000,");
  try {
    StatsCsvWriter writer("/nonexistent_dir/stats.csv");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent_dir/stats.csv: cannot open the stats file for writing");
  }
}

TEST(LinkStatisticsSummary, CopiesCountersAndAveragesLatencyOverDeliveries) {
  LinkChannel::Counters c;
  c.offered = 10;
  c.delivered = 4;
  c.dropped_loss = 3;
  c.dropped_queue = 2;
  c.dropped_outage = 1;
  c.duplicated = 1;
  c.bytes_offered = 1000;
  c.bytes_delivered = 400;
  c.latency_sum_s = 10.0;
  const auto s = to_link_statistics(c, "acoustic_1mile", transport::Direction::kDownlink);
  EXPECT_EQ(s.header.source, "link");
  EXPECT_EQ(s.profile, "acoustic_1mile");
  EXPECT_EQ(s.direction, "downlink");
  EXPECT_EQ(s.offered, 10u);
  EXPECT_EQ(s.delivered, 4u);
  EXPECT_EQ(s.dropped_loss, 3u);
  EXPECT_EQ(s.dropped_queue, 2u);
  EXPECT_EQ(s.dropped_outage, 1u);
  EXPECT_EQ(s.duplicated, 1u);
  EXPECT_EQ(s.bytes_offered, 1000u);
  EXPECT_EQ(s.bytes_delivered, 400u);
  EXPECT_DOUBLE_EQ(s.mean_latency_s, 2.5);
  EXPECT_EQ(to_link_statistics({}, "x", transport::Direction::kUplink).mean_latency_s, 0.0);
}

}  // namespace
}  // namespace teleprog::link
