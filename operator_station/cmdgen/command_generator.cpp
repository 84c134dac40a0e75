#include "operator_station/cmdgen/command_generator.h"

#include "operator_station/cmdgen/commands.h"
#include "operator_station/cmdgen/detail/rounding.h"
#include "operator_station/cmdgen/detail/stream_commands.h"
#include "operator_station/cmdgen/detail/stream_plan.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace teleprog::cmdgen {
namespace {

using detail::round_to;
using lang::Command;

bool contains(const std::vector<ContactKey>& sorted, const ContactKey& k) {
  return std::binary_search(sorted.begin(), sorted.end(), k);
}

void positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    std::ostringstream os;
    os << "GeneratorConfig." << name << " must be a finite number > 0, got " << v;
    throw std::invalid_argument(os.str());
  }
}

void decimals(int v, const char* name) {
  if (v < 0 || v > 9) {
    throw std::invalid_argument(std::string("GeneratorConfig.") + name +
                                " must be in 0..9, got " + std::to_string(v));
  }
}

}  // namespace

const char* to_string(MotionMode mode) {
  switch (mode) {
    case MotionMode::kFree: return "free";
    case MotionMode::kFreeFrozenOrientation: return "free-frozen-orientation";
    case MotionMode::kFreeFrozenPosition: return "free-frozen-position";
    case MotionMode::kFreeze: return "freeze";
    case MotionMode::kSlide: return "slide";
    case MotionMode::kPivot: return "pivot";
    case MotionMode::kPush: return "push";
  }
  return "?";
}

const char* to_string(StreamEnd end) {
  switch (end) {
    case StreamEnd::kContactAdded: return "contact-added";
    case StreamEnd::kContactRemoved: return "contact-removed";
    case StreamEnd::kModeChanged: return "mode-changed";
    case StreamEnd::kMaxTime: return "max-time";
    case StreamEnd::kGripper: return "gripper";
    case StreamEnd::kProcedure: return "procedure";
    case StreamEnd::kFlush: return "flush";
  }
  return "?";
}

void validate(const GeneratorConfig& c) {
  positive(c.max_stream_s, "max_stream_s");
  positive(c.tunnel_eps_t_m, "tunnel_eps_t_m");
  positive(c.tunnel_eps_r_rad, "tunnel_eps_r_rad");
  positive(c.eps_p_m, "eps_p_m");
  positive(c.eps_o_rad, "eps_o_rad");
  if (!(c.guard_factor >= 1.0) || !std::isfinite(c.guard_factor)) {
    throw std::invalid_argument("GeneratorConfig.guard_factor must be a finite number >= 1, got " +
                                std::to_string(c.guard_factor));
  }
  positive(c.slide_off_accel_m_per_s2, "slide_off_accel_m_per_s2");
  positive(c.slide_into_contact_guard, "slide_into_contact_guard");
  positive(c.departure_m, "departure_m");
  positive(c.secondary_min, "secondary_min");
  decimals(c.length_decimals, "length_decimals");
  decimals(c.angle_decimals, "angle_decimals");
  decimals(c.time_decimals, "time_decimals");
  decimals(c.axis_decimals, "axis_decimals");
}

namespace {

detail::Quanta quanta_of(const GeneratorConfig& c) {
  validate(c);
  return {detail::pow10(c.length_decimals), detail::pow10(c.angle_decimals),
          detail::pow10(c.time_decimals), detail::pow10(c.axis_decimals)};
}

const Matrix3& checked_rotation(const Matrix3& R_BW) {
  const bool rotation = R_BW.allFinite() &&
                        (R_BW.transpose() * R_BW - Matrix3::Identity()).norm() < 1e-9 &&
                        std::abs(R_BW.determinant() - 1.0) < 1e-9;
  if (!rotation) {
    std::ostringstream os;
    os << "CommandGenerator: R_BW is not a rotation matrix:\n" << R_BW;
    throw std::invalid_argument(os.str());
  }
  return R_BW;
}

}  // namespace

CommandGenerator::CommandGenerator(GeneratorConfig config, const Matrix3& R_BW)
    : config_(config), quanta_(quanta_of(config_)), R_BW_(checked_rotation(R_BW)), remote_(quanta_) {}

void CommandGenerator::check_sample(const Sample& s) const {
  std::ostringstream os;
  if (!std::isfinite(s.t_s)) {
    os << "Sample: t_s is not finite (" << s.t_s << ")";
  } else if (!buffer_.empty() && !(s.t_s > buffer_.back().t_s)) {
    os << "Sample at t_s = " << s.t_s << ": time must increase (previous sample at "
       << buffer_.back().t_s << ")";
  } else if (!geometry::is_finite(s.X_BE)) {
    os << "Sample at t_s = " << s.t_s << ": X_BE is not finite";
  } else if (s.mode == MotionMode::kPush && !s.push) {
    os << "Sample at t_s = " << s.t_s << ": push mode needs the pushing contact (Sample::push)";
  } else if (s.insert && !(s.insert->depth_m > 0 && s.insert->clearance_m > 0 &&
                           s.insert->axis_B.norm() > 0)) {
    os << "Sample at t_s = " << s.t_s << ": insert request needs depth > 0 (" << s.insert->depth_m
       << "), clearance > 0 (" << s.insert->clearance_m << ") and a non-zero axis_B";
  } else {
    for (const auto& c : s.contacts) {
      if (!(c.n_B.norm() > 0) || !c.n_B.allFinite() || !c.p_B.allFinite()) {
        os << "Sample at t_s = " << s.t_s << ": contact " << world::describe(c.f1, c.f2)
           << " has no valid normal or contact point";
        break;
      }
    }
  }
  if (!os.str().empty()) throw std::invalid_argument(os.str());
}

void CommandGenerator::open(std::vector<Sample> samples) {
  buffer_ = std::move(samples);
  state_index_ = buffer_.empty() ? 0 : buffer_.size() - 1;
  if (!buffer_.empty()) {
    open_keys_ = detail::keys_of(buffer_[state_index_].contacts);
    open_mode_ = buffer_[state_index_].mode;
  }
}

std::vector<GeneratedStream> CommandGenerator::step(const Sample& s) {
  check_sample(s);
  std::vector<GeneratedStream> out;
  auto emit = [&out](std::optional<GeneratedStream> g) {
    if (g) out.push_back(std::move(*g));
  };
  if (!has_nominal_) {
    remote_.nominal_X_BE = s.X_BE;
    has_nominal_ = true;
  }
  if (buffer_.empty()) {
    open({s});
  } else if (const std::vector<ContactKey> keys = detail::keys_of(s.contacts); keys != open_keys_) {
    step_contacts_changed(s, keys, out);
  } else if (s.mode != open_mode_) {
    const Sample last = buffer_.back();
    emit(close(StreamEnd::kModeChanged, Transition::kNone, nullptr));
    open({last, s});
  } else {
    buffer_.push_back(s);
    if (s.t_s - buffer_.front().t_s >= config_.max_stream_s - 1e-9) {
      emit(close(StreamEnd::kMaxTime, Transition::kNone, nullptr));
      open({s});
    }
  }
  if (s.gripper || s.insert) {
    emit(close(s.insert ? StreamEnd::kProcedure : StreamEnd::kGripper, Transition::kNone, &s));
    if (s.insert) {
      buffer_.clear();       // the procedure's outcome is the remote's: restart from the
      has_nominal_ = false;  // next sample's pose
    } else {
      open({s});
    }
  }
  return out;
}

void CommandGenerator::step_contacts_changed(const Sample& s, const std::vector<ContactKey>& keys,
                                             std::vector<GeneratedStream>& out) {
  const Sample last = buffer_.back();
  const bool added = std::any_of(keys.begin(), keys.end(),
                                 [&](const ContactKey& k) { return !contains(open_keys_, k); });
  bool departure = true;
  if (!added) {
    // Removed only: a decisive pull along a removed contact's normal leaves it (§6.3.6);
    // otherwise, while sliding, MO slid off the feature (§8.4.1, Figure 17-b).
    const Pose motion = s.X_BE * last.X_BE.inverse();
    departure = false;
    for (const auto& c : last.contacts) {
      if (contains(keys, key_of(c))) continue;
      const Vector3 moved = motion * c.p_B - c.p_B;
      if (moved.dot(c.n_B.normalized()) >= config_.departure_m) departure = true;
    }
    if (open_mode_ != MotionMode::kSlide) departure = true;
    // A grasp or release changes what is held, and with it the contacts: nothing slid off.
    if (s.gripper) departure = true;
  }
  std::optional<GeneratedStream> g;
  if (added || !departure) {
    buffer_.push_back(s);
    g = close(added ? StreamEnd::kContactAdded : StreamEnd::kContactRemoved,
              added ? Transition::kInto : Transition::kSlideOff, nullptr);
    open({s});
  } else {
    g = close(StreamEnd::kContactRemoved, Transition::kNone, nullptr);
    open({last, s});
  }
  if (g) out.push_back(std::move(*g));
}

std::optional<GeneratedStream> CommandGenerator::flush() {
  auto g = close(StreamEnd::kFlush, Transition::kNone, nullptr);
  buffer_.clear();
  return g;
}

void CommandGenerator::reset() {
  buffer_.clear();
  remote_.forget();
  has_nominal_ = false;
  last_primary_.reset();
}

std::optional<GeneratedStream> CommandGenerator::close(StreamEnd end, Transition transition,
                                                       const Sample* event) {
  if (buffer_.empty()) return std::nullopt;
  GeneratedStream g;
  g.end = end;
  g.t_begin_s = buffer_.front().t_s;
  g.t_end_s = buffer_.back().t_s;
  g.samples = buffer_.size();
  generate_motion(g.commands, transition);
  if (event) append_event(g, *event);
  if (g.commands.empty()) return std::nullopt;
  return g;
}

void CommandGenerator::append_event(GeneratedStream& g, const Sample& event) {
  if (event.gripper) {
    if (event.gripper->kind == GripperEvent::Kind::kGrasp) {
      remote_.emit(g.commands, build::grasp(event.gripper->feature1, event.gripper->feature2));
    } else {
      remote_.emit(g.commands, build::release());
    }
  }
  if (event.insert) {
    // The axis in the remote's current task frame.
    const InsertRequest& r = *event.insert;
    const Vector3 a = remote_.R_B_current().transpose() * r.axis_B.normalized();
    const double inv_axis = quanta_.axis;
    remote_.emit(g.commands,
                 build::insert(r.peg, r.hole, round_to(a.x(), inv_axis), round_to(a.y(), inv_axis),
                               round_to(a.z(), inv_axis), round_to(r.depth_m, quanta_.length),
                               round_to(r.clearance_m, quanta_.length * 10)));
  }
}

void CommandGenerator::generate_motion(std::vector<Command>& out, Transition transition) {
  if (buffer_.size() < 2) return;
  const detail::StreamPlan plan = detail::plan_stream(buffer_, state_index_, open_keys_, transition,
                                                      last_primary_, R_BW_, config_);
  if (plan.kind == detail::MotionKind::kNone) return;
  const std::vector<std::size_t> kept = detail::kept_samples(buffer_, plan, config_);
  if (kept.empty()) return;
  const detail::ComposeContext context{config_, quanta_, R_BW_, last_primary_};
  if (!detail::compose_motion(plan, buffer_, kept, context, remote_, out)) return;
  if (const Contact* prim = plan.primary_contact()) last_primary_ = key_of(*prim);
}

lang::Program to_program(const std::vector<GeneratedStream>& streams, std::uint64_t first_id,
                         std::uint64_t first_seq) {
  lang::Program p;
  std::uint64_t seq = first_seq;
  for (std::size_t i = 0; i < streams.size(); ++i) {
    lang::Stream s;
    s.id = first_id + i;
    s.first_seq = seq;
    s.commands = streams[i].commands;
    for (auto& c : s.commands) c.seq = seq++;
    p.streams.push_back(std::move(s));
  }
  return p;
}

}  // namespace teleprog::cmdgen
