#include "operator_station/app/station_driver.h"

#include "common/transport/link_frame.h"

#include "common/scenario/scenario.h"
#include "operator_station/master/loop_config.h"
#include "operator_station/operator/plan.h"
#include "operator_station/operator/scripted_client.h"

#include <algorithm>
#include <stdexcept>

namespace teleprog::station {
namespace {

/// A written teleprogram behind the Station interface.
class ProgramStation final : public Station {
 public:
  ProgramStation(const lang::Program& program, ProgramSessionConfig config) : session_(program, std::move(config)) {}
  void receive(const transport::Message& m, double now_s) override { session_.receive(m, now_s); }
  std::vector<transport::Message> tick(double now_s) override { return session_.poll(now_s); }
  bool done() const override { return session_.done(); }
  std::optional<double> next_event_s(double now_s) const override { return session_.next_event_s(now_s); }
  supervisor::RunSummary summary() const override { return session_.summary(); }
  const std::vector<supervisor::TrackedCommand>& commands() const override { return session_.commands(); }
  const supervisor::FoldedHistory& folded() const override { return session_.folded(); }
  std::vector<SentStream> take_streams() override { return session_.take_streams(); }
  std::optional<supervisor::RemoteError> take_error() override { return session_.take_error(); }

 private:
  ProgramSession session_;
};

/// The station loop for a scripted plan: at least the plan's input rate (seed §10.1: 30 Hz), a
/// device workspace with room for the plan's motions (the scripted operator does not reindex) and
/// a wide twist range; the scenario's `station:` section (docs/station_params.md) overrides any.
master::LoopParams scripted_loop(const scenario::Scenario& s, const scripted::Plan& plan) {
  constexpr double kLoopRate_Hz = 30.0;
  master::LoopParams p;
  p.period_s = 1.0 / std::max(kLoopRate_Hz, plan.op.input_rate_hz);
  p.device.half_extents_m = geometry::Vector3(0.6, 0.6, 0.6);
  p.device.max_twist_rad = 2.0;
  return s.station ? master::load_loop_params(*s.station, p) : p;
}

std::unique_ptr<Station> scripted_station(const scenario::Scenario& s, const StationOptions& o) {
  session::SessionModel model = session::model_of(s);
  ScriptedSetup setup = scripted_setup(s, model);
  session::SessionConfig config = live_config(model, o, setup.loop);
  return std::make_unique<LiveStation>(std::move(model), std::move(config), std::move(setup.client));
}

}  // namespace

LiveStation::LiveStation(session::SessionModel model, session::SessionConfig config, LiveClient client,
                         std::function<void(const session::SessionOutput&)> on_output)
    : session_(std::move(model), std::move(config)), client_(std::move(client)), on_output_(std::move(on_output)) {}

std::vector<transport::Message> LiveStation::tick(double now_s) {
  std::vector<transport::Message> out;
  collect(session_.poll(now_s), out);
  while (session_.cycle_due(now_s)) collect(session_.step(client_(session_.output(), now_s)), out);
  return out;
}

std::vector<SentStream> LiveStation::take_streams() {
  std::vector<SentStream> out;
  out.swap(streams_);
  return out;
}

std::optional<supervisor::RemoteError> LiveStation::take_error() {
  auto e = std::move(error_);
  error_.reset();
  return e;
}

void LiveStation::collect(const session::SessionOutput& o, std::vector<transport::Message>& out) {
  out.insert(out.end(), o.uplink.begin(), o.uplink.end());
  for (const auto& st : o.streams) {
    if (st.id != 0) streams_.push_back(SentStream{st.id, st.first_seq, st.stream.commands});
  }
  if (o.remote_error) error_ = o.remote_error;
  if (on_output_) on_output_(o);
}

session::SessionConfig live_config(const session::SessionModel& model, const StationOptions& o,
                                   const master::LoopParams& loop) {
  session::SessionConfig config;
  config.site.loop = loop;
  config.site.gripper_opening_m = model.gripper_opening_m;
  config.supervisor = o.supervisor;
  config.environment_timeout_s = o.environment_timeout_s;
  config.report_timeout_s = o.report_timeout_s;
  config.max_recoveries = o.max_recoveries;
  config.incarnation = o.incarnation;
  return config;
}

ScriptedSetup scripted_setup(const scenario::Scenario& s, const session::SessionModel& model) {
  if (!s.plan) throw std::invalid_argument(s.source + ": the scenario has no plan: section");
  scripted::Plan plan = scripted::load_plan(*s.plan);
  ScriptedSetup setup;
  setup.loop = scripted_loop(s, plan);
  world::Scene with_tool = model.scene;
  with_tool.objects.push_back(session::tool_object(model.gripper_opening_m, model.X_WE0));
  scripted::check_plan(plan, with_tool);
  auto client = std::make_shared<scripted::ScriptedClient>(std::move(plan), setup.loop);
  setup.client = [client](const session::SessionOutput& seen, double now_s) { return client->input(seen, now_s); };
  return setup;
}

namespace {

/// A compact answer to an environment request for a scene of about eight objects (a name and a
/// pose each); bounds the wait for it on a slow downlink [bytes].
constexpr std::size_t kEnvironmentAnswerBytes = 8 * 72;

}  // namespace

StationOptions options_for(const std::string& policy, const std::optional<link::LinkProfile>& link,
                           std::function<std::size_t(const transport::Message&)> wire_size) {
  StationOptions o;
  o.supervisor.policy = supervisor::policy_from_name(policy);
  o.supervisor.history_limit = kHistoryLimit;
  if (link) {
    const double round_trip_s = link->uplink.delay_s + link->downlink.delay_s;
    o.supervisor.retransmit_timeout_s = supervisor::retransmit_timeout_for(round_trip_s);
    o.supervisor.uplink = {link->uplink.bandwidth_bps, link->uplink.framing_overhead_bytes};
    // The answers the recovery waits for (the error report, else the environment) each take their
    // serialisation on the downlink on top of the round trip.
    const transport::LinkRate downlink{link->downlink.bandwidth_bps, link->downlink.framing_overhead_bytes};
    o.environment_timeout_s = o.supervisor.retransmit_timeout_s + downlink.serialisation_s(kEnvironmentAnswerBytes);
    o.report_timeout_s += downlink.serialisation_s(kErrorReportBytes);
  }
  // On a slow uplink the gateway sends compact frames: count what it charges.
  if (link && transport::frame_format_for(link->uplink.bandwidth_bps) == transport::FrameFormat::kCompact) {
    o.supervisor.wire_size = &transport::compact_frame_size;
  } else {
    o.supervisor.wire_size = std::move(wire_size);
  }
  return o;
}

std::unique_ptr<Station> make_station(const scenario::Scenario& scenario, const std::optional<lang::Program>& program,
                                      const StationOptions& options) {
  if (program) {
    ProgramSessionConfig config;
    config.supervisor = options.supervisor;
    config.operator_speed_m_per_s = options.operator_speed_m_per_s;
    return std::make_unique<ProgramStation>(*program, config);
  }
  if (!scenario.plan) {
    throw std::invalid_argument(scenario.source +
                                ": the scenario has no plan: section and no program was given (name one with "
                                "program: in the scenario or --program)");
  }
  return scripted_station(scenario, options);
}

void Station::fill(RunReport& report) const {
  report.summary = summary();
  if (const session::StationSession* s = live()) {
    const session::SessionFigures f = s->figures();
    report.unwanted_collisions = f.unwanted_collisions;
    report.arm_refusals = f.arm_refusals;
    report.max_penetration_m = f.max_penetration_m;
  }
}

void fill_final_pose(const Station& station, const geometry::Pose& X_WE_remote, RunReport& report) {
  const session::StationSession* s = station.live();
  if (s == nullptr) return;
  const geometry::Pose& X_WE = s->output().seen.X_WE;
  report.final_pose_error_m = geometry::translation_distance(X_WE, X_WE_remote);
  report.final_pose_error_rad = geometry::rotation_angle(X_WE, X_WE_remote);
}

}  // namespace teleprog::station
