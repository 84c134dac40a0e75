#include "idl/dds/convert.h"

#include <stdexcept>
#include <string>

namespace teleprog::dds {
namespace {

// Bounds of idl/teleprog.idl (fastddsgen 2.3 does not enforce them).
constexpr std::size_t kMaxCommands = transport::kMaxCommandsPerMessage;
constexpr std::size_t kMaxBodyBytes = transport::kMaxStreamBodyBytes;
constexpr std::size_t kMaxObjects = transport::kMaxObjectsPerUpdate;

void check_bound(std::size_t size, std::size_t bound, const char* field) {
  if (size > bound) {
    throw std::invalid_argument(std::string(field) + ": " + std::to_string(size) +
                                " elements exceed the IDL bound of " + std::to_string(bound));
  }
}

msg::Header to_idl(const transport::Header& h) {
  msg::Header out;
  out.source(h.source);
  out.seq(h.seq);
  out.sent_s(h.sent_s);
  return out;
}
transport::Header from_idl(const msg::Header& h) { return {h.source(), h.seq(), h.sent_s()}; }

msg::Pose to_idl(const transport::PoseValue& p) {
  msg::Pose out;
  out.p_m(p.p_m);
  out.q_wxyz(p.q_wxyz);
  return out;
}
transport::PoseValue from_idl(const msg::Pose& p) { return {p.p_m(), p.q_wxyz()}; }

std::vector<msg::ObjectPose> to_idl(const std::vector<transport::ObjectPose>& objects) {
  std::vector<msg::ObjectPose> out;
  out.reserve(objects.size());
  for (const auto& o : objects) {
    msg::ObjectPose pose;
    pose.name(o.name);
    pose.X_WO(to_idl(o.X_WO));
    pose.sensed(o.sensed);
    out.push_back(std::move(pose));
  }
  return out;
}
std::vector<transport::ObjectPose> from_idl(const std::vector<msg::ObjectPose>& objects) {
  std::vector<transport::ObjectPose> out;
  out.reserve(objects.size());
  for (const auto& o : objects) out.push_back({o.name(), from_idl(o.X_WO()), o.sensed()});
  return out;
}

// The prefix of a command's fields in errors (built only on failure).
std::string command_field(std::size_t i) {
  return "CommandStream.commands[" + std::to_string(i) + "].";
}

template <typename E>
E checked_enum(uint8_t value, uint8_t max, const char* field) {
  if (value > max) {
    throw std::invalid_argument(std::string(field) + ": unknown value " + std::to_string(value));
  }
  return static_cast<E>(value);
}

}  // namespace

msg::CommandStream to_idl(const transport::CommandStream& m) {
  check_bound(m.commands.size(), kMaxCommands, "CommandStream.commands");
  msg::CommandStream out;
  out.header(to_idl(m.header));
  out.stream_id(m.stream_id);
  out.first_seq(m.first_seq);
  out.closes_stream(m.closes_stream);
  out.retransmission(m.retransmission);
  out.commands().reserve(m.commands.size());
  for (std::size_t i = 0; i < m.commands.size(); ++i) {
    try {
      out.commands().push_back(to_idl(m.commands[i]));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(command_field(i) + e.what());
    }
  }
  return out;
}

transport::CommandStream from_idl(const msg::CommandStream& m) {
  check_bound(m.commands().size(), kMaxCommands, "CommandStream.commands");
  transport::CommandStream out;
  out.header = from_idl(m.header());
  out.stream_id = m.stream_id();
  out.first_seq = m.first_seq();
  out.closes_stream = m.closes_stream();
  out.retransmission = m.retransmission();
  out.commands.reserve(m.commands().size());
  for (std::size_t i = 0; i < m.commands().size(); ++i) {
    try {
      out.commands.push_back(from_idl(m.commands()[i]));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(command_field(i) + e.what());
    }
  }
  return out;
}

msg::CommandStreamFrame to_idl(const transport::PackedCommandStream& m) {
  check_bound(m.body.size(), kMaxBodyBytes, "CommandStreamFrame.body");
  msg::CommandStreamFrame out;
  out.header(to_idl(m.header));
  out.body(m.body);
  return out;
}

transport::PackedCommandStream from_idl(const msg::CommandStreamFrame& m) {
  check_bound(m.body().size(), kMaxBodyBytes, "CommandStreamFrame.body");
  return {from_idl(m.header()), m.body()};
}

msg::CommandStatus to_idl(const transport::CommandStatus& m) {
  msg::CommandStatus out;
  out.header(to_idl(m.header));
  out.stream_id(m.stream_id);
  out.seq(m.seq);
  out.index_in_stream(m.index_in_stream);
  out.state(static_cast<uint8_t>(m.state));
  out.ack_seq(m.ack_seq);
  out.termination(m.termination);
  out.reason(m.reason);
  out.achieved_pose(to_idl(m.achieved_pose));
  out.wrench_E(m.wrench_E);
  out.echo_sent_s(m.echo_sent_s);
  return out;
}

transport::CommandStatus from_idl(const msg::CommandStatus& m) {
  transport::CommandStatus out;
  out.header = from_idl(m.header());
  out.stream_id = m.stream_id();
  out.seq = m.seq();
  out.index_in_stream = m.index_in_stream();
  out.state = checked_enum<transport::CommandStatus::State>(m.state(), 5, "CommandStatus.state");
  out.ack_seq = m.ack_seq();
  out.termination = m.termination();
  out.reason = m.reason();
  out.achieved_pose = from_idl(m.achieved_pose());
  out.wrench_E = m.wrench_E();
  out.echo_sent_s = m.echo_sent_s();
  return out;
}

msg::WorkcellState to_idl(const transport::WorkcellState& m) {
  msg::WorkcellState out;
  out.header(to_idl(m.header));
  out.q_rad(m.q_rad);
  out.wrench_E(m.wrench_E);
  out.X_WE(to_idl(m.X_WE));
  out.controller(static_cast<uint8_t>(m.controller));
  out.last_done_seq(m.last_done_seq);
  out.executing_seq(m.executing_seq);
  out.queued_commands(m.queued_commands);
  out.gripper_closed(m.gripper_closed);
  out.gripper_width_m(m.gripper_width_m);
  out.ack_seq(m.ack_seq);
  out.grasped(m.grasped);
  return out;
}

transport::WorkcellState from_idl(const msg::WorkcellState& m) {
  transport::WorkcellState out;
  out.header = from_idl(m.header());
  out.q_rad = m.q_rad();
  out.wrench_E = m.wrench_E();
  out.X_WE = from_idl(m.X_WE());
  out.controller =
      checked_enum<transport::WorkcellState::Controller>(m.controller(), 5, "WorkcellState.controller");
  out.last_done_seq = m.last_done_seq();
  out.executing_seq = m.executing_seq();
  out.queued_commands = m.queued_commands();
  out.gripper_closed = m.gripper_closed();
  out.gripper_width_m = m.gripper_width_m();
  out.ack_seq = m.ack_seq();
  out.grasped = m.grasped();
  return out;
}

msg::EnvironmentUpdate to_idl(const transport::EnvironmentUpdate& m) {
  msg::EnvironmentUpdate out;
  out.header(to_idl(m.header));
  out.reason(m.reason);
  out.related_seq(m.related_seq);
  out.objects(to_idl(m.objects));
  return out;
}

transport::EnvironmentUpdate from_idl(const msg::EnvironmentUpdate& m) {
  check_bound(m.objects().size(), kMaxObjects, "EnvironmentUpdate.objects");
  transport::EnvironmentUpdate out;
  out.header = from_idl(m.header());
  out.reason = m.reason();
  out.related_seq = m.related_seq();
  out.objects = from_idl(m.objects());
  return out;
}

msg::Alert to_idl(const transport::Alert& m) {
  check_bound(m.objects.size(), kMaxObjects, "Alert.objects");
  msg::Alert out;
  out.header(to_idl(m.header));
  out.severity(static_cast<uint8_t>(m.severity));
  out.code(m.code);
  out.message(m.message);
  out.stream_id(m.stream_id);
  out.seq(m.seq);
  out.X_WE(to_idl(m.X_WE));
  out.wrench_E(m.wrench_E);
  out.in_contact(m.contact.in_contact);
  out.contact_p_W(m.contact.p_W);
  out.contact_n_W(m.contact.n_W);
  out.environment(m.environment);
  out.objects(to_idl(m.objects));
  return out;
}

transport::Alert from_idl(const msg::Alert& m) {
  check_bound(m.objects().size(), kMaxObjects, "Alert.objects");
  transport::Alert out;
  out.header = from_idl(m.header());
  out.severity = checked_enum<transport::Alert::Severity>(m.severity(), 2, "Alert.severity");
  out.code = m.code();
  out.message = m.message();
  out.stream_id = m.stream_id();
  out.seq = m.seq();
  out.X_WE = from_idl(m.X_WE());
  out.wrench_E = m.wrench_E();
  out.contact = {m.in_contact(), m.contact_p_W(), m.contact_n_W()};
  out.environment = m.environment();
  out.objects = from_idl(m.objects());
  return out;
}

msg::OperatorControl to_idl(const transport::OperatorControl& m) {
  msg::OperatorControl out;
  out.header(to_idl(m.header));
  out.kind(static_cast<uint8_t>(m.kind));
  out.stream_id(m.stream_id);
  out.seq(m.seq);
  return out;
}

transport::OperatorControl from_idl(const msg::OperatorControl& m) {
  transport::OperatorControl out;
  out.header = from_idl(m.header());
  out.kind = checked_enum<transport::OperatorControl::Kind>(m.kind(), 4, "OperatorControl.kind");
  out.stream_id = m.stream_id();
  out.seq = m.seq();
  return out;
}

msg::LinkStatistics to_idl(const transport::LinkStatistics& m) {
  msg::LinkStatistics out;
  out.header(to_idl(m.header));
  out.profile(m.profile);
  out.direction(m.direction);
  out.offered(m.offered);
  out.delivered(m.delivered);
  out.dropped_loss(m.dropped_loss);
  out.dropped_queue(m.dropped_queue);
  out.dropped_outage(m.dropped_outage);
  out.duplicated(m.duplicated);
  out.bytes_offered(m.bytes_offered);
  out.bytes_delivered(m.bytes_delivered);
  out.mean_latency_s(m.mean_latency_s);
  return out;
}

transport::LinkStatistics from_idl(const msg::LinkStatistics& m) {
  transport::LinkStatistics out;
  out.header = from_idl(m.header());
  out.profile = m.profile();
  out.direction = m.direction();
  out.offered = m.offered();
  out.delivered = m.delivered();
  out.dropped_loss = m.dropped_loss();
  out.dropped_queue = m.dropped_queue();
  out.dropped_outage = m.dropped_outage();
  out.duplicated = m.duplicated();
  out.bytes_offered = m.bytes_offered();
  out.bytes_delivered = m.bytes_delivered();
  out.mean_latency_s = m.mean_latency_s();
  return out;
}

}  // namespace teleprog::dds
