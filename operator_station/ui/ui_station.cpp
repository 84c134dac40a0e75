#include "operator_station/ui/ui_station.h"

#include "common/log/log.h"
#include "common/scenario/scenario.h"
#include "operator_station/master/loop_config.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace teleprog::ui {
namespace {

// Outputs without events or a new cycle (the ghost, link statistics while the operator is held)
// are shown at most this often; cycles and events always.
constexpr double kShowPeriod_s = 1.0 / 30.0;

bool has_events(const session::SessionOutput& o) {
  return !o.streams.empty() || !o.alerts.empty() || !o.command_changes.empty() || o.remote_error ||
         !o.sensed_moves.empty();
}

std::string summary_line(const supervisor::RunSummary& s) {
  const std::string counts = std::to_string(s.stats.commands_executed) + " commands done, " +
                             std::to_string(s.stats.errors_detected) + " remote errors, " +
                             std::to_string(s.stats.recoveries) + " recoveries";
  if (s.success) {
    char time[32] = "?";
    if (s.task_time_s) std::snprintf(time, sizeof time, "%.2f", *s.task_time_s);
    return "task done in " + std::string(time) + " s: " + counts;
  }
  return "task failed: " + s.failure_reason + " (" + counts + ")";
}

}  // namespace

master::LoopParams human_loop(const scenario::Scenario& s) {
  master::LoopParams p;
  p.period_s = 1.0 / 30.0;
  p.clutch_button_mask = human::HumanClientParams{}.clutch_button;
  p.device.half_extents_m = geometry::Vector3(0.3, 0.3, 0.3);
  p.device.max_twist_rad = 2.0;
  return s.station ? master::load_loop_params(*s.station, p) : p;
}

UiStation::UiStation(const scenario::Scenario& s, OperatorKind kind)
    : kind_(kind), scenario_name_(std::filesystem::path(s.source).stem().string()), model_(session::model_of(s)) {}

std::unique_ptr<UiStation> UiStation::make(const scenario::Scenario& s, const station::StationOptions& options,
                                           OperatorKind kind) {
  std::unique_ptr<UiStation> ui(new UiStation(s, kind));
  station::LiveClient client;
  if (kind == OperatorKind::kScripted) {
    station::ScriptedSetup setup = station::scripted_setup(s, ui->model_);
    ui->loop_ = setup.loop;
    client = std::move(setup.client);
  } else {
    ui->loop_ = human_loop(s);
    ui->human_ = std::make_shared<human::HumanClient>(ui->loop_);
    client = [h = ui->human_](const session::SessionOutput& seen, double now_s) { return h->input(seen, now_s); };
  }
  session::SessionConfig config = station::live_config(ui->model_, options, ui->loop_);
  config.resume = kind == OperatorKind::kHuman ? session::ResumeBy::kOperator : session::ResumeBy::kAutomatic;
  UiStation* self = ui.get();
  ui->inner_ = std::make_unique<station::LiveStation>(ui->model_, std::move(config), std::move(client),
                                                      [self](const session::SessionOutput& o) { self->show(o); });
  return ui;
}

DisplayModel UiStation::display_model(const link::LinkProfile& link) const {
  DisplayModel m;
  m.scenario = scenario_name_;
  m.operator_kind = kind_ == OperatorKind::kHuman ? "human" : "scripted";
  m.scene = model_.scene;
  m.scene.objects.push_back(session::tool_object(model_.gripper_opening_m, model_.X_WE0));
  m.tool = session::kToolName;
  m.robot = model_.robot;
  m.links = robot::puma_link_geometry(model_.robot);
  m.gripper = robot::parallel_jaw_gripper(model_.gripper_opening_m);
  m.link = link;
  m.loop_period_s = loop_.period_s;
  m.R_EH = loop_.scaling.R_EH * loop_.X_MH.linear();
  return m;
}

void UiStation::set_device(master::InputSource* device) {
  if (!human_) throw std::invalid_argument("an input device needs a person as the operator (--operator human)");
  human_->set_source(device);
}

std::vector<transport::Message> UiStation::tick(double now_s) {
  now_s_ = now_s;
  std::vector<transport::Message> out;
  if (port_ != nullptr) {
    for (const Inbound& in : port_->take()) handle(in, now_s, out);
  }
  for (auto& m : inner_->tick(now_s)) out.push_back(std::move(m));
  if (inner_->done()) conclude(now_s);
  return out;
}

void UiStation::conclude(double now_s) {
  if (port_ == nullptr || finished_) return;
  finished_ = true;
  const supervisor::RunSummary s = inner_->summary();
  send_history(now_s);  // the last statuses arrive after the session's last call
  port_->finish(s.success, summary_line(s));
}

void UiStation::show(const session::SessionOutput& o) {
  if (port_ == nullptr) return;
  const bool cycle = o.t_s > shown_s_;  // a step ran since the last one shown
  if (!cycle && !has_events(o) && now_s_ - shown_s_ < kShowPeriod_s) return;
  shown_s_ = std::max(o.t_s, now_s_);
  port_->publish(o, now_s_);
}

void UiStation::send_history(double now_s) {
  // A client that joins late: every command so far (its timeline), and the model's task information.
  session::SessionOutput o = inner_->session().output();
  o.streams.clear();
  o.alerts.clear();
  o.sensed_moves.clear();
  o.remote_error.reset();
  o.command_changes = inner_->commands();
  port_->publish(o, now_s);
  port_->publish_scene(inner_->session().model());
}

std::vector<std::string> UiStation::movable_objects() const {
  std::vector<std::string> names;
  for (const auto& o : inner_->live()->model().objects) {
    if (o.movable) names.push_back(o.name);
  }
  return names;
}

void UiStation::handle(const Inbound& in, double now_s, std::vector<transport::Message>& out) {
  const ClientCommand& c = in.command;
  if (c.kind == CommandKind::kHello) return send_history(now_s);
  if (!human_) return port_->reply(in.client, true, "spectator", "the scripted operator drives this session");
  switch (c.kind) {
    case CommandKind::kAxes: human_->set_axes(c.axes); return;
    case CommandKind::kMode: human_->queue(human::select_mode(c.mode)); return;
    case CommandKind::kGrasp: {
      const std::string why = human_->grasp(c.object, inner_->session().output().seen, movable_objects());
      if (!why.empty()) port_->reply(in.client, true, "grasp", why);
      return;
    }
    case CommandKind::kRelease: human_->queue(human::release()); return;
    case CommandKind::kInsert: human_->queue(human::insert(c.insert)); return;
    case CommandKind::kFinish:
      human_->finish();
      port_->reply(in.client, false, "finish", "task marked done: the last stream is flushed");
      return;
    case CommandKind::kResume:
    case CommandKind::kAbort: return decide(in, now_s, out);
    case CommandKind::kTaskEdit: return edit(in);
    default: return;
  }
}

void UiStation::decide(const Inbound& in, double now_s, std::vector<transport::Message>& out) {
  session::StationSession& s = inner_->session();
  if (in.command.kind == CommandKind::kResume) {
    if (s.output().phase != session::Phase::kAwaitingOperator) {
      return port_->reply(in.client, true, "resume",
                          std::string("nothing to resume: the session is ") + session::to_string(s.output().phase));
    }
    inner_->collect(s.operator_resume(now_s), out);
    return;
  }
  if (s.done()) return port_->reply(in.client, true, "abort", "the session is done already");
  inner_->collect(s.operator_abort(now_s), out);
}

void UiStation::edit(const Inbound& in) {
  try {
    inner_->session().edit_task(in.command.edit);
  } catch (const std::invalid_argument& e) {
    log::warn("ui: client {}: {}", in.client, e.what());
    return port_->reply(in.client, true, "task_edit", e.what());
  }
  port_->publish_scene(inner_->session().model());
  port_->reply(in.client, false, "task_edit", std::string(session::to_string(in.command.edit.kind)) + " applied");
}

}  // namespace teleprog::ui
