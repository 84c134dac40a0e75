#include "operator_station/app/program_session.h"

#include "common/lang/validator.h"

#include <cmath>
#include <stdexcept>

namespace teleprog::station {
namespace {

double norm3(const lang::Arg& a) {
  if (a.form != lang::Arg::Form::kVector) return 0.0;  // 0 shorthand or a label
  double s = 0;
  for (const auto& c : a.scalars) s += c.coef * c.coef;
  return std::sqrt(s);
}

}  // namespace

ProgramSession::ProgramSession(const lang::Program& program, ProgramSessionConfig config)
    : config_(std::move(config)), streams_(program.streams), supervisor_(config_.supervisor) {
  std::size_t commands = 0;
  for (const auto& s : streams_) commands += s.commands.size();
  if (commands == 0) throw std::invalid_argument("the program has no commands");
  if (!(config_.operator_speed_m_per_s > 0) || !(config_.operator_speed_rad_per_s > 0)) {
    throw std::invalid_argument("operator speeds must be > 0");
  }
}

double ProgramSession::operator_time_s(const lang::Command& c) const {
  switch (c.op) {
    case lang::Op::kMove:
      return norm3(c.args.at(0)) / config_.operator_speed_m_per_s +
             norm3(c.args.at(1)) / config_.operator_speed_rad_per_s;
    case lang::Op::kSlide: return norm3(c.args.at(0)) / config_.operator_speed_m_per_s;
    case lang::Op::kPivot: return norm3(c.args.at(3)) / config_.operator_speed_rad_per_s;
    case lang::Op::kGrasp:
    case lang::Op::kRelease:
    case lang::Op::kInsert: return config_.grasp_time_s;
    default: return 0.0;
  }
}

std::vector<transport::Message> ProgramSession::step(double now_s) {
  if (start_s_ < 0) {
    start_s_ = now_s;
    next_ready_s_ = now_s;
    if (!streams_.empty()) {
      double t = 0;
      for (const auto& c : streams_.front().commands) t += operator_time_s(c);
      next_ready_s_ += t;
      operator_time_s_ += t;
    }
  }
  // The operator closes a stream once she performed its motions in the virtual world (§8).
  while (next_stream_ < streams_.size() && now_s >= next_ready_s_ && !supervisor_.halted()) {
    const auto& stream = streams_[next_stream_];
    const std::uint64_t first_seq = supervisor_.commands().empty()
                                        ? 1
                                        : supervisor_.commands().back().seq + 1;
    const std::uint64_t id = supervisor_.submit(stream.commands, now_s);
    if (id != 0 && sink_) sink_(id, first_seq, stream.commands);
    ++next_stream_;
    if (next_stream_ < streams_.size()) {
      double t = 0;
      for (const auto& c : streams_[next_stream_].commands) t += operator_time_s(c);
      next_ready_s_ += t;
      operator_time_s_ += t;
    }
  }
  return supervisor_.step(now_s);
}

void ProgramSession::on_message(const transport::Message& message, double now_s) {
  supervisor_.on_message(message, now_s);
}

bool ProgramSession::done() const {
  if (supervisor_.halted()) return true;
  return next_stream_ == streams_.size() && supervisor_.idle();
}

ProgramSummary ProgramSession::summary() const {
  ProgramSummary s;
  s.start_s = start_s_;
  s.operator_time_s = operator_time_s_;
  s.stats = supervisor_.stats();
  const auto& commands = supervisor_.commands();
  bool all_done = next_stream_ == streams_.size() && !commands.empty();
  double last = -1;
  for (const auto& c : commands) {
    all_done = all_done && c.state == supervisor::CommandState::kDone;
    if (supervisor::is_final(c.state)) last = std::max(last, c.finished_s);
    if (s.failure_reason.empty() &&
        (c.state == supervisor::CommandState::kFailed || c.state == supervisor::CommandState::kRejected)) {
      s.failure_reason = "seq " + std::to_string(c.seq) + " " + lang::op_name(c.command.op) + " " +
                         supervisor::state_name(c.state) + ": " + c.reason;
    }
  }
  s.success = all_done;
  s.last_confirmation_s = last;
  s.task_time_s = all_done && last >= 0 ? last - start_s_ : -1;
  if (!all_done && s.failure_reason.empty()) s.failure_reason = "unfinished";
  return s;
}

}  // namespace teleprog::station
