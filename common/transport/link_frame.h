#pragma once
// What a space-link gateway sends across the modelled link for one message. On the two DDS
// domains a command stream is typed down to every argument (idl/teleprog.idl); across the link,
// where every byte costs time (seed §8: 80-5400 bit/s), it travels as its header and the compact
// body of command_codec.h. Every other message travels as it is (FrameFormat::kFull). On a slow
// link (frame_format_for: at most kCompactFramingMaxBps) every message travels as a compact
// frame (compact_frame.h: no source string, varint sequence numbers, the send time to the
// millisecond). The link emulator and the in-memory link encode a frame when a message enters
// the link and decode it on the far side, so every run exercises the codecs on what it carries.
//
//   const transport::FrameFormat format = transport::frame_format_for(spec.bandwidth_bps);
//   const transport::LinkFrame frame = transport::to_link_frame(message, format);  // near side
//   ... frame crosses the modelled link ...
//   const transport::Message delivered = transport::from_link_frame(frame);  // the far side
//
// The bytes charged for a full frame are a size function's business: dds::link_frame_size (exact
// CDR of idl/teleprog.idl's CommandStreamFrame) or transport::estimate_wire_size; a compact
// frame is charged its bytes (compact_frame_size).

#include "common/transport/messages.h"

#include <cstdint>
#include <variant>
#include <vector>

namespace teleprog::transport {

/// How a gateway frames one direction: every message as it is (a command stream packed), or
/// every message as a compact frame.
enum class FrameFormat : std::uint8_t { kFull = 0, kCompact = 1 };

/// Links of at most this rate are slow: their gateways send compact frames [bit/s].
inline constexpr double kCompactFramingMaxBps = 64000;

/// kCompact for 0 < bandwidth_bps <= kCompactFramingMaxBps, else kFull (0: unlimited).
FrameFormat frame_format_for(double bandwidth_bps);
const char* frame_format_name(FrameFormat format);

/// A command stream as it crosses the link: its header and pack_stream_body (the IDL's
/// CommandStreamFrame).
struct PackedCommandStream {
  Header header;
  std::vector<std::uint8_t> body;
};

/// Any message as a compact frame (compact_frame.h).
struct CompactFrame {
  std::vector<std::uint8_t> bytes;
};

/// One message on the modelled link; the first alternatives in the order of Message (same
/// topics, FrameFormat::kFull), then the compact frame of any of them.
using LinkFrame = std::variant<PackedCommandStream, CommandStatus, WorkcellState, EnvironmentUpdate,
                               Alert, OperatorControl, LinkStatistics, CompactFrame>;

/// Packs a command stream for the link.
/// @throws std::invalid_argument naming the field and the offending count when the stream
///   exceeds a bound of the codec (commands, arguments, groups, scalars) or its body exceeds
///   kMaxStreamBodyBytes, so that what is sent always decodes on the far side.
PackedCommandStream pack_for_link(const CommandStream& stream);

/// The frame of a message in `format` (see pack_for_link for what is thrown; a LinkStatistics
/// has no compact frame: std::invalid_argument).
LinkFrame to_link_frame(const Message& message, FrameFormat format = FrameFormat::kFull);

/// The message a frame carries.
/// @throws std::invalid_argument "CommandStreamFrame.body: byte 17: truncated number" when a
///   body does not decode (never for a frame made by to_link_frame).
Message from_link_frame(const LinkFrame& frame);

/// The bytes the compact frame of `message` occupies (pack_compact_frame's size).
std::size_t compact_frame_size(const Message& message);

Topic topic_of(const LinkFrame& frame);

}  // namespace teleprog::transport
