#pragma once
// The port between the station loop and whatever shows the session to people (the browser
// server, server.h; a fake in tests). The loop hands over the session after each tick and takes
// the clients' commands; the port's implementation owns the threads, sockets and JSON. Every
// call is cheap for the loop (a copy under a lock) and never throws.

#include "operator_station/ui/display.h"
#include "operator_station/ui/protocol.h"

#include <cstdint>
#include <string>
#include <vector>

namespace teleprog::ui {

/// A client's command as the server took it (parsed; control commands only from the client
/// holding the controls).
struct Inbound {
  std::uint64_t client = 0;
  ClientCommand command;
};

class UiPort {
 public:
  virtual ~UiPort() = default;
  /// The clients' commands since the last call, in arrival order.
  virtual std::vector<Inbound> take() = 0;
  /// The session after a tick at mission time t_s: its state replaces the last one handed over,
  /// its events are added to those not yet shown.
  virtual void publish(const session::SessionOutput& out, double t_s) = 0;
  /// The model's task information changed (task dialogue): sent to every client.
  virtual void publish_scene(const world::Scene& scene) = 0;
  /// A reply to one client: an error (its command was refused) or a notice.
  virtual void reply(std::uint64_t client, bool error, const std::string& code, const std::string& message) = 0;
  /// The session is done: shown to every client with the run's summary.
  virtual void finish(bool success, const std::string& summary) = 0;
};

}  // namespace teleprog::ui
