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

/// A generous size of a workcell error report on the link (a score of objects) [bytes].
inline constexpr std::size_t kErrorReportBytes = 2048;
/// The newest commands a station keeps whole (supervisor::SupervisorConfig::history_limit): a
/// display's timeline of the last hour or more; older final ones are summed, so that a mission
/// of any length keeps a bounded record.
inline constexpr std::size_t kHistoryLimit = 4096;

struct StationOptions {
  supervisor::SupervisorConfig supervisor;
  /// Resend the environment request after this long without an answer [s] (live sessions).
  double environment_timeout_s = 10.0;
  /// Wait this long for the workcell's error report before requesting the environment [s]
  /// (live sessions; session::SessionConfig::report_timeout_s).
  double report_timeout_s = 2.0;
  /// Remote errors a live session recovers before it gives up.
  int max_recoveries = session::SessionConfig{}.max_recoveries;
  /// The operator's pace for a written program [m/s] (ProgramSessionConfig).
  double operator_speed_m_per_s = 0.05;
  /// This station's incarnation (session::SessionConfig::incarnation): the station process
  /// takes its start time in ms, so that a restarted one can join the mission.
  std::uint64_t incarnation = session::SessionConfig{}.incarnation;
};

/// The options for a run with `policy` ("teleprogramming" or "move-and-wait") over `link` (none:
/// the default timeouts), counting uplink bytes with `wire_size` (the link's byte count of a full
/// frame; a slow uplink's compact frames are counted as the gateway charges them). Over a link
/// with a bandwidth limit the waits for an error report (kErrorReportBytes) and an environment
/// answer add their serialisation on the downlink.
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
  /// The earliest time >= now_s at which tick() may send or change something without a new
  /// message (nullopt: nothing until one arrives); executors that jump idle time stop there.
  virtual std::optional<double> next_event_s(double now_s) const = 0;
  virtual supervisor::RunSummary summary() const = 0;
  virtual const std::vector<supervisor::TrackedCommand>& commands() const = 0;
  /// What is left of the commands folded out of commands() (SupervisorConfig::history_limit).
  virtual const supervisor::FoldedHistory& folded() const = 0;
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

/// A live session's operator: the input for the cycle due at now_s from what the session shows
/// (scripted::ScriptedClient::input, human::HumanClient::input).
using LiveClient = std::function<session::SessionInput(const session::SessionOutput& seen, double now_s)>;

/// The live session with its operator client behind the Station interface. `on_output`, when
/// set, sees the output of every poll() and step() of a tick, in order (a display).
class LiveStation final : public Station {
 public:
  /// @throws std::invalid_argument from session::StationSession.
  LiveStation(session::SessionModel model, session::SessionConfig config, LiveClient client,
              std::function<void(const session::SessionOutput&)> on_output = {});
  void receive(const transport::Message& m, double now_s) override { session_.receive(m, now_s); }
  std::vector<transport::Message> tick(double now_s) override;
  bool done() const override { return session_.done(); }
  std::optional<double> next_event_s(double now_s) const override { return session_.next_event_s(now_s); }
  supervisor::RunSummary summary() const override { return session_.summary(); }
  const std::vector<supervisor::TrackedCommand>& commands() const override { return session_.commands(); }
  const supervisor::FoldedHistory& folded() const override { return session_.folded(); }
  std::vector<SentStream> take_streams() override;
  std::optional<supervisor::RemoteError> take_error() override;
  const session::StationSession* live() const override { return &session_; }
  /// The session, for a client's decisions between ticks (operator_resume, edit_task, ...): hand
  /// what they return to collect().
  session::StationSession& session() { return session_; }
  /// Takes an output's streams, error and uplink (appended to `out`), as tick() does.
  void collect(const session::SessionOutput& o, std::vector<transport::Message>& out);

 private:
  session::StationSession session_;
  LiveClient client_;
  std::function<void(const session::SessionOutput&)> on_output_;
  std::vector<SentStream> streams_;
  std::optional<supervisor::RemoteError> error_;
};

/// A live session's configuration for a scenario and run options, with the operator's loop.
session::SessionConfig live_config(const session::SessionModel& model, const StationOptions& options,
                                   const master::LoopParams& loop);

/// The scripted operator of a scenario's plan: its loop and its client.
struct ScriptedSetup {
  master::LoopParams loop;
  LiveClient client;
};
/// @throws config::Error from the plan (FILE:LINE:COL: field: reason); std::invalid_argument when
/// the scenario has no plan.
ScriptedSetup scripted_setup(const scenario::Scenario& scenario, const session::SessionModel& model);

/// The station for a run: `program` when given, else the live session of the scenario's plan
/// (its scripted operator). @throws std::invalid_argument when neither is there (a scenario
/// without a plan: the run needs a program) or an option is invalid; config::Error from the plan
/// (FILE:LINE:COL: field: reason).
std::unique_ptr<Station> make_station(const scenario::Scenario& scenario, const std::optional<lang::Program>& program,
                                      const StationOptions& options);

/// The live session's final virtual E against the remote flange X_WE_remote (report fields).
void fill_final_pose(const Station& station, const geometry::Pose& X_WE_remote, RunReport& report);

}  // namespace teleprog::station
