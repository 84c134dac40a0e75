#include "common/transport/link_frame.h"

#include "common/transport/command_codec.h"
#include "common/transport/compact_frame.h"

#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace teleprog::transport {

FrameFormat frame_format_for(double bandwidth_bps) {
  return bandwidth_bps > 0 && bandwidth_bps <= kCompactFramingMaxBps ? FrameFormat::kCompact : FrameFormat::kFull;
}

const char* frame_format_name(FrameFormat format) { return format == FrameFormat::kCompact ? "compact" : "full"; }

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

LinkFrame to_link_frame(const Message& message, FrameFormat format) {
  if (format == FrameFormat::kCompact) {
    if (const auto* s = std::get_if<CommandStream>(&message)) pack_for_link(*s);  // the same bounds
    return CompactFrame{pack_compact_frame(message)};
  }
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
        using F = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<F, PackedCommandStream>) {
          UnpackedStream unpacked = unpack_stream_body(f.body);
          if (!unpacked.stream) {
            throw std::invalid_argument("CommandStreamFrame.body: " + unpacked.error);
          }
          unpacked.stream->header = f.header;
          return std::move(*unpacked.stream);
        } else if constexpr (std::is_same_v<F, CompactFrame>) {
          UnpackedFrame unpacked = unpack_compact_frame(f.bytes);
          if (!unpacked.message) throw std::invalid_argument("CompactFrame: " + unpacked.error);
          return std::move(*unpacked.message);
        } else {
          return f;
        }
      },
      frame);
}

std::size_t compact_frame_size(const Message& message) { return pack_compact_frame(message).size(); }

Topic topic_of(const LinkFrame& frame) {
  if (const auto* c = std::get_if<CompactFrame>(&frame)) {
    return c->bytes.empty() ? Topic::kLinkStatistics : static_cast<Topic>(c->bytes[0] & 0x7);
  }
  return static_cast<Topic>(frame.index());
}

}  // namespace teleprog::transport
