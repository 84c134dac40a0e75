// The plan loader (operator_station/operator/plan.h) on arbitrary YAML: the `plan:` of a
// scenario, or the whole document when it has none. Errors name the file.
#include "common/config/config.h"
#include "operator_station/operator/plan.h"
#include "tests/fuzz/fuzz_util.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  teleprog::fuzz::expect_located_errors("fuzz.yaml", [&] {
    const auto doc = teleprog::config::load_string(text, "fuzz.yaml");
    const auto root = doc.root();
    const auto plan = teleprog::scripted::load_plan(root.is_map() && root.has("plan") ? root["plan"] : root);
    for (int i = 0; i < static_cast<int>(plan.steps.size()); ++i) teleprog::scripted::restart_fallback(plan, i);
  });
  return 0;
}
