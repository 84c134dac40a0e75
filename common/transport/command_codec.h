#pragma once
// The compact, lossless byte encoding of a command stream's body (everything of a CommandStream
// but its Header): what a command stream costs on the modelled space link, carried there as
// idl/teleprog.idl's CommandStreamFrame.body (link_frame.h) and counted by estimate_wire_size.
// Symbolic commands are short (seed §8: the point is to send little), so the encoding spends
// bytes only on what varies:
//   body    := varint stream_id, varint first_seq, flags, varint count, command*
//   flags   := bit0 closes_stream, bit1 retransmission, bit2 explicit seqs (else first_seq + i)
//   command := [varint seq if explicit], string op, counts, varint group*, arg*
//   counts  := low nibble: arg count, high nibble: group count (15 in either: a varint follows)
//   arg     := head, (number [string symbol if head.bit6])*, [string text, string frame if bit7]
//   head    := bits 0-2 kind, bits 3-5 scalar count (7: a varint follows)
//   number  := varint (zigzag(m) << 4 | e) for the value m / 10^e (e <= 14, exact to the bit),
//              or varint 15 followed by the 8 little-endian bytes of the IEEE double
//   string  := varint v: 0 "", 1..D a dictionary word (op names, symbolic forces, KB, WST,
//              feature types, ...), then 126 codes for P/F selection lists of 1..6 entries,
//              then a literal: the byte length (v - first literal code) and the bytes.
// Decoding never throws and never reads past the end; every error names the byte offset.

#include "common/transport/messages.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::transport {

/// The body of `stream` (header excluded) in the compact encoding. Lossless for any input,
/// including non-finite numbers and strings outside the dictionary.
std::vector<std::uint8_t> pack_stream_body(const CommandStream& stream);

/// "" when unpack_stream_body(pack_stream_body(stream)) gives the stream back, else the first
/// bound of the decoder the stream exceeds, naming the field and the count, e.g.
/// "commands[3].args: 13 elements exceed the bound of 12".
std::string packing_error(const CommandStream& stream);

/// The result of unpacking: the stream (header left default) or why the bytes are not a body.
struct UnpackedStream {
  std::optional<CommandStream> stream;
  std::string error;  ///< "" when stream is set, else e.g. "byte 17: truncated number"
};

/// Inverse of pack_stream_body. Rejects truncated input, trailing bytes, over-long varints,
/// unknown dictionary codes, unknown argument kinds and counts beyond the IDL bounds.
UnpackedStream unpack_stream_body(const std::vector<std::uint8_t>& bytes);

/// The words the encoding sends as one byte (exposed so the language can check its own
/// vocabulary is covered).
const std::vector<std::string>& codec_dictionary();

}  // namespace teleprog::transport
