#pragma once
// The text form of what the station uplinks (--commands-out FILE): every stream as a canonical
// `Stream ID seq FIRST { ... }` block of the command language (docs/command_language.md §2, §8),
// one command per line, so the file is a valid program for `teleprog lang check` and `fmt`.

#include "common/lang/ast.h"

#include <cstdint>
#include <ostream>
#include <vector>

namespace teleprog::cmdgen {

/// Writes one stream block: commands numbered first_seq, first_seq + 1, ... A blank line
/// separates blocks: it is written before every stream with stream_id > 1, so the streams of one
/// run (ids from 1) form exactly the canonical program text (lang::print). Flushes the stream.
/// Preconditions: stream_id >= 1, first_seq >= 1, shape-valid commands (as generated).
/// @throws std::invalid_argument for stream_id or first_seq 0.
void write_commands(std::ostream& os, std::uint64_t stream_id, std::uint64_t first_seq,
                    const std::vector<lang::Command>& commands);

}  // namespace teleprog::cmdgen
