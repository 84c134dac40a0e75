// The compact command codec on arbitrary bytes, as the far side of the link receives them
// (common/transport/command_codec.h: "decoding never throws and never reads past the end";
// link_frame.h: from_link_frame throws std::invalid_argument naming the field). What unpacks must
// pack back to bytes that unpack to the same stream, and its commands must go through the
// workcell's wire decoder (lang::from_wire: "never throws on malformed input").
#include "common/lang/wire.h"
#include "common/transport/command_codec.h"
#include "common/transport/link_frame.h"
#include "tests/fuzz/fuzz_util.h"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace lang = teleprog::lang;
namespace transport = teleprog::transport;
using teleprog::fuzz::require;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  try {
    transport::from_link_frame(transport::PackedCommandStream{{"fuzz", 1, 0.0}, bytes});
  } catch (const std::invalid_argument& e) {
    require(std::string(e.what()).rfind("CommandStreamFrame.body: byte ", 0) == 0,
            std::string("an unpacking error that names no byte: ") + e.what());
  }
  const transport::UnpackedStream unpacked = transport::unpack_stream_body(bytes);
  require(unpacked.stream.has_value() != !unpacked.error.empty(), "a result that is both or neither");
  if (!unpacked.stream) return 0;
  const std::vector<std::uint8_t> canonical = transport::pack_stream_body(*unpacked.stream);
  const transport::UnpackedStream again = transport::unpack_stream_body(canonical);
  require(again.stream.has_value(), "a re-packed stream does not unpack: " + again.error);
  require(transport::pack_stream_body(*again.stream) == canonical, "packing is not lossless");
  lang::from_wire(*unpacked.stream);
  for (const auto& command : unpacked.stream->commands) lang::from_wire(command);
  return 0;
}
