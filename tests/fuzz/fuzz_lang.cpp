// The command-language parser on arbitrary text (common/lang/parser.h: "never throws on bad
// input"). What parses must validate without crashing, print, and parse back to the same text
// (the printer's canonical form is a fixed point), and every stream must survive the wire form and
// the link's packed encoding unchanged (wire.h, command_codec.h: lossless).
#include "common/lang/parser.h"
#include "common/lang/printer.h"
#include "common/lang/program_file.h"
#include "common/lang/validator.h"
#include "common/lang/wire.h"
#include "common/transport/command_codec.h"
#include "tests/fuzz/fuzz_util.h"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace lang = teleprog::lang;
namespace transport = teleprog::transport;
using teleprog::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lang::check_program_text(text, "fuzz.tp");
  const lang::ParseResult parsed = lang::parse(text, "fuzz.tp");
  for (const auto& d : parsed.diagnostics) require(d.pos.line >= 1 && d.pos.col >= 1, "diagnostic without a position");
  if (!parsed.ok()) return 0;
  lang::validate(parsed.program);
  const std::string printed = lang::print(parsed.program);
  const lang::ParseResult again = lang::parse(printed, "printed.tp");
  require(again.ok(), "the printed program does not parse:\n" + printed);
  require(lang::print(again.program) == printed, "printing is not a fixed point:\n" + printed);
  for (const auto& stream : parsed.program.streams) {
    if (stream.commands.size() > lang::kWireMaxCommands) continue;  // to_wire's documented limit
    const transport::CommandStream wire = lang::to_wire(stream);
    const auto back = lang::from_wire(wire);
    require(back.ok(), "a parsed stream does not come back from the wire: " + back.error);
    if (!transport::packing_error(wire).empty()) continue;
    const auto unpacked = transport::unpack_stream_body(transport::pack_stream_body(wire));
    require(unpacked.stream.has_value(), "a packed stream does not unpack: " + unpacked.error);
    require(transport::pack_stream_body(*unpacked.stream) == transport::pack_stream_body(wire),
            "the packed encoding is not lossless");
  }
  return 0;
}
