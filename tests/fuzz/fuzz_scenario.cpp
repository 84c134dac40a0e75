// The scenario loader (common/scenario: robot, scene, truth, workcell) on arbitrary YAML, with
// relative paths resolved against the shipped scenarios' folder so a seed loads whole: errors
// name the file.
#include "common/config/config.h"
#include "common/scenario/scenario.h"
#include "tests/fuzz/fuzz_util.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  teleprog::fuzz::expect_located_errors("fuzz.yaml", [&] {
    const auto doc = teleprog::config::load_string(text, "fuzz.yaml");
    const auto scenario = teleprog::scenario::scenario_from_node(doc.root(), TELEPROG_SOURCE_DIR "/scenarios");
    scenario.true_objects();
  });
  return 0;
}
