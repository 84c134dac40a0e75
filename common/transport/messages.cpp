#include "common/transport/messages.h"

#include "common/transport/command_codec.h"

#include <type_traits>

namespace teleprog::transport {
namespace {

// CDR: strings are a 4-byte length + characters + NUL; sequences a 4-byte length; primitives
// aligned to their size. The estimate adds the worst-case alignment padding per field.
std::size_t string_size(const std::string& s) { return 4 + s.size() + 1 + 3; }
std::size_t header_size(const Header& h) { return string_size(h.source) + 8 + 8 + 4; }
constexpr std::size_t kPoseSize = 7 * 8;

}  // namespace

Topic topic_of(const Message& message) { return static_cast<Topic>(message.index()); }

const char* topic_name(Topic topic) {
  switch (topic) {
    case Topic::kCommandStream: return "teleprog/CommandStream";
    case Topic::kCommandStatus: return "teleprog/CommandStatus";
    case Topic::kWorkcellState: return "teleprog/WorkcellState";
    case Topic::kEnvironmentUpdate: return "teleprog/EnvironmentUpdate";
    case Topic::kAlert: return "teleprog/Alert";
    case Topic::kOperatorControl: return "teleprog/OperatorControl";
    case Topic::kLinkStatistics: return "teleprog/LinkStatistics";
  }
  return "teleprog/unknown";
}

Direction direction_of(Topic topic) {
  switch (topic) {
    case Topic::kCommandStream:
    case Topic::kOperatorControl: return Direction::kUplink;
    case Topic::kCommandStatus:
    case Topic::kWorkcellState:
    case Topic::kEnvironmentUpdate:
    case Topic::kAlert: return Direction::kDownlink;
    case Topic::kLinkStatistics: return Direction::kLocal;
  }
  return Direction::kLocal;
}

const char* direction_name(Direction direction) {
  switch (direction) {
    case Direction::kUplink: return "uplink";
    case Direction::kDownlink: return "downlink";
    case Direction::kLocal: return "local";
  }
  return "local";
}

const Header& header_of(const Message& message) {
  return std::visit([](const auto& m) -> const Header& { return m.header; }, message);
}

Header& header_of(Message& message) {
  return std::visit([](auto& m) -> Header& { return m.header; }, message);
}

std::size_t estimate_wire_size(const Message& message) {
  const std::size_t encapsulation = 4;
  return encapsulation + std::visit(
      [](const auto& m) -> std::size_t {
        using T = std::decay_t<decltype(m)>;
        std::size_t size = header_size(m.header);
        if constexpr (std::is_same_v<T, CommandStream>) {
          size += 4 + pack_stream_body(m).size();  // the frame's sequence<octet>: length + bytes
        } else if constexpr (std::is_same_v<T, CommandStatus>) {
          size += 8 + 8 + 4 + 4 + 8 + string_size(m.termination) + string_size(m.reason) +
                  kPoseSize + 6 * 8 + 8;
        } else if constexpr (std::is_same_v<T, WorkcellState>) {
          size += 6 * 8 + 6 * 8 + kPoseSize + 4 + 8 + 8 + 4 + 4 + 8;
        } else if constexpr (std::is_same_v<T, EnvironmentUpdate>) {
          size += string_size(m.reason) + 8 + 4;
          for (const auto& object : m.objects) size += string_size(object.name) + kPoseSize + 8;
        } else if constexpr (std::is_same_v<T, Alert>) {
          size += 4 + string_size(m.code) + string_size(m.message) + 8 + 8 + kPoseSize + 6 * 8;
          size += 4 + 2 * 3 * 8 + 4 + 4;  // the sensed contact, the environment flag, the list
          for (const auto& object : m.objects) size += string_size(object.name) + kPoseSize + 8;
        } else if constexpr (std::is_same_v<T, OperatorControl>) {
          size += 4 + 8 + 8 + 4;
        } else if constexpr (std::is_same_v<T, LinkStatistics>) {
          size += string_size(m.profile) + string_size(m.direction) + 9 * 8;
        }
        return size;
      },
      message);
}

const char* state_name(CommandStatus::State state) {
  switch (state) {
    case CommandStatus::State::kAccepted: return "accepted";
    case CommandStatus::State::kRejected: return "rejected";
    case CommandStatus::State::kStarted: return "started";
    case CommandStatus::State::kDone: return "done";
    case CommandStatus::State::kFailed: return "failed";
    case CommandStatus::State::kDiscarded: return "discarded";
  }
  return "unknown";
}

}  // namespace teleprog::transport
