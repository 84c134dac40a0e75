#pragma once
// Records every message a site receives (topic, source sequence, sent and received mission
// times) and writes it as CSV; the multi-process tests check order and delay from it.

#include "common/transport/messages.h"

#include <string>
#include <vector>

namespace teleprog::transport {

class ArrivalLog {
 public:
  struct Row {
    Topic topic;
    std::string source;
    std::uint64_t seq;
    double sent_s;
    double received_s;
  };
  void record(const Message& message, double received_s);
  const std::vector<Row>& rows() const { return rows_; }
  /// Writes "topic,source,seq,sent_s,received_s,latency_s". @throws std::runtime_error naming the
  /// file when it cannot be written.
  void write_csv(const std::string& path) const;

 private:
  std::vector<Row> rows_;
};

}  // namespace teleprog::transport
