#include "common/transport/arrival_log.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace teleprog::transport {

void ArrivalLog::record(const Message& message, double received_s) {
  const Header& h = header_of(message);
  rows_.push_back({topic_of(message), h.source, h.seq, h.sent_s, received_s});
}

void ArrivalLog::write_csv(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << "topic,source,seq,sent_s,received_s,latency_s\n";
  char line[256];
  for (const auto& r : rows_) {
    std::snprintf(line, sizeof(line), "%s,%s,%llu,%.6f,%.6f,%.6f\n", topic_name(r.topic),
                  r.source.c_str(), static_cast<unsigned long long>(r.seq), r.sent_s, r.received_s,
                  r.received_s - r.sent_s);
    out << line;
  }
}

}  // namespace teleprog::transport
