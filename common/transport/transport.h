#pragma once
// Ports the components publish and subscribe through (ports and adapters). Implementations:
// the Fast DDS adapter (idl/dds) and the in-memory link (link_emulator/link).

#include "common/transport/messages.h"

#include <vector>

namespace teleprog::transport {

/// One site's connection to the other site. publish() never blocks; take() never blocks and
/// returns every message delivered since the last call, in delivery order.
class Endpoint {
 public:
  virtual ~Endpoint() = default;
  /// Sends a message. Returns false when the transport refused it locally (e.g. not connected);
  /// loss on the link is not reported here.
  virtual bool publish(const Message& message) = 0;
  virtual std::vector<Message> take() = 0;
};

}  // namespace teleprog::transport
