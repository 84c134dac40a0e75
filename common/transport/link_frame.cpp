#include "common/transport/link_frame.h"

#include "common/transport/command_codec.h"

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace teleprog::transport {

PackedCommandStream pack_for_link(const CommandStream& stream) {
  if (const std::string e = packing_error(stream); !e.empty()) {
    throw std::invalid_argument("CommandStream." + e);
  }
  PackedCommandStream packed{stream.header, pack_stream_body(stream)};
  if (packed.body.size() > kMaxStreamBodyBytes) {
    throw std::invalid_argument("CommandStreamFrame.body: " + std::to_string(packed.body.size()) +
                                " bytes exceed the bound of " +
                                std::to_string(kMaxStreamBodyBytes));
  }
  return packed;
}

LinkFrame to_link_frame(const Message& message) {
  return std::visit(
      [](const auto& m) -> LinkFrame {
        if constexpr (std::is_same_v<std::decay_t<decltype(m)>, CommandStream>) {
          return pack_for_link(m);
        } else {
          return m;
        }
      },
      message);
}

Message from_link_frame(const LinkFrame& frame) {
  return std::visit(
      [](const auto& f) -> Message {
        if constexpr (std::is_same_v<std::decay_t<decltype(f)>, PackedCommandStream>) {
          UnpackedStream unpacked = unpack_stream_body(f.body);
          if (!unpacked.stream) {
            throw std::invalid_argument("CommandStreamFrame.body: " + unpacked.error);
          }
          unpacked.stream->header = f.header;
          return std::move(*unpacked.stream);
        } else {
          return f;
        }
      },
      frame);
}

}  // namespace teleprog::transport
