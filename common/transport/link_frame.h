#pragma once
// What a space-link gateway sends across the modelled link for one message. On the two DDS
// domains a command stream is typed down to every argument (idl/teleprog.idl); across the link,
// where every byte costs time (seed §8: 80-5400 bit/s), it travels as its header and the compact
// body of command_codec.h. Every other message travels as it is. The link emulator and the
// in-memory link encode a frame when a message enters the link and decode it on the far side,
// so every run exercises the codec on what it actually carries.
//
//   const transport::LinkFrame frame = transport::to_link_frame(message);  // the near side
//   ... frame crosses the modelled link ...
//   const transport::Message delivered = transport::from_link_frame(frame);  // the far side
//
// The bytes charged for a frame are a size function's business: dds::link_frame_size (exact CDR
// of idl/teleprog.idl's CommandStreamFrame) or transport::estimate_wire_size.

#include "common/transport/messages.h"

#include <cstdint>
#include <variant>
#include <vector>

namespace teleprog::transport {

/// A command stream as it crosses the link: its header and pack_stream_body (the IDL's
/// CommandStreamFrame).
struct PackedCommandStream {
  Header header;
  std::vector<std::uint8_t> body;
};

/// One message on the modelled link; alternatives in the order of Message (same topics).
using LinkFrame = std::variant<PackedCommandStream, CommandStatus, WorkcellState,
                               EnvironmentUpdate, Alert, OperatorControl, LinkStatistics>;

/// Packs a command stream for the link.
/// @throws std::invalid_argument naming the field and the offending count when the stream
///   exceeds a bound of the codec (commands, arguments, groups, scalars) or its body exceeds
///   kMaxStreamBodyBytes, so that what is sent always decodes on the far side.
PackedCommandStream pack_for_link(const CommandStream& stream);

/// The frame of a message (see pack_for_link for what is thrown).
LinkFrame to_link_frame(const Message& message);

/// The message a frame carries.
/// @throws std::invalid_argument "CommandStreamFrame.body: byte 17: truncated number" when a
///   body does not decode (never for a frame made by to_link_frame).
Message from_link_frame(const LinkFrame& frame);

inline Topic topic_of(const LinkFrame& frame) { return static_cast<Topic>(frame.index()); }

}  // namespace teleprog::transport
