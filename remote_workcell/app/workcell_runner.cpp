#include "remote_workcell/app/workcell_runner.h"

#include "remote_workcell/app/error_report.h"

#include "common/lang/printer.h"
#include "common/lang/wire.h"
#include "common/log/log.h"
#include "common/robot/kinematics.h"
#include "remote_workcell/sim/workcell_sim.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace teleprog::workcell {

using transport::CommandStatus;
using transport::Message;

namespace {

std::array<double, 6> to_array(const geometry::Vector6& v) { return {v[0], v[1], v[2], v[3], v[4], v[5]}; }

control::ControllerParams controller_params(const scenario::WorkcellParams& w, const sim::SimOptions& o) {
  control::ControllerParams p;
  p.wrist_stiffness_N_per_m = o.wrist.stiffness_N_per_m;
  p.wrist_stiffness_Nm_per_rad = o.wrist.stiffness_Nm_per_rad;
  p.X_ES = o.wrist.X_ES;
  p.gripper_max_opening_m = o.gripper_geometry.max_opening_m;
  p.cartesian_hz = w.rates.cartesian_hz;
  p.max_speed_m_per_s = w.motion.max_speed_m_per_s;
  p.max_accel_m_per_s2 = w.motion.max_accel_m_per_s2;
  p.max_rot_speed_rad_per_s = w.motion.max_rot_speed_rad_per_s;
  p.max_rot_accel_rad_per_s2 = w.motion.max_rot_accel_rad_per_s2;
  p.max_guard_m = w.motion.max_guard_m;
  p.max_guard_rad = w.motion.max_guard_rad;
  p.max_force_N = w.safety.max_force_N;
  p.max_torque_Nm = w.safety.max_torque_Nm;
  p.free_motion_force_N = w.safety.free_motion_force_N;
  p.comply_force_N = w.safety.comply_force_N;
  p.dynamic_force_rate_N_per_s = w.safety.dynamic_force_rate_N_per_s;
  return p;
}

interpreter::InterpreterConfig interpreter_config(const scenario::Scenario& s, const robot::RobotModel& m,
                                                  const RunnerOptions& o) {
  interpreter::InterpreterConfig c;
  c.X_WB = m.X_WB;
  c.forces = s.workcell.forces;
  c.default_max_guard_m = s.workcell.motion.max_guard_m;
  c.default_max_guard_rad = s.workcell.motion.max_guard_rad;
  c.gripper_max_opening_m = s.workcell.gripper.max_opening_m;
  c.source = o.source;
  return c;
}

const char* status_name(CommandStatus::State s) { return transport::state_name(s); }

constexpr double kMaxFailureRepeatS = 60.0;  // the back-off's cap, as the station's retransmit timeout

}  // namespace

WorkcellRunner::WorkcellRunner(const scenario::Scenario& scenario, const robot::RobotModel& model,
                               RunnerOptions options)
    : scenario_(scenario),
      model_(model),
      options_(std::move(options)),
      interpreter_(interpreter_config(scenario, model, options_)),
      faults_(scenario.workcell.faults) {
  // A log of an earlier run: the arm and the objects are where it left them.
  const ExecutionReplay replay =
      options_.execution_log.empty() ? ExecutionReplay{} : replay_execution_log(options_.execution_log);
  std::vector<sim::SimObject> objects;
  for (const auto& o : scenario_.true_objects()) {
    objects.push_back(sim::sim_object(o));
    if (const auto it = replay.objects.find(o.name); it != replay.objects.end()) objects.back().X_WO = it->second;
  }
  sim::SimOptions sim_opts = sim::sim_options(scenario_.workcell);
  if (replay.q) sim_opts.initial_opening_m = replay.opening_m;
  // Default start: flange down in front of the robot, clear of a table top at the base height.
  const robot::Joints q0 =
      replay.q ? *replay.q : options_.q0 ? *options_.q0 : robot::default_start_configuration(model_);
  sim_ = std::make_unique<sim::WorkcellSim>(model_, objects, sim_opts, q0);
  controller_ = std::make_unique<control::HybridController>(sim_->dynamic_model(),
                                                            controller_params(scenario_.workcell, sim_opts));
  controller_->reset(controller_input());
  log_ = std::make_unique<ExecutionLog>(options_.execution_log);
  if (replay.boots > 0) restart_from(replay);
}

transport::Alert WorkcellRunner::alert(transport::Alert::Severity severity, const std::string& code,
                                       const std::string& text) const {
  transport::Alert a;
  a.header = {options_.source, 0, time_s()};
  a.severity = severity;
  a.code = code;
  a.message = text;
  a.X_WE = pose_value(sim_->X_WE());
  return a;
}

void WorkcellRunner::restart_from(const ExecutionReplay& replay) {
  receiver_.resync(replay.delivered_through + 1);
  const std::vector<std::uint64_t> open = replay.open();
  const std::string text =
      "the workcell restarted on its execution log after seq " + std::to_string(replay.delivered_through);
  interpreter::Output out;
  // The station forgets what it believed held out of order here: that is gone.
  out.alerts.push_back(alert(transport::Alert::Severity::kWarning, "workcell_restarted", text));
  if (!open.empty()) {
    // Acknowledged, not finished: the first fails (it may have been moving), the rest never ran.
    out.statuses = interpreter_.abort(time_s(), observe()).statuses;  // halts (its queue is empty)
    for (std::size_t i = 0; i < open.size(); ++i) {
      const auto& c = replay.commands.at(open[i]);
      CommandStatus s;
      s.stream_id = c.stream_id;
      s.seq = open[i];
      s.index_in_stream = c.index;
      s.state = i == 0 ? CommandStatus::State::kFailed : CommandStatus::State::kDiscarded;
      s.termination = i == 0 ? "interrupted" : "";
      s.reason = i == 0 ? "interrupted by a workcell restart" : "discarded after a workcell restart";
      s.achieved_pose = pose_value(sim_->X_WE());
      out.statuses.push_back(s);
    }
    out.alerts.push_back(alert(transport::Alert::Severity::kError, "interrupted",
                               text + ": seq " + std::to_string(open.front()) + " interrupted, " +
                                   std::to_string(open.size() - 1) +
                                   " acknowledged command(s) discarded, none executed twice"));
  }
  emit(out, startup_);
}

WorkcellRunner::~WorkcellRunner() = default;

double WorkcellRunner::time_s() const { return sim_->time_s(); }
double WorkcellRunner::physics_dt_s() const { return sim_->dt_s(); }

bool WorkcellRunner::idle() const {
  return interpreter_.queued() == 0 && !interpreter_.executing() && !running_primitive_;
}

control::ControllerInput WorkcellRunner::controller_input() const {
  control::ControllerInput in;
  in.q = sim_->q();
  in.qd = sim_->qd();
  in.F_S = sim_->wrench_S();
  const auto g = sim_->gripper();
  in.gripper_opening_m = g.opening_m;
  in.grasp_detected = !g.grasped.empty();
  return in;
}

interpreter::Observation WorkcellRunner::observe() const {
  interpreter::Observation obs;
  obs.X_WE = sim_->X_WE();
  // The reading at S (in S) moved to E (in E): f_E = R_ES f_S, tau_E = R_ES tau_S + p_ES x f_E.
  const geometry::Pose& X_ES = sim_->options().wrist.X_ES;
  const geometry::Vector6 F_S = sim_->wrench_S();
  const geometry::Vector3 f_E = X_ES.linear() * F_S.head<3>();
  obs.wrench_E << f_E, X_ES.linear() * F_S.tail<3>() + X_ES.translation().cross(f_E);
  const transport::SensedContact contact = sensed_contact(*sim_);
  if (contact.in_contact) {
    obs.in_contact = true;
    obs.contact_p_W = geometry::Vector3(contact.p_W[0], contact.p_W[1], contact.p_W[2]);
    obs.contact_n_W = geometry::Vector3(contact.n_W[0], contact.n_W[1], contact.n_W[2]);
  }
  return obs;
}

void WorkcellRunner::record(const CommandStatus& status, const lang::Command* command) {
  auto it = result_index_.find(status.seq);
  if (it == result_index_.end()) {
    CommandResult r;
    r.stream_id = status.stream_id;
    r.seq = status.seq;
    r.index = status.index_in_stream;
    if (command != nullptr && options_.keep_results) r.text = lang::print(*command);
    results_.push_back(r);
    it = result_index_.emplace(status.seq, results_.size() - 1).first;
  }
  CommandResult& r = results_[it->second];
  r.status = status_name(status.state);
  if (!status.termination.empty()) r.termination = status.termination;
  if (!status.reason.empty()) r.reason = status.reason;
  r.achieved_pose = status.achieved_pose;
  if (status.state == CommandStatus::State::kStarted) r.started_s = status.header.sent_s;
  if (status.state == CommandStatus::State::kDone || status.state == CommandStatus::State::kFailed) {
    r.finished_s = status.header.sent_s;
    if (r.started_s >= 0) {
      r.peak_wrench = to_array(controller_->report().peak_F_T);
      r.final_wrench = to_array(controller_->report().final_F_T);
    } else {
      r.final_wrench = status.wrench_E;
    }
  }
  if (!options_.keep_results && status.state != CommandStatus::State::kAccepted &&
      status.state != CommandStatus::State::kStarted) {
    forget_result(it);
  }
}

void WorkcellRunner::forget_result(std::map<std::uint64_t, std::size_t>::iterator it) {
  // The last row takes the freed place.
  const std::size_t index = it->second;
  if (index + 1 != results_.size()) {
    results_[index] = std::move(results_.back());
    result_index_[results_[index].seq] = index;
  }
  results_.pop_back();
  result_index_.erase(it);
}

void WorkcellRunner::emit(const interpreter::Output& out, std::vector<Message>& messages) {
  for (auto status : out.statuses) {
    status.header = {options_.source, status_seq_++, time_s()};
    status.ack_seq = receiver_.ack_seq();
    const auto c = commands_.find(status.seq);
    record(status, c == commands_.end() ? nullptr : &c->second);
    // Its result row has the text now: a long mission keeps the rows, not the commands too.
    if (c != commands_.end()) commands_.erase(c);
    log_status(status);  // before it leaves
    if (status.state == CommandStatus::State::kFailed) {
      halted_at_seq_ = std::max(halted_at_seq_, status.seq);
      // Repeated until the station shows it knows (failure_repeat_s); not the join's own stop,
      // which no station has to recover from.
      if (status.seq != join_stopped_seq_) {
        failure_ = Failure{status, time_s() + options_.failure_repeat_s, options_.failure_repeat_s};
      }
    }
    messages.emplace_back(std::move(status));
  }
  receiver_.hold(interpreter_.halted());
  for (auto alert : out.alerts) {
    alert.header = {options_.source, alert_seq_++, time_s()};
    // The command a joining station stopped: said, not reported as an error to recover from.
    if (alert.seq != 0 && alert.seq == join_stopped_seq_) alert.severity = transport::Alert::Severity::kWarning;
    // An error is a failure: it goes out as the error report the station's recovery reads
    // (session::ErrorReports takes only errors). A warning, such as the watchdog's link_lost,
    // stays small: on a slow downlink the site's poses would cost seconds for nothing.
    if (alert.severity == transport::Alert::Severity::kError) {
      complete_error_report(alert, sensed_contact(*sim_), sensed_objects(*sim_));
    }
    messages.emplace_back(std::move(alert));
  }
}

std::vector<Message> WorkcellRunner::feed(std::uint64_t stream_id, std::uint32_t index,
                                          const lang::Command& command) {
  std::vector<Message> messages;
  commands_[command.seq] = command;
  emit(interpreter_.receive(stream_id, index, command, time_s(), observe()), messages);
  return messages;
}

void WorkcellRunner::deliver(const std::vector<transport::CommandReceiver::Delivered>& delivered,
                             std::vector<Message>& messages) {
  for (const auto& d : delivered) {
    const auto decoded = lang::from_wire(d.command);
    if (!decoded.ok()) {
      // Malformed on the wire: rejected one by one, the robot never moves on it.
      CommandStatus s;
      s.header = {options_.source, status_seq_++, time_s()};
      s.stream_id = d.stream_id;
      s.seq = d.command.seq;
      s.index_in_stream = d.index_in_stream;
      s.state = CommandStatus::State::kRejected;
      s.reason = decoded.error;
      s.ack_seq = receiver_.ack_seq();
      record(s, nullptr);
      messages.emplace_back(std::move(s));
      continue;
    }
    auto more = feed(d.stream_id, d.index_in_stream, *decoded.value);
    messages.insert(messages.end(), more.begin(), more.end());
  }
}

void WorkcellRunner::on_stream(const transport::CommandStream& stream, std::vector<Message>& messages) {
  const auto delivered = receiver_.on_message(stream);
  deliver(delivered, messages);
  // A halted workcell keeps what arrives for the operator's resume and says nothing of it (what
  // the station sent before it knew of the failure is discarded then); anything else that
  // delivered nothing is answered: a duplicate, or a message held out of order, named by its
  // last seq so that the station does not resend it (a selective acknowledgement).
  if (!delivered.empty() || (receiver_.held() && !receiver_.last_was_duplicate())) return;
  CommandStatus ack;
  ack.header = {options_.source, status_seq_++, time_s()};
  ack.stream_id = stream.stream_id;
  ack.seq = stream.commands.empty() ? receiver_.ack_seq() : stream.commands.back().seq;
  ack.state = CommandStatus::State::kAccepted;
  ack.ack_seq = receiver_.ack_seq();
  ack.echo_sent_s = stream.header.sent_s;
  messages.emplace_back(std::move(ack));
}

void WorkcellRunner::resume(std::uint64_t next_seq, std::vector<Message>& messages) {
  // A copy of a resume already acted on (the station resends one until a command after it is
  // acknowledged): it must not lift a later link-loss hold, which only the operator lifts.
  if (next_seq <= resumed_to_seq_) return;
  if (interpreter_.halted()) {
    // A copy of an earlier resume (duplicated, or resent) names a seq at or below this halt.
    if (next_seq <= halted_at_seq_) return;
    // What arrived while halted below the resume point was sent before the station knew of the
    // failure: discarded now, never executed.
    const auto dropped = receiver_.resync(std::max(next_seq, receiver_.ack_seq() + 1));
    for (const auto& d : dropped) {
      const auto decoded = lang::from_wire(d.command);
      if (decoded.ok()) emit(interpreter_.receive(d.stream_id, d.index_in_stream, *decoded.value, time_s(), observe()), messages);
    }
  } else {
    if (next_seq <= receiver_.ack_seq()) return;  // stale: commands after it already ran
    receiver_.resync(next_seq);
  }
  log_->append(ExecutionLog::Event::kResync, receiver_.ack_seq() + 1);
  resumed_to_seq_ = next_seq;
  join_pending_ = false;
  interpreter_.resume();
  failure_.reset();
  hold_armed_ = false;
  receiver_.hold(false);
  deliver(receiver_.take_ready(), messages);
}

std::vector<Message> WorkcellRunner::on_message(const Message& message) {
  std::vector<Message> messages;
  last_uplink_s_ = time_s();
  link_lost_ = false;
  if (const auto* stream = std::get_if<transport::CommandStream>(&message)) {
    on_stream(*stream, messages);
  } else if (const auto* control = std::get_if<transport::OperatorControl>(&message)) {
    using Kind = transport::OperatorControl::Kind;
    switch (control->kind) {
      case Kind::kResume: resume(control->seq, messages); break;
      case Kind::kAbort:
        // An abort names the station's next seq: one below the last resume is an earlier
        // station's, still in the link when a restarted one joined.
        if (control->seq < resumed_to_seq_) break;
        failure_.reset();
        emit(interpreter_.abort(time_s(), observe()), messages);
        break;
      case Kind::kResync: join(*control, messages); break;
      case Kind::kRequestEnvironment:
        if (failure_ && control->seq == failure_->status.seq) failure_.reset();  // the station knows
        messages.emplace_back(environment_update("request", control->seq, false));  // echoes the request
        break;
      case Kind::kPing: break;
    }
  }
  return messages;
}

transport::EnvironmentUpdate WorkcellRunner::environment_update(const std::string& reason,
                                                                std::uint64_t seq,
                                                                bool touched_only) const {
  transport::EnvironmentUpdate update;
  update.header = {options_.source, 0, time_s()};
  update.reason = reason;
  update.related_seq = seq;
  if (touched_only) {
    const std::vector<std::string> touched = touched_objects(*sim_);
    update.objects = sensed_objects(*sim_, &touched);
  } else {
    update.objects = sensed_objects(*sim_);
  }
  return update;
}

void WorkcellRunner::update_payload() {
  // Follows what the gripper holds after every primitive (a grasp lost to a safety stop, or a
  // release that ended early, must not leave a phantom weight): the held object's weight is
  // compensated at every orientation from its mass and where it sits in the hand (its origin
  // taken as the centre of mass: exact for boxes and symmetric parts). A real workcell would
  // identify both from a static F/T reading after the lift.
  const std::string name = sim_->gripper().grasped;
  if (name == payload_object_) return;
  payload_object_ = name;
  const auto o = name.empty() ? std::nullopt : sim_->object(name);
  if (!o) {
    payload_object_.clear();
    controller_->set_payload(0.0, geometry::Vector3::Zero());
    return;
  }
  double mass_kg = 0.0;
  for (const auto& t : scenario_.true_objects()) {
    if (t.name == name) mass_kg = sim::sim_object(t).mass_kg;
  }
  controller_->set_payload(mass_kg, sim_->X_WS().inverse() * o->X_WO.translation());
  log::debug("payload '{}': {:.3f} kg", name, mass_kg);
}

void WorkcellRunner::log_finish(std::uint64_t seq, const control::Report& report) const {
  if (!log::debug_enabled()) return;
  std::string held;
  const auto g = sim_->gripper();
  if (!g.grasped.empty()) {
    if (const auto o = sim_->object(g.grasped)) held = ", '" + g.grasped + "' at " + geometry::to_string(o->X_WO);
  }
  std::string touching;
  for (const auto& c : sim_->contacts()) touching += " " + c.a + "/" + c.b + fmt::format(" {:.1f} N", c.normal_force_N);
  log::debug("t {:.3f} s: seq {} ends: {}; flange at {}{}; F_T {}; contacts{}", time_s(), seq, report.message,
             geometry::to_string(sim_->X_WE()), held, fmt::format("{:.2f} {:.2f} {:.2f} {:.3f} {:.3f} {:.3f}", report.final_F_T(0), report.final_F_T(1), report.final_F_T(2), report.final_F_T(3), report.final_F_T(4), report.final_F_T(5)),
             touching.empty() ? " none" : touching);
}

void WorkcellRunner::log_status(const CommandStatus& status) {
  using State = CommandStatus::State;
  using Event = ExecutionLog::Event;
  if (!log_->enabled()) return;
  switch (status.state) {
    case State::kAccepted: log_->append(Event::kReceived, status.seq, status.stream_id, status.index_in_stream); return;
    case State::kRejected:
      log_->append(Event::kReceived, status.seq, status.stream_id, status.index_in_stream);
      log_->append(Event::kRejected, status.seq);
      return;
    case State::kStarted: log_->append(Event::kStarted, status.seq); return;
    case State::kDiscarded: log_->append(Event::kDiscarded, status.seq); return;
    case State::kDone:
    case State::kFailed: break;
  }
  log_->append(status.state == State::kDone ? Event::kDone : Event::kFailed, status.seq);
  std::map<std::string, geometry::Pose> movable;
  for (const auto& t : scenario_.true_objects()) {
    if (t.fixed) continue;
    if (const auto o = sim_->object(t.name)) movable[t.name] = o->X_WO;
  }
  log_->physical(sim_->q(), sim_->gripper().opening_m, movable);
}

void WorkcellRunner::watch_link(std::vector<Message>& messages) {
  if (!(options_.watchdog_s > 0) || link_lost_ || time_s() - last_uplink_s_ < options_.watchdog_s) return;
  link_lost_ = true;
  hold_armed_ = true;
  const std::string why = "link lost: no message from the station for " + std::to_string(options_.watchdog_s) +
                          " s; holding position until the operator resumes";
  interpreter::Output out;
  out.alerts.push_back(alert(transport::Alert::Severity::kWarning, "link_lost", why));
  emit(out, messages);
  if (running_primitive_) controller_->stop(why, controller_input());  // fails the running command
}

void WorkcellRunner::repeat_failure(std::vector<Message>& messages) {
  if (!failure_ || !(options_.failure_repeat_s > 0) || time_s() < failure_->next_s) return;
  transport::CommandStatus again = failure_->status;
  again.header = {options_.source, status_seq_++, time_s()};
  again.ack_seq = receiver_.ack_seq();
  messages.emplace_back(std::move(again));
  failure_->period_s = std::min(2.0 * failure_->period_s, kMaxFailureRepeatS);
  failure_->next_s = time_s() + failure_->period_s;
}

std::vector<Message> WorkcellRunner::step(double dt_s) {
  std::vector<Message> messages = std::exchange(startup_, {});
  repeat_failure(messages);
  const int steps = std::max(1, static_cast<int>(std::lround(dt_s / sim_->dt_s())));
  for (int i = 0; i < steps; ++i) {
    watch_link(messages);
    const auto obs = observe();
    if (running_primitive_ && !controller_->running()) {
      running_primitive_ = false;
      auto report = controller_->report();
      faults_.on_finish(report);
      const std::uint64_t seq = interpreter_.executing_seq();
      log_finish(seq, report);
      update_payload();
      emit(interpreter_.finish(report, time_s(), obs), messages);
      if (report.termination == control::Termination::kGuard && obs.in_contact) {
        auto update = environment_update("contact", seq, true);
        update.header.seq = env_seq_++;
        if (!update.objects.empty()) messages.emplace_back(std::move(update));
      }
    }
    auto out = interpreter_.advance(time_s(), obs, controller_->running());
    const bool start = out.primitive.has_value();
    emit(out, messages);
    if (start) {
      if (log::debug_enabled()) {  // the message formats poses: only when it is written
        log::debug("t {:.3f} s: seq {} starts a {} ({}), flange at {}", time_s(), interpreter_.executing_seq(),
                   control::to_string(out.primitive->kind), out.primitive->selection.to_string(),
                   geometry::to_string(sim_->X_WE()));
      }
      controller_->start(*out.primitive, controller_input());
      running_primitive_ = true;  // a rejected start shows up as a finished kRejected report
      faults_.on_start(out.primitive->kind, interpreter_.inserting());
      if (hold_armed_) {
        controller_->stop("link lost earlier: the workcell holds until the operator resumes", controller_input());
      }
    } else if (running_primitive_ && controller_->running()) {
      if (auto why = faults_.trip_due(controller_->elapsed_s(), controller_->planned_s())) {
        controller_->trip(control::Termination::kSafetyHold, *why, controller_input());
      }
    }
    const auto u = controller_->step(controller_input(), sim_->dt_s());
    sim_->set_joint_torques(u.tau);
    sim_->set_gripper_opening(u.gripper_opening_cmd_m);
    const geometry::Vector6 deflection_before = sim_->wrist_deflection();
    const double opening_before_m = sim_->gripper().opening_m;
    sim_->step();
    note_motion(deflection_before, opening_before_m);
    if (trace_on_) {
      trace_.push_back({time_s(), sim_->X_WE(), sim_->wrench_S(), interpreter_.executing_seq()});
    }
    if (time_s() >= next_state_s_) {
      auto state = workcell_state();
      messages.emplace_back(std::move(state));
      next_state_s_ += options_.state_period_s;
    }
  }
  return messages;
}

transport::WorkcellState WorkcellRunner::workcell_state() {
  transport::WorkcellState state;
  state.header = {options_.source, state_seq_++, time_s()};
  const auto q = sim_->q();
  for (int j = 0; j < 6; ++j) state.q_rad[j] = q[j];
  state.wrench_E = to_array(observe().wrench_E);
  state.X_WE = pose_value(sim_->X_WE());
  using C = transport::WorkcellState::Controller;
  state.controller = interpreter_.halted() ? C::kError : controller_->running() ? C::kExecuting : C::kIdle;
  state.last_done_seq = interpreter_.last_done_seq();
  state.executing_seq = interpreter_.executing_seq();
  state.queued_commands = static_cast<std::uint32_t>(interpreter_.queued());
  const auto g = sim_->gripper();
  state.gripper_closed = !g.grasped.empty();
  state.gripper_width_m = g.opening_m;
  state.ack_seq = receiver_.ack_seq();
  state.grasped = g.grasped;
  return state;
}

void WorkcellRunner::join(const transport::OperatorControl& control, std::vector<Message>& messages) {
  // A copy of the request of a station already joined: answered again while that station has
  // not resumed (the answer may have been lost), ignored after; an earlier incarnation's copy
  // is stale.
  if (control.stream_id < joined_incarnation_ || (control.stream_id == joined_incarnation_ && !join_pending_)) return;
  if (control.stream_id > joined_incarnation_) {
    // The old station's operator is gone: what she queued is dropped, the arm holds where it is
    // (the running command fails), and whatever of hers is still in the link is held until the
    // new station's resume discards it.
    const std::string why = "a restarted station joined the mission: holding position until its resume";
    if (running_primitive_) {
      join_stopped_seq_ = interpreter_.executing_seq();
      controller_->stop(why, controller_input());
    }
    interpreter::Output out = interpreter_.abort(time_s(), observe());
    for (auto& d : out.statuses) d.reason = "discarded: " + why;
    out.alerts.push_back(alert(transport::Alert::Severity::kWarning, "station_joined", why));
    emit(out, messages);
    failure_.reset();  // the old station's failure: the new one never sent that command
    joined_incarnation_ = control.stream_id;
    join_pending_ = true;
  }
  auto answer = environment_update("resync", receiver_.ack_seq(), false);
  answer.header.seq = env_seq_++;
  messages.emplace_back(std::move(answer));
  messages.emplace_back(workcell_state());
}

std::vector<TraceRow> WorkcellRunner::take_trace() {
  std::vector<TraceRow> out;
  out.swap(trace_);
  return out;
}

}  // namespace teleprog::workcell
