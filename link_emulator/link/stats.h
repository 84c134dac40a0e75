#pragma once
// Per-message link records (the --stats CSV) and per-direction summaries.

#include "common/transport/messages.h"
#include "link_emulator/link/channel.h"

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

namespace teleprog::link {

/// What happened to one message offered to the link (duplicate copies get no row of their own;
/// they are counted in LinkStatistics::duplicated).
struct MessageRecord {
  std::string direction;                ///< "uplink" or "downlink"
  std::string topic;                    ///< DDS topic name, e.g. "teleprog/CommandStream"
  std::uint64_t sequence = 0;           ///< the message's header.seq
  std::size_t bytes = 0;                ///< payload bytes offered (serialised size, no framing)
  double sent_s = 0;                    ///< mission time the link received it
  std::optional<double> delivered_s;    ///< mission time of arrival; empty when dropped/pending
  std::string drop_reason;              ///< drop_reason_name(): "" when delivered or pending
};

/// Writes MessageRecords as CSV: header `direction,topic,sequence,bytes,sent_s,delivered_s,
/// drop_reason`, times in seconds with 6 decimals (microseconds), delivered_s empty when the
/// message was dropped. Fields containing ',' or '"' are quoted.
class StatsCsvWriter {
 public:
  /// Writes to a stream that must outlive the writer. Writes the header line immediately.
  explicit StatsCsvWriter(std::ostream& out);
  /// Creates (truncates) `path`. @throws std::runtime_error naming the path if it cannot be opened.
  explicit StatsCsvWriter(const std::string& path);

  static const char* header_line();  ///< without the newline
  void write(const MessageRecord& record);
  void flush();
  std::uint64_t rows_written() const { return rows_; }

 private:
  std::unique_ptr<std::ofstream> file_;
  std::ostream* out_;
  std::uint64_t rows_ = 0;
};

/// One CSV line (no newline) for a record.
std::string format_csv_row(const MessageRecord& record);

/// A channel's counters as the LinkStatistics message (header.source = "link"; seq and sent_s
/// left for the publisher). mean_latency_s = latency_sum_s / delivered, 0 when none delivered.
transport::LinkStatistics to_link_statistics(const LinkChannel::Counters& counters,
                                             const std::string& profile,
                                             transport::Direction direction);

}  // namespace teleprog::link
