#pragma once
// The workcell's error reports (seed §4.8-4.9): a remote failure's Alert carries the sensed
// contact and, with its `environment` flag, every object of the remote site at the failure
// (common/transport/messages.h). That is what the recovery needs to correct the model, so the
// session rolls back and releases the operator as soon as the report is there: one round trip
// per error, as seed Eq. 3 counts, instead of a second one for an environment request.
//
// A report may arrive before the failed status it belongs to (the supervisor learns of the error
// from the status, or from a WorkcellState when the status was lost) or after it: the reports are
// kept by the failed command's seq until the recovery of that error takes one.
//
//   reports.receive(alert);                       // every downlink Alert
//   if (auto update = reports.take(error.seq)) ...  // the environment at the failure

#include "common/transport/messages.h"

#include <cstdint>
#include <map>
#include <optional>

namespace teleprog::session {

class ErrorReports {
 public:
  /// Keeps `alert` when it is a workcell error report (severity error, environment set); the
  /// last one per failed command wins (a duplicate on the link carries the same).
  void receive(const transport::Alert& alert);
  /// The report of the failed command `seq` as the environment update it carries (reason
  /// "error", related_seq seq, the report's objects), taken once; nullopt when it has not come.
  std::optional<transport::EnvironmentUpdate> take(std::uint64_t seq);
  /// Forgets the reports of commands up to `seq` (their errors are recovered).
  void forget_through(std::uint64_t seq);
  std::size_t size() const { return by_seq_.size(); }

 private:
  std::map<std::uint64_t, transport::EnvironmentUpdate> by_seq_;
};

}  // namespace teleprog::session
