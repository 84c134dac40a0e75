#pragma once
// The live session as the browser's people drive or watch it: a station::LiveStation whose
// operator is the person holding the controls (human::HumanClient, fed by the clients' commands)
// or, for a scenario with a plan (spectator mode), its scripted operator; every tick hands the
// session to the UiPort (the browser server) and applies what its clients asked for — input,
// actions, the resume/abort decision after a remote error (SessionConfig::resume = by operator
// for a person, automatic for the scripted operator), task-dialogue edits.
//
//   auto ui = ui::UiStation::make(scenario, station::options_for(policy, link, size), ui::OperatorKind::kHuman);
//   ui::UiServer server(ui->display_model(link_profile), server_options);
//   ui->attach(&server);
//   each tick: for (m : endpoint.take()) ui->receive(m, now); for (m : ui->tick(now)) endpoint.publish(m);

#include "operator_station/app/station_driver.h"
#include "operator_station/operator/human_client.h"
#include "operator_station/ui/ui_port.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::ui {

enum class OperatorKind : std::uint8_t {
  kHuman,     ///< the person at the browser
  kScripted,  ///< the scenario's plan; the browsers watch
};

/// The station loop for a person (seed §10.1: 30 Hz): a handle button holds the clutch
/// (HumanClientParams::clutch_button), a 0.3 m master workspace around home before reindexing is
/// needed, a 2 rad twist range; the scenario's `station:` section overrides any
/// (docs/station_params.md).
master::LoopParams human_loop(const scenario::Scenario& scenario);

class UiStation final : public station::Station {
 public:
  /// The live session of `scenario` with its operator. A scripted operator needs the scenario's
  /// plan. @throws std::invalid_argument (no plan for kScripted, bad options), config::Error from
  /// the plan or the station section (FILE:LINE:COL: field: reason).
  static std::unique_ptr<UiStation> make(const scenario::Scenario& scenario, const station::StationOptions& options,
                                         OperatorKind kind);

  /// What every client gets on connecting: the model, the arm, the gripper, the link.
  DisplayModel display_model(const link::LinkProfile& link) const;
  /// The port the session is shown on and commanded from (not owned; nullptr: none).
  void attach(UiPort* port) { port_ = port; }
  /// A device read every cycle instead of the clients' axes (a SpaceMouse; not owned).
  void set_device(master::InputSource* device);

  void receive(const transport::Message& m, double now_s) override { inner_->receive(m, now_s); }
  std::vector<transport::Message> tick(double now_s) override;
  bool done() const override { return inner_->done(); }
  std::optional<double> next_event_s(double now_s) const override { return inner_->next_event_s(now_s); }
  supervisor::RunSummary summary() const override { return inner_->summary(); }
  const std::vector<supervisor::TrackedCommand>& commands() const override { return inner_->commands(); }
  const supervisor::FoldedHistory& folded() const override { return inner_->folded(); }
  std::vector<station::SentStream> take_streams() override { return inner_->take_streams(); }
  std::optional<supervisor::RemoteError> take_error() override { return inner_->take_error(); }
  const session::StationSession* live() const override { return inner_->live(); }

  /// The run is over (done, or stopped at mission time now_s): the last state and the summary go
  /// to the port once (tick() does this when the session is done).
  void conclude(double now_s);

  OperatorKind kind() const { return kind_; }

 private:
  UiStation(const scenario::Scenario& scenario, OperatorKind kind);
  void handle(const Inbound& in, double now_s, std::vector<transport::Message>& out);
  void decide(const Inbound& in, double now_s, std::vector<transport::Message>& out);
  void edit(const Inbound& in);
  void show(const session::SessionOutput& o);
  void send_history(double now_s);
  std::vector<std::string> movable_objects() const;

  OperatorKind kind_;
  std::string scenario_name_;
  session::SessionModel model_;
  master::LoopParams loop_;
  std::shared_ptr<human::HumanClient> human_;
  std::unique_ptr<station::LiveStation> inner_;
  UiPort* port_ = nullptr;
  double now_s_ = 0;
  double shown_s_ = -1;  // mission time of the last output handed to the port
  bool finished_ = false;
};

}  // namespace teleprog::ui
