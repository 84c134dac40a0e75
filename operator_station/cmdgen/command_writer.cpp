#include "operator_station/cmdgen/command_writer.h"

#include "common/lang/printer.h"

#include <stdexcept>
#include <string>

namespace teleprog::cmdgen {

void write_commands(std::ostream& os, std::uint64_t stream_id, std::uint64_t first_seq,
                    const std::vector<lang::Command>& commands) {
  if (stream_id == 0 || first_seq == 0) {
    throw std::invalid_argument("write_commands: stream_id and first_seq start at 1, got stream " +
                                std::to_string(stream_id) + " seq " + std::to_string(first_seq));
  }
  lang::Program program;
  lang::Stream stream;
  stream.id = stream_id;
  stream.first_seq = first_seq;
  stream.commands = commands;
  for (std::size_t i = 0; i < stream.commands.size(); ++i) {
    stream.commands[i].seq = first_seq + i;
    stream.commands[i].comments_before.clear();
    stream.commands[i].has_trailing_comment = false;
    stream.commands[i].trailing_comment.clear();
  }
  program.streams.push_back(std::move(stream));
  if (stream_id > 1) os << '\n';
  os << lang::print(program);
  os.flush();
}

}  // namespace teleprog::cmdgen
