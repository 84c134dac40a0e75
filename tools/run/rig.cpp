#include "tools/run/rig.h"

#include "tools/run/idle_jump.h"

#include "common/time/clock.h"
#include "idl/dds/dds_endpoint.h"
#include "link_emulator/link/in_memory_link.h"
#include "remote_workcell/app/link_settings.h"
#include "remote_workcell/app/workcell_runner.h"
#include "remote_workcell/sim/workcell_sim.h"

#include <algorithm>
#include <chrono>
#include <thread>
#include <cmath>
#include <stdexcept>

namespace teleprog::run {
namespace {

transport::DownlinkQueueConfig downlink_queue_config(const link::LinkProfile& profile) {
  const transport::FrameFormat format = link::link_frame_format(profile, transport::Direction::kDownlink);
  return workcell::downlink_queue_config(
      profile, [format](const transport::Message& m) { return dds::link_frame_bytes(m, format); });
}

}  // namespace

struct InProcessRig::Parts {
  Parts(const link::LinkProfile& profile, std::uint64_t seed)
      : clock(0.0), channel(profile, seed, clock, &dds::link_frame_size), downlink(downlink_queue_config(profile)) {
    channel.keep_records(false);  // nothing here reads them; a long run would only grow them
  }
  time::SimulatedClock clock;
  link::InMemoryLink channel;
  transport::DownlinkQueue downlink;  // the workcell's side of the downlink
};

namespace {

workcell::RunnerOptions runner_options(const scenario::Scenario& s, const link::LinkProfile& profile,
                                       const RigOptions& rig) {
  workcell::RunnerOptions o = workcell::runner_options_for(profile);
  if (s.robot.initial_given) o.q0 = s.robot.q0;
  o.watchdog_s = rig.watchdog_s;
  o.execution_log = rig.execution_log;
  o.keep_results = rig.keep_results;
  return o;
}

}  // namespace

InProcessRig::InProcessRig(const scenario::Scenario& scenario, const link::LinkProfile& profile,
                           station::Station& station, RigOptions options)
    : scenario_(scenario),
      station_(&station),
      options_(std::move(options)),
      parts_(std::make_unique<Parts>(profile, options_.seed)),
      workcell_(std::make_unique<workcell::WorkcellRunner>(scenario, scenario.robot.model,
                                                           runner_options(scenario, profile, options_))) {}

InProcessRig::~InProcessRig() = default;

double InProcessRig::now_s() const { return parts_->clock.now_s(); }

void InProcessRig::restart_workcell() {
  if (options_.execution_log.empty()) throw std::logic_error("restart_workcell: the rig has no execution log");
  const link::LinkProfile& profile = parts_->channel.link().profile();
  workcell_.reset();  // the old process and what it had not sent
  parts_->downlink = transport::DownlinkQueue(downlink_queue_config(profile));
  workcell_ = std::make_unique<workcell::WorkcellRunner>(scenario_, scenario_.robot.model,
                                                         runner_options(scenario_, profile, options_));
  // The new process's clock starts at 0; the link's mission time goes on from where it is.
  restart_offset_s_ = parts_->clock.now_s();
}

void InProcessRig::replace_station(station::Station& station) {
  station_ = &station;
  // As a station process does, the new one starts once a workcell state came through the link.
  // What the old one had handed the link stays in flight.
  link_up_ = false;
}

bool InProcessRig::tick() {
  transport::Endpoint& to_station = parts_->channel.station();
  transport::Endpoint& to_workcell = parts_->channel.workcell();
  const double now_s = parts_->clock.now_s();
  for (const auto& m : to_station.take()) {
    downlink_bytes_ += dds::link_frame_bytes(m, link::link_frame_format(parts_->channel.link().profile(),
                                                                        transport::Direction::kDownlink));
    // As the station process does: start once a workcell state came through the link.
    link_up_ = link_up_ || std::holds_alternative<transport::WorkcellState>(m);
    station_->receive(m, now_s);
  }
  deliver_link_statistics(now_s);
  if (link_up_ && station_->done()) return true;  // before the workcell steps on
  if (link_up_) {
    for (const auto& m : station_->tick(now_s)) to_station.publish(m);
    for (const auto& s : station_->take_streams()) {
      if (options_.on_stream) options_.on_stream(s);
    }
    if (auto e = station_->take_error()) errors_.push_back(std::move(*e));
  }
  transport::DownlinkQueue& downlink = parts_->downlink;
  for (const auto& m : to_workcell.take()) {
    for (auto& reply : workcell_->on_message(m)) downlink.push(std::move(reply), now_s);
  }
  for (auto& m : workcell_->step(workcell_->physics_dt_s())) downlink.push(std::move(m), now_s);
  for (const auto& m : downlink.take(now_s)) to_workcell.publish(m);
  parts_->clock.advance_to(restart_offset_s_ + workcell_->time_s());
  return false;
}

void InProcessRig::jump_idle(double max_time_s) {
  if (!options_.jump_idle || !workcell_->at_rest()) return;
  const double now_s = parts_->clock.now_s();
  const double dt_s = workcell_->physics_dt_s();
  std::optional<double> link_next_s = parts_->channel.next_delivery_time();
  if (const auto release_s = parts_->downlink.next_release_s()) {  // the workcell's sends, paced to the link
    link_next_s = link_next_s ? std::min(*link_next_s, *release_s) : *release_s;
  }
  const double until_s = idle_until_s(link_next_s, link_up_ ? station_->next_event_s(now_s) : std::nullopt,
                                      workcell_->next_own_event_s(), dt_s, max_time_s);
  const std::int64_t ticks = idle_ticks(std::llround(now_s / dt_s), dt_s, until_s);
  if (ticks <= 0) return;
  workcell_->skip_steps(static_cast<long>(ticks));
  parts_->clock.advance_to(workcell_->time_s());
  jumped_steps_ += ticks;
}

bool InProcessRig::run(double max_time_s) {
  const double wall_start_s = time::SteadyClock::steady_now_s();
  bool done = false;
  const double sim_start_s = parts_->clock.now_s();
  while (!done && parts_->clock.now_s() < max_time_s) {
    if (!options_.paced) jump_idle(max_time_s);  // a paced run is a person's: wall-clock time
    if (parts_->clock.now_s() >= max_time_s) break;
    done = tick();
    if (options_.paced) pace(wall_start_s, sim_start_s);
  }
  wall_s_ += time::SteadyClock::steady_now_s() - wall_start_s;
  return done;
}

void InProcessRig::pace(double wall_start_s, double sim_start_s) const {
  // Sleeping below a few milliseconds costs more than it keeps: let the clock lead by that much.
  constexpr double kLead_s = 0.002;
  const double ahead_s = (parts_->clock.now_s() - sim_start_s) - (time::SteadyClock::steady_now_s() - wall_start_s);
  if (ahead_s > kLead_s) std::this_thread::sleep_for(std::chrono::duration<double>(ahead_s));
}

void InProcessRig::deliver_link_statistics(double now_s) {
  if (options_.link_stats_period_s <= 0 || now_s < next_link_stats_s_) return;
  for (const auto direction : {transport::Direction::kUplink, transport::Direction::kDownlink}) {
    transport::LinkStatistics stats = parts_->channel.statistics(direction);
    stats.header = {"link", link_stats_seq_++, now_s};
    station_->receive(stats, now_s);
  }
  next_link_stats_s_ = now_s + options_.link_stats_period_s;
}

station::RunReport InProcessRig::report() const {
  station::RunReport report;
  station_->fill(report);
  report.downlink_bytes = downlink_bytes_;
  if (const session::StationSession* live = station_->live()) {
    station::fill_final_pose(*station_, workcell_->observe().X_WE, report);
    // The operator's model of every movable object against where it really is.
    report.final_object_errors.emplace();
    const master::Observation& seen = live->output().seen;
    for (const auto& object : live->model().objects) {
      if (object.fixed) continue;
      const int b = seen.find_body(object.name);
      const auto truth = workcell_->simulation().object(object.name);
      if (b < 0 || !truth) continue;  // absent in truth
      const geometry::Pose& X_WO_model = seen.X_WO[static_cast<std::size_t>(b)];
      station::ObjectError e;
      e.object = object.name;
      e.position_error_m = geometry::translation_distance(X_WO_model, truth->X_WO);
      e.orientation_error_rad = geometry::rotation_angle(X_WO_model, truth->X_WO);
      for (int i = 0; i < 3; ++i) {
        e.model_xyz_m[static_cast<std::size_t>(i)] = X_WO_model.translation()(i);
        e.true_xyz_m[static_cast<std::size_t>(i)] = truth->X_WO.translation()(i);
      }
      report.final_object_errors->push_back(e);
    }
  }
  report.wall_time_s = wall_s_;
  return report;
}

}  // namespace teleprog::run
