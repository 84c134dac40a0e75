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

double ProgramSession::stream_time_s(std::size_t index) const {
  double t = 0;
  for (const auto& c : streams_[index].commands) t += operator_time_s(c);
  return t;
}

std::vector<transport::Message> ProgramSession::poll(double now_s) {
  if (refusal_) return {};
  if (start_s_ < 0) {
    start_s_ = now_s;
    next_ready_s_ = now_s;
    if (!streams_.empty()) {
      const double t = stream_time_s(0);
      next_ready_s_ += t;
      operator_time_s_ += t;
    }
  }
  // The operator closes a stream once she performed its motions in the virtual world (§8).
  while (next_stream_ < streams_.size() && now_s >= next_ready_s_ && !supervisor_.halted()) {
    auto& stream = streams_[next_stream_];
    SentStream sent;
    sent.first_seq = supervisor_.next_seq();
    sent.id = supervisor_.submit(stream.commands, now_s);
    sent.commands = std::move(stream.commands);  // handed on: a long program is not kept twice
    if (sent.id != 0) sent_.push_back(std::move(sent));
    ++next_stream_;
    if (next_stream_ < streams_.size()) {
      const double t = stream_time_s(next_stream_);
      next_ready_s_ += t;
      operator_time_s_ += t;
    }
  }
  return supervisor_.step(now_s);
}

std::vector<SentStream> ProgramSession::take_streams() {
  std::vector<SentStream> out;
  out.swap(sent_);
  return out;
}

void ProgramSession::receive(const transport::Message& message, double now_s) {
  const auto* state = std::get_if<transport::WorkcellState>(&message);
  if (state && supervisor_.numbered_elsewhere(*state) && !refusal_) {
    // The workcell acknowledged a seq this program never gave: another station's mission. A
    // written program starts a mission; it cannot take over one in progress (a live session
    // joins it: it takes its model from the workcell), and its seqs would be taken for the
    // other station's.
    refusal_ = "the workcell is mid-mission (it acknowledged seq " + std::to_string(state->ack_seq) +
               "): a written program cannot join it; a live session (--scenario with a plan) can";
  }
  supervisor_.on_message(message, now_s);
}

std::optional<double> ProgramSession::next_event_s(double now_s) const {
  if (start_s_ < 0) return now_s;
  std::optional<double> next = supervisor_.next_event_s(now_s);
  if (next_stream_ < streams_.size() && !supervisor_.halted()) {
    next = std::max(now_s, next ? std::min(*next, next_ready_s_) : next_ready_s_);
  }
  return next;
}

bool ProgramSession::done() const {
  if (supervisor_.halted() || refusal_) return true;
  return next_stream_ == streams_.size() && supervisor_.idle();
}

supervisor::RunSummary ProgramSession::summary() const {
  supervisor::RunEnd end;
  end.start_s = start_s_;
  end.operator_time_s = operator_time_s_;
  end.finished = next_stream_ == streams_.size();
  end.failure = refusal_;
  return supervisor::summarize(supervisor_, end);
}

}  // namespace teleprog::station
