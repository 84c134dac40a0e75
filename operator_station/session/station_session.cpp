#include "operator_station/session/station_session.h"

#include "common/lang/ast.h"
#include "common/lang/feature_label.h"
#include "common/log/log.h"
#include "common/robot/geometry.h"
#include "common/scenario/scenario.h"
#include "operator_station/session/arm_guard.h"
#include "operator_station/world/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teleprog::session {
namespace {

using geometry::Pose;
using geometry::Vector3;

cmdgen::MotionMode motion_mode(filter::Mode m) {
  switch (m) {
    case filter::Mode::free_general: return cmdgen::MotionMode::kFree;
    case filter::Mode::free_freeze_position: return cmdgen::MotionMode::kFreeFrozenPosition;
    case filter::Mode::free_freeze_orientation: return cmdgen::MotionMode::kFreeFrozenOrientation;
    case filter::Mode::freeze: return cmdgen::MotionMode::kFreeze;
    case filter::Mode::slide: return cmdgen::MotionMode::kSlide;
    case filter::Mode::pivot: return cmdgen::MotionMode::kPivot;
    case filter::Mode::push: return cmdgen::MotionMode::kPush;
    case filter::Mode::push_align: return cmdgen::MotionMode::kPivot;
  }
  return cmdgen::MotionMode::kFree;
}

void check_config(const SessionConfig& c) {
  if (c.max_recoveries < 0) {
    throw std::invalid_argument("SessionConfig.max_recoveries: must be >= 0, got " + std::to_string(c.max_recoveries));
  }
  if (!(c.environment_timeout_s > 0) || !std::isfinite(c.environment_timeout_s)) {
    throw std::invalid_argument("SessionConfig.environment_timeout_s: must be finite and > 0, got " +
                                std::to_string(c.environment_timeout_s));
  }
  if (!(c.report_timeout_s >= 0) || !std::isfinite(c.report_timeout_s)) {
    throw std::invalid_argument("SessionConfig.report_timeout_s: must be finite and >= 0, got " +
                                std::to_string(c.report_timeout_s));
  }
}

transport::Alert station_alert(transport::Alert::Severity severity, const std::string& code, const std::string& message,
                               double t_s) {
  transport::Alert a;
  a.header = {"station", 0, t_s};
  a.severity = severity;
  a.code = code;
  a.message = message;
  return a;
}

}  // namespace

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::kRunning: return "running";
    case Phase::kJoining: return "joining";
    case Phase::kAwaitingEnvironment: return "awaiting_environment";
    case Phase::kAwaitingOperator: return "awaiting_operator";
    case Phase::kFinished: return "finished";
    case Phase::kFailed: return "failed";
  }
  return "?";
}

SessionModel model_of(const scenario::Scenario& s) {
  SessionModel m;
  m.scene = world::build_scene(s.objects, s.wanted, s.unwanted);
  if (m.scene.find(kToolName) != nullptr) {
    throw std::invalid_argument(s.source + ": scene object name '" + kToolName + "' is reserved for the station's tool");
  }
  m.robot = s.robot.model;
  m.q0 = s.robot.initial_given ? s.robot.q0 : robot::default_start_configuration(m.robot);
  // The workcell runner's start pose of E: FK of the stated configuration, else its default.
  m.X_WE0 = s.robot.initial_given ? m.robot.X_WB * robot::flange_pose(m.robot, s.robot.q0)
                                  : robot::default_start_X_W6(m.robot);
  m.gripper_opening_m = s.robot.gripper_opening_m.value_or(m.gripper_opening_m);
  return m;
}

StationSession::StationSession(SessionModel model, SessionConfig config)
    : config_((check_config(config), std::move(config))),
      model_(std::move(model)),
      site_(model_.scene, model_.robot, model_.q0, config_.site, model_.X_WE0),
      gen_(config_.generator, model_.robot.X_WB.linear().transpose()),
      supervisor_(config_.supervisor) {
  refresh();
}

StationSession::~StationSession() = default;

void StationSession::begin_call() {
  out_.streams.clear();
  out_.alerts.clear();
  out_.command_changes.clear();
  out_.remote_error.reset();
  out_.uplink.clear();
  out_.sensed_moves.clear();
}

void StationSession::refresh() {
  if (site_changed_) site_.observe(out_.seen);
  site_changed_ = false;
  out_.phase = phase_;
  out_.q_arm = site_.q_arm();
  out_.arm_following = site_.arm() != nullptr;
  out_.stats = supervisor_.stats();
  out_.failure = failure_.value_or("");
  out_.recoveries = recoveries_;
  out_.joins = joined_ ? 1 : 0;
  changes_.collect(supervisor_.commands(), out_.command_changes);
  refresh_display();
}

void StationSession::receive(const transport::Message& message, double now_s) {
  note_display_message(message, now_s);
  if (const auto* u = std::get_if<transport::EnvironmentUpdate>(&message)) {
    if (u->reason == "resync" && phase_ == Phase::kJoining) {
      join_answer_ = *u;
      updates_.receive(*u, true, site_);  // the remote site as it holds still for the join
      return;
    }
    // An answer to the station's request while it waits for one is the current state; a late
    // answer to a repeated request (slow links) is as old as any other update.
    const bool current = u->reason == "request" && phase_ == Phase::kAwaitingEnvironment && error_ &&
                         u->related_seq == error_->seq;
    updates_.receive(*u, current, site_);
    if (current) env_deadline_s_ = -1;  // answered
    return;
  }
  if (const auto* state = std::get_if<transport::WorkcellState>(&message)) {
    check_numbering(*state, now_s);
    if (phase_ == Phase::kJoining) join_state_ = *state;
  }
  if (const auto* a = std::get_if<transport::Alert>(&message)) {
    received_alerts_.push_back(*a);
    reports_.receive(*a);
    take_error_report();
  }
  supervisor_.on_message(message, now_s);
}

void StationSession::take_error_report() {
  if (phase_ != Phase::kAwaitingEnvironment || !error_ || env_deadline_s_ < 0) return;
  if (auto report = reports_.take(error_->seq)) {
    // The environment at the failure, after which the remote holds still: current for every
    // object, as an answer to a request would be.
    updates_.receive(*report, true, site_);
    env_deadline_s_ = -1;
    log::debug("error report of seq {}: {} object(s) sensed", error_->seq, report->objects.size());
  }
}

transport::OperatorControl StationSession::environment_request(double now_s) const {
  transport::OperatorControl c;
  c.header = {config_.supervisor.source, 0, now_s};
  c.kind = transport::OperatorControl::Kind::kRequestEnvironment;
  c.stream_id = error_ ? error_->stream_id : 0;
  c.seq = error_ ? error_->seq : 0;
  return c;
}

const SessionOutput& StationSession::poll(double now_s) {
  begin_call();
  out_.alerts.swap(received_alerts_);
  std::vector<transport::Message>& out = out_.uplink;
  if (start_s_ < 0) {
    start_s_ = now_s;
    t_loop_s_ = now_s;
  }
  if (!failure_) {
    if (auto e = supervisor_.take_error()) begin_recovery(*e, now_s);
  }
  if (!failure_ && phase_ == Phase::kJoining) step_join(now_s);
  if (!failure_ && phase_ == Phase::kAwaitingEnvironment) {
    if (env_deadline_s_ < 0) {
      finish_recovery(now_s);
    } else if (now_s > env_deadline_s_) {
      log::info("no error report for seq {}: requesting the environment", error_->seq);
      out.emplace_back(environment_request(now_s));
      env_deadline_s_ = now_s + config_.environment_timeout_s;
    }
  }
  if (cycle_due(now_s)) {
    apply_staged_poses();  // before the operator observes the world for the cycle
  } else {
    // A cycle due now sends after it (step()), so that its streams leave in this call's order.
    // After a numbering conflict nothing goes up again, not even a resend: the workcell would
    // take this station's seqs for another's.
    if (!numbering_conflict_) {
      for (auto& m : supervisor_.step(now_s)) out.push_back(std::move(m));
    }
  }
  refresh();
  return out_;
}

void StationSession::apply_staged_poses() {
  // Sensed poses are applied where they cannot break a contact of the virtual tool.
  if (site_.has_staged() && site_.last_world().contacts.empty()) {
    site_.apply_staged();
    site_changed_ = true;
  }
}

double StationSession::next_cycle_s() const { return t_loop_s_ + config_.site.loop.period_s; }

std::optional<double> StationSession::next_event_s(double now_s) const {
  if (start_s_ < 0) return now_s;  // the first poll starts the clock
  std::optional<double> next = supervisor_.next_event_s(now_s);
  const auto earliest = [&next, now_s](double t_s) { next = std::max(now_s, next ? std::min(*next, t_s) : t_s); };
  if (failure_) return next;
  if (phase_ == Phase::kRunning) earliest(next_cycle_s() - 1e-9);  // cycle_due's tolerance
  if (phase_ == Phase::kAwaitingEnvironment) earliest(env_deadline_s_ < 0 ? now_s : env_deadline_s_);
  if (phase_ == Phase::kJoining) earliest(join_answered() ? now_s : join_deadline_s_);
  if (supervisor_.pending_error()) earliest(now_s);  // poll() takes it
  return next;
}

bool StationSession::cycle_due(double now_s) const {
  return start_s_ >= 0 && !failure_ && phase_ == Phase::kRunning && next_cycle_s() <= now_s + 1e-9;
}

const SessionOutput& StationSession::step(const SessionInput& in) {
  if (!cycle_due(in.now_s)) throw std::logic_error("StationSession::step: no cycle is due at " + std::to_string(in.now_s));
  begin_call();
  apply_staged_poses();  // (poll() has, unless the client skipped it)
  t_loop_s_ = next_cycle_s();
  out_.t_s = t_loop_s_;
  run_cycle(in);
  site_changed_ = true;
  if (!cycle_due(in.now_s)) out_.uplink = supervisor_.step(in.now_s);
  refresh();
  return out_;
}

void StationSession::run_cycle(const SessionInput& in) {
  last_step_id_ = in.step.id;
  rollback_.begin_cycle(in.step, site_.grip());  // before its events
  apply_events(in);
  const VirtualSite::CycleResult cycle = site_.cycle(in.op.handle);
  out_.loop = cycle.step;
  note_refusal(in, cycle);
  if (!cycle.push_started.empty()) updates_.moved(cycle.push_started, next_seq());
  if (!cycle.push_ended.empty()) updates_.moved(cycle.push_ended, next_seq());
  const world::StepResult& w = site_.last_world();
  figures_.max_penetration_m = std::max(figures_.max_penetration_m, -w.min_distance_m);
  trace_contacts(t_loop_s_, in.step.id);
  generate(in, cycle);
  if (!in.task_failed.empty()) {
    failure_ = "the operator's plan failed in the virtual world: " + in.task_failed;
    if (!out_.refusal.empty()) *failure_ += " (its last motions were refused: " + out_.refusal + ")";
    phase_ = Phase::kFailed;
    return;
  }
  if (in.task_done) {
    if (auto g = gen_.flush()) submit(std::move(*g), t_loop_s_);
    task_done_s_ = t_loop_s_;
    phase_ = Phase::kFinished;
  }
}

void StationSession::apply_events(const SessionInput& in) {
  for (const auto& e : in.op.events) {
    switch (e.kind) {
      case master::OperatorEventKind::grasp:
        site_.grasp(e.object);
        updates_.moved(e.object, next_seq());
        break;
      case master::OperatorEventKind::release: {
        const std::string held = site_.grip().object;
        // Sensed before the release runs: where it no longer is.
        if (site_.release()) updates_.moved(held, next_seq());
        break;
      }
      case master::OperatorEventKind::select_mode: site_.select_mode(e.mode); break;
      case master::OperatorEventKind::insert: break;  // for the generator (generate)
    }
  }
}

void StationSession::generate(const SessionInput& in, const VirtualSite::CycleResult& cycle) {
  const world::World& world = site_.world();
  const world::StepResult& w = site_.last_world();
  const Pose X_BW = model_.robot.X_WB.inverse();
  cmdgen::Sample s;
  s.t_s = t_loop_s_;
  s.X_BE = X_BW * world.X_WE();
  s.mode = motion_mode(cycle.step.mode);
  s.contacts.reserve(w.contacts.size());
  for (const auto& c : w.contacts) s.contacts.push_back(cmdgen::contact_in_base(c, X_BW));
  if (s.mode == cmdgen::MotionMode::kPush) {
    const filter::PushState& push = site_.push();
    const Vector3 p_W = world.X_WE() * push.p_EoC_E;  // the pushing contact, riding with E
    s.push = cmdgen::PushContact{X_BW * p_W, X_BW.linear() * push.n_p_W};
  }
  for (const auto& e : in.op.events) {
    if (e.kind == master::OperatorEventKind::grasp) {
      s.gripper = cmdgen::GripperEvent{cmdgen::GripperEvent::Kind::kGrasp, lang::feature_label(e.object, lang::Feature::kGraspSide1),
                                       lang::feature_label(e.object, lang::Feature::kGraspSide2)};
    } else if (e.kind == master::OperatorEventKind::release) {
      s.gripper = cmdgen::GripperEvent{cmdgen::GripperEvent::Kind::kRelease, "", ""};
    } else if (e.kind == master::OperatorEventKind::insert) {
      cmdgen::InsertRequest r;
      r.peg = lang::feature_label(world.held(), lang::Feature::kPegTip);
      r.hole = e.insert.hole;
      // Default: along the fingers, E's z axis (the flange faces the hole).
      r.axis_B = X_BW.linear() * e.insert.axis_W.value_or(world.X_WE().linear().col(2));
      r.depth_m = e.insert.depth_m;
      r.clearance_m = std::max(e.insert.clearance_m, 1e-5);  // the generator needs > 0
      s.insert = r;
    }
  }
  rollback_.sample(t_loop_s_, in.step.id);
  last_sample_s_ = t_loop_s_;
  for (auto& g : gen_.step(s)) submit(std::move(g), t_loop_s_);
}

void StationSession::note_refusal(const SessionInput& in, const VirtualSite::CycleResult& cycle) {
  const bool collision = cycle.step.world_status == world::StepStatus::refused_unwanted_collision;
  const bool kinematics = cycle.step.world_status == world::StepStatus::refused_kinematics;
  if ((collision || kinematics) && !refusing_) {
    collision ? ++figures_.unwanted_collisions : ++figures_.arm_refusals;
    out_.refusal = !cycle.step.guard.accepted
                       ? cycle.step.guard.message
                       : "unwanted collision: '" + cycle.blocking_1 + "' would hit '" + cycle.blocking_2 + "'";
    log::warn("t {:.3f} s, plan step {}: motion refused, master frozen: {}", t_loop_s_, in.step.id, out_.refusal);
    out_.alerts.push_back(
        station_alert(transport::Alert::Severity::kWarning, "motion_refused", out_.refusal, t_loop_s_));
  }
  refusing_ = collision || kinematics;
  if (!refusing_) out_.refusal.clear();
}

void StationSession::trace_contacts(double t_s, int step_id) {
  if (!log::debug_enabled()) return;  // the trace builds strings: not in every cycle for nothing
  const world::World& world = site_.world();
  const world::StepResult& w = site_.last_world();
  std::string now;
  for (const auto& c : w.contacts) {
    now += " " + world.body_name(c.f1.object) + "/" + world.body_name(c.f2.object) + ":" + world::to_string(c.type) +
           fmt::format(" n ({:.2f}, {:.2f}, {:.2f})", c.n_W.x(), c.n_W.y(), c.n_W.z());
  }
  if (w.status == world::StepStatus::refused_unwanted_collision) now += " refused(" + w.blocking_1 + "/" + w.blocking_2 + ")";
  if (w.status == world::StepStatus::refused_kinematics) now += " refused(arm kinematics)";
  if (now == traced_contacts_) return;
  traced_contacts_ = now;
  const Vector3 p = world.X_WE().translation();
  log::debug("t {:.3f} s, plan step {}, E at ({:.5f}, {:.5f}, {:.5f}): contacts{}", t_s, step_id, p.x(), p.y(), p.z(),
             now.empty() ? " none" : now);
}

std::uint64_t StationSession::next_seq() const { return supervisor_.next_seq(); }

void StationSession::submit(cmdgen::GeneratedStream stream, double now_s) {
  SubmittedStream record;
  record.first_seq = next_seq();
  record.id = supervisor_.submit(stream.commands, now_s);
  if (record.id != 0) rollback_.stream_closed(record.id, stream.t_end_s);
  record.stream = std::move(stream);
  out_.streams.push_back(std::move(record));
}

void StationSession::begin_recovery(const supervisor::RemoteError& e, double now_s) {
  std::vector<transport::Message>& out = out_.uplink;
  error_ = e;
  out_.remote_error = e;
  if (recoveries_ >= config_.max_recoveries) {
    failure_ = "remote error at seq " + std::to_string(e.seq) + " (" + e.op + "): " + e.reason + "; giving up after " +
               std::to_string(recoveries_) + " recoveries";
    phase_ = Phase::kFailed;
    out.emplace_back(supervisor_.abort(now_s));
    return;
  }
  log::info("remote error at seq {} ({}): {}; holding the operator", e.seq, e.op, e.reason);
  phase_ = Phase::kAwaitingEnvironment;
  // The rollback needs the workcell's sensed environment (a failed guard senses nothing): its
  // error report, else the answer to a request.
  env_deadline_s_ = now_s + config_.report_timeout_s;
  take_error_report();
  if (env_deadline_s_ >= 0 && e.inferred) {
    // Inferred from a WorkcellState: the failed status was lost, and most likely its report too.
    out.emplace_back(environment_request(now_s));
    env_deadline_s_ = now_s + config_.environment_timeout_s;
  }
}

void StationSession::roll_back_to(int step_id) {
  // E where the remote reported it, the model at the sensed poses, the hand holding what it held
  // when the step began. (The model keeps an object's pose from before its grasp, so rolling back
  // past a grasp puts it where it was; rolling back past a release puts it in the hand again.)
  const Grip grip = rollback_.grip_at(step_id).value_or(site_.grip());
  // Holding an object, the hand goes where the object was sensed: the reported flange is behind
  // the compliant wrist, whose deflection under a preload (mm at 10 N) would put the modelled
  // object into the surface it is pressed on. The whole sensed pose: the object may have turned
  // in the grasp (a guarded edge pressed 4 mm past the model turns a block by ~0.01 rad), and the
  // next pivot's landing is predicted from the object's tilt, not the flange's.
  Pose X_WE = to_pose(error_->X_WE);
  const auto& sensed = updates_.sensed_current();
  if (const auto o = sensed.find(grip.object); !grip.object.empty() && o != sensed.end()) {
    X_WE = o->second * grip.X_EO.inverse();
  }
  log::debug("rollback to plan step {} (holding '{}'): E at {}", step_id, grip.object, geometry::to_string(X_WE));
  for (const auto& [name, X] : sensed) log::debug("  sensed '{}' at {}", name, geometry::to_string(X));
  site_.roll_back(X_WE, grip);
}

void StationSession::finish_recovery(double now_s) {
  // A failed stream the session did not send (no id known): the step before the current one.
  int step = rollback_.step_of_stream(error_->stream_id, std::max(0, last_step_id_ - 1));
  roll_back_to(step);
  site_changed_ = true;
  // A contact step cannot restart without its contact, which the remote's compliance may leave a
  // fraction of a millimetre open: restart from its fallback (the operator's last approach).
  if (const StepMark* m = rollback_.mark(step); m && m->needs_contact && m->fallback >= 0 && !site_.in_contact()) {
    step = m->fallback;
    roll_back_to(step);
  }
  gen_.reset();
  recovered_below_seq_ = next_seq();
  out_.restart_step = step;
  if (config_.resume == ResumeBy::kOperator) {
    phase_ = Phase::kAwaitingOperator;  // rolled back; operator_resume() goes on
    return;
  }
  resume_after_recovery(now_s, step);
}

void StationSession::resume_after_recovery(double now_s, int step) {
  out_.uplink.emplace_back(supervisor_.resume(now_s));
  out_.restart_step = step;
  ++recoveries_;
  phase_ = Phase::kRunning;
  task_done_s_ = -1;
  t_loop_s_ = std::max(now_s, last_sample_s_);
  reports_.forget_through(error_->seq);
  error_.reset();
}

void StationSession::check_numbering(const transport::WorkcellState& state, double now_s) {
  if (!supervisor_.numbered_elsewhere(state) || phase_ == Phase::kJoining || failure_) return;
  if (phase_ == Phase::kRunning && supervisor_.commands().empty()) {
    log::info("the workcell is mid-mission (it acknowledged seq {}): joining it", state.ack_seq);
    phase_ = Phase::kJoining;
    join_deadline_s_ = now_s;  // the next poll asks
    return;
  }
  // Too late to join: this station numbered commands that the workcell takes for another's.
  failure_ = "the workcell acknowledged seq " + std::to_string(state.ack_seq) +
             ", beyond this station's commands (next " + std::to_string(supervisor_.next_seq()) +
             "): another station's mission is in progress; this station stops (restart it to join)";
  log::error("{}", *failure_);
  phase_ = Phase::kFailed;
  numbering_conflict_ = true;
}

bool StationSession::join_answered() const {
  // The state must be from the answer or after it: the arm holds still from then on.
  return join_answer_ && join_state_ && join_state_->header.sent_s >= join_answer_->header.sent_s;
}

void StationSession::step_join(double now_s) {
  if (join_answered()) {
    finish_join(now_s);
  } else if (now_s >= join_deadline_s_) {
    out_.uplink.emplace_back(supervisor_.join_request(config_.incarnation, now_s));
    join_deadline_s_ = now_s + config_.environment_timeout_s;
  }
}

void StationSession::finish_join(double now_s) {
  const transport::WorkcellState& state = *join_state_;
  const Pose X_WE = to_pose(state.X_WE);
  Grip grip;
  const auto& sensed = updates_.sensed_current();
  if (const auto o = sensed.find(state.grasped); !state.grasped.empty() && o != sensed.end()) {
    grip = Grip{state.grasped, X_WE.inverse() * o->second};
  }
  site_.roll_back(X_WE, grip);  // E, the arm and the hand where the workcell holds them
  site_changed_ = true;
  gen_.reset();  // the workcell's frames, mode and tolerances are the old station's: state them again
  const std::uint64_t ack_seq = join_answer_->related_seq;
  out_.uplink.emplace_back(supervisor_.join(ack_seq, now_s));
  const std::string text = "joined the mission in progress: the workcell had acknowledged seq " +
                           std::to_string(ack_seq) + "; the model is the workcell's; commands from seq " +
                           std::to_string(supervisor_.next_seq());
  log::info("{}", text);
  out_.alerts.push_back(station_alert(transport::Alert::Severity::kInfo, "joined", text, now_s));
  phase_ = Phase::kRunning;
  joined_ = true;
  t_loop_s_ = std::max(t_loop_s_, now_s);
  join_answer_.reset();
  join_state_.reset();
}

bool StationSession::done() const {
  if (failure_) return true;
  return phase_ == Phase::kFinished && !supervisor_.halted() && supervisor_.idle();
}

supervisor::RunSummary StationSession::summary() const {
  supervisor::RunEnd end;
  end.start_s = start_s_;
  end.operator_time_s = task_done_s_ >= 0 ? task_done_s_ - start_s_ : std::max(0.0, t_loop_s_ - start_s_);
  end.finished = phase_ == Phase::kFinished;
  end.recovered_below_seq = recovered_below_seq_;
  end.failure = failure_;
  return supervisor::summarize(supervisor_, end);
}

SessionFigures StationSession::figures() const {
  SessionFigures f = figures_;
  f.recoveries = recoveries_;
  return f;
}

}  // namespace teleprog::session
