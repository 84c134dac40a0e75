#pragma once
// The station's browser protocol (docs/ui_protocol.md has every message with its fields, frames
// and units): JSON text messages over one WebSocket. The station sends "hello" (the static model)
// once, a "frame" (state + events) at the display rate, and "control", "scene", "notice", "error",
// "pong" and "done" when due; clients send the operator's input and decisions. This unit only
// converts between text and plain structs (display.h, ClientCommand): no sockets, no session.
//
//   ui::ClientCommand c = ui::parse_client_message(text);   // throws ui::ProtocolError
//   std::string frame = ui::encode_frame(model, display_frame);

#include "operator_station/master/operator_io.h"
#include "operator_station/operator/human_client.h"
#include "operator_station/session/task_dialogue.h"
#include "operator_station/ui/display.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace teleprog::ui {

/// Bumped on any incompatible change of a message (docs/ui_protocol.md).
inline constexpr int kProtocolVersion = 1;
/// Largest client message accepted [bytes]; longer ones are refused with an "error" reply.
inline constexpr std::size_t kMaxClientMessageBytes = 4096;

/// A client message that cannot be taken: `code` is "too_large", "bad_json", "bad_message"
/// (unknown type, missing or wrong field: what() names the field) or "bad_version".
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(std::string code, const std::string& message) : std::runtime_error(message), code_(std::move(code)) {}
  const std::string& code() const { return code_; }

 private:
  std::string code_;
};

enum class CommandKind : std::uint8_t {
  kHello,           ///< {version}: the client's protocol version
  kTakeControl,     ///< ask for the controls (one client holds them at a time)
  kReleaseControl,
  kAxes,            ///< {axes[6], speed, clutch}: what is held now (HeldAxes, in W)
  kMode,            ///< {mode}: select a motion mode
  kGrasp,           ///< {object?}: grasp (the object between the fingers when none is named)
  kRelease,
  kInsert,          ///< {hole, depth_m, clearance_m}
  kFinish,          ///< the task is done
  kResume,          ///< after a remote error
  kAbort,
  kTaskEdit,        ///< {edit, object, movable, pushable | pair}
  kPing,            ///< {id, client_time_ms}: answered by "pong"
};
const char* to_string(CommandKind kind);
/// The commands only the client holding the controls may give (input, actions, decisions, edits).
bool needs_control(CommandKind kind);

struct ClientCommand {
  CommandKind kind = CommandKind::kPing;
  int version = kProtocolVersion;  ///< kHello
  human::HeldAxes axes;            ///< kAxes
  filter::Mode mode = filter::Mode::free_general;  ///< kMode
  std::string object;              ///< kGrasp ("" the one between the fingers)
  master::InsertRequest insert;    ///< kInsert
  session::TaskEdit edit;          ///< kTaskEdit
  double ping_id = 0;              ///< kPing
  double client_time_ms = 0;       ///< kPing
};

/// Parses one client message. @throws ProtocolError (its what() names the field at fault).
ClientCommand parse_client_message(std::string_view text);
/// The message a client sends for `command` (test clients, benchmarks; the browser's own code
/// writes the same JSON).
std::string encode_client_message(const ClientCommand& command);

/// "hello": the protocol version, the client's id and role, the static model.
std::string encode_hello(const DisplayModel& model, std::uint64_t client, std::uint64_t controller);
/// "frame": the session's state and the events since the last frame.
std::string encode_frame(const DisplayModel& model, const DisplayFrame& frame);
/// "scene": the model's task information (flags and collision lists) after a dialogue edit.
std::string encode_scene(const world::Scene& scene);
/// "control": who holds the controls (0: nobody) and whether it is this client.
std::string encode_control(std::uint64_t controller, std::uint64_t client);
/// "error" (code, message) and "notice" (code, message) to one client.
std::string encode_reply(bool error, const std::string& code, const std::string& message);
/// "done": the session is done (finished and confirmed, or failed), with the run's summary.
std::string encode_done(bool success, const std::string& summary);
/// "pong": the ping's id and client time, the station's mission time.
std::string encode_pong(double ping_id, double client_time_ms, double t_s);

}  // namespace teleprog::ui
