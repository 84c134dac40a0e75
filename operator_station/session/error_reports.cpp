#include "operator_station/session/error_reports.h"

namespace teleprog::session {

void ErrorReports::receive(const transport::Alert& a) {
  if (a.severity != transport::Alert::Severity::kError || !a.environment) return;
  transport::EnvironmentUpdate u;
  u.header = a.header;
  u.reason = "error";
  u.related_seq = a.seq;
  u.objects = a.objects;
  by_seq_[a.seq] = std::move(u);
}

std::optional<transport::EnvironmentUpdate> ErrorReports::take(std::uint64_t seq) {
  const auto it = by_seq_.find(seq);
  if (it == by_seq_.end()) return std::nullopt;
  std::optional<transport::EnvironmentUpdate> out = std::move(it->second);
  by_seq_.erase(it);
  return out;
}

void ErrorReports::forget_through(std::uint64_t seq) { by_seq_.erase(by_seq_.begin(), by_seq_.upper_bound(seq)); }

}  // namespace teleprog::session
