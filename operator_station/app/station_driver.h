#pragma once
// The station as its harnesses drive it — the operator_station process over DDS, `teleprog run`
// in one process, the tests: a written teleprogram (ProgramSession) or a live session with its
// operator client (session::StationSession + scripted::ScriptedClient), behind one tick. What every
// harness does around a station lives here once: the supervisor's settings for the link, the
// streams for --commands-out, the remote errors, the report's station fields.
//
//   auto station = station::make_station(scenario, program, station::options_for("teleprogramming", link));
//   each tick at now:  for (m : endpoint.take()) station->receive(m, now);
//                      for (m : station->tick(now)) endpoint.publish(m);
//   station->fill(report);

#include "common/lang/ast.h"
#include "common/link_profile/link_profile.h"
#include "operator_station/app/program_session.h"
#include "operator_station/app/report.h"
#include "operator_station/session/station_session.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::scenario {
struct Scenario;
}

namespace teleprog::station {

struct StationOptions {
  supervisor::SupervisorConfig supervisor;
  /// Resend the environment request after this long without an answer [s] (live sessions).
  double environment_timeout_s = 10.0;
  /// The operator's pace for a written program [m/s] (ProgramSessionConfig).
  double operator_speed_m_per_s = 0.05;
};

/// The options for a run with `policy` ("teleprogramming" or "move-and-wait") over `link` (none:
/// the default timeouts), counting uplink bytes with `wire_size` (the link's byte count of a full
/// frame; a slow uplink's compact frames are counted as the gateway charges them).
/// @throws std::invalid_argument naming an unknown policy.
StationOptions options_for(const std::string& policy, const std::optional<link::LinkProfile>& link,
                           std::function<std::size_t(const transport::Message&)> wire_size);

class Station {
 public:
  virtual ~Station() = default;
  /// A downlink message at now_s.
  virtual void receive(const transport::Message& message, double now_s) = 0;
  /// Everything due at now_s (the operator's cycles of a live session included): what to publish.
  virtual std::vector<transport::Message> tick(double now_s) = 0;
  virtual bool done() const = 0;
  virtual supervisor::RunSummary summary() const = 0;
  virtual const std::vector<supervisor::TrackedCommand>& commands() const = 0;
  /// The streams submitted since the last call (for --commands-out).
  virtual std::vector<SentStream> take_streams() = 0;
  /// A remote error taken since the last call (once each).
  virtual std::optional<supervisor::RemoteError> take_error() = 0;
  /// The live session (nullptr for a written program).
  virtual const session::StationSession* live() const { return nullptr; }
  /// Fills the report's station fields: the summary and, for a live session, the virtual world's
  /// figures (the final pose errors need the remote's pose: fill_final_pose).
  void fill(RunReport& report) const;
};

/// The station for a run: `program` when given, else the live session of the scenario's plan
/// (its scripted operator). @throws std::invalid_argument when neither is there (a scenario
/// without a plan: the run needs a program) or an option is invalid; config::Error from the plan
/// (FILE:LINE:COL: field: reason).
std::unique_ptr<Station> make_station(const scenario::Scenario& scenario, const std::optional<lang::Program>& program,
                                      const StationOptions& options);

/// The live session's final virtual E against the remote flange X_WE_remote (report fields).
void fill_final_pose(const Station& station, const geometry::Pose& X_WE_remote, RunReport& report);

}  // namespace teleprog::station
