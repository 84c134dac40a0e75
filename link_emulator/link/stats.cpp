#include "link_emulator/link/stats.h"

#include <cstdio>
#include <stdexcept>

namespace teleprog::link {
namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string seconds(double t_s) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6f", t_s);
  return buffer;
}

}  // namespace

StatsCsvWriter::StatsCsvWriter(std::ostream& out) : out_(&out) {
  *out_ << header_line() << '\n';
}

StatsCsvWriter::StatsCsvWriter(const std::string& path)
    : file_(std::make_unique<std::ofstream>(path, std::ios::out | std::ios::trunc)),
      out_(file_.get()) {
  if (!*file_) throw std::runtime_error(path + ": cannot open the stats file for writing");
  *out_ << header_line() << '\n';
}

const char* StatsCsvWriter::header_line() {
  return "direction,topic,sequence,bytes,sent_s,delivered_s,drop_reason";
}

void StatsCsvWriter::write(const MessageRecord& record) {
  *out_ << format_csv_row(record) << '\n';
  ++rows_;
}

void StatsCsvWriter::flush() { out_->flush(); }

std::string format_csv_row(const MessageRecord& record) {
  std::string row = csv_field(record.direction);
  row += ',' + csv_field(record.topic);
  row += ',' + std::to_string(record.sequence);
  row += ',' + std::to_string(record.bytes);
  row += ',' + seconds(record.sent_s);
  row += ',' + (record.delivered_s ? seconds(*record.delivered_s) : std::string());
  row += ',' + csv_field(record.drop_reason);
  return row;
}

transport::LinkStatistics to_link_statistics(const LinkChannel::Counters& counters,
                                             const std::string& profile,
                                             transport::Direction direction) {
  transport::LinkStatistics stats;
  stats.header.source = "link";
  stats.profile = profile;
  stats.direction = transport::direction_name(direction);
  stats.offered = counters.offered;
  stats.delivered = counters.delivered;
  stats.dropped_loss = counters.dropped_loss;
  stats.dropped_queue = counters.dropped_queue;
  stats.dropped_outage = counters.dropped_outage;
  stats.duplicated = counters.duplicated;
  stats.bytes_offered = counters.bytes_offered;
  stats.bytes_delivered = counters.bytes_delivered;
  stats.mean_latency_s =
      counters.delivered > 0 ? counters.latency_sum_s / static_cast<double>(counters.delivered)
                             : 0.0;
  return stats;
}

}  // namespace teleprog::link
