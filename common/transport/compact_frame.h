#pragma once
// The compact frame a link gateway sends across a slow link (link_frame.h, FrameFormat::kCompact):
// on an 80-5400 bit/s acoustic modem (seed §2.4, §8) every byte is 0.1-0.002 s of transmitter
// time, so the frame drops what the link itself implies and spends bytes only on what varies.
//   frame  := tag, varint header.seq, zigzag varint sent_ms, body
//   tag    := bits 0-2 the topic (messages.h Topic), bits 3-7 flags of the body
//   sent_ms = round(header.sent_s * 1000): the send time to the millisecond
// There is no source string: the link has one site at each end, so the far side names the source
// from the topic's direction ("station" for the uplink, "workcell" for the downlink). Bodies
// (numbers in byte_codec.h's forms; poses and wrenches raw doubles, bit for bit):
//   CommandStream     command_codec.h's body
//   CommandStatus     varint stream_id, seq, index; byte state; varint ack_seq;
//                     [string termination, string reason]  (flag 0: either is non-empty)
//                     [pose] (flag 1: not the identity) [wrench] (flag 2: not zero)
//                     [raw echo_sent_s] (flag 3: not 0)
//   WorkcellState     6 raw q; [wrench] (flag 2); pose; byte controller; varint last_done_seq,
//                     executing_seq, queued_commands; number gripper_width_m (flag 0: closed)
//   EnvironmentUpdate string reason; varint related_seq; varint count; (string name, pose,
//                     byte sensed)*
//   Alert             byte severity; string code; string message; varint stream_id, seq;
//                     [pose] (flag 1) [wrench] (flag 2)
//   OperatorControl   byte kind; varint stream_id, seq
//   pose := 7 raw (p_m, q_wxyz); wrench := 6 raw
// Strings use a dictionary of the terminations, reasons and codes the sites send. Link
// statistics never cross the link and have no compact frame.
//
//   const std::vector<std::uint8_t> bytes = transport::pack_compact_frame(message);
//   const transport::UnpackedFrame back = transport::unpack_compact_frame(bytes);
//   // back.message: the message, sent_s to the millisecond, source named from the topic

#include "common/transport/messages.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::transport {

/// The compact frame of `message`. @throws std::invalid_argument for a LinkStatistics (local
/// only) and, naming the field, for a command stream beyond the codec's bounds (packing_error).
std::vector<std::uint8_t> pack_compact_frame(const Message& message);

struct UnpackedFrame {
  std::optional<Message> message;
  std::string error;  ///< "" when message is set, else e.g. "byte 12: truncated number"
};

/// Inverse of pack_compact_frame (sent_s to the millisecond, source from the topic's direction).
/// Rejects truncated input, trailing bytes, unknown topics and enumerators, counts beyond the IDL
/// bounds. Never throws.
UnpackedFrame unpack_compact_frame(const std::vector<std::uint8_t>& bytes);

/// The source a compact frame's far side names: "station" for uplink topics, else "workcell".
const char* compact_source(Topic topic);

}  // namespace teleprog::transport
