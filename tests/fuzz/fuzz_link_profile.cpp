// The link-profile loader (common/link_profile) on arbitrary YAML: errors name the file.
#include "common/config/config.h"
#include "common/link_profile/link_profile.h"
#include "tests/fuzz/fuzz_util.h"

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  teleprog::fuzz::expect_located_errors("fuzz.yaml", [&] {
    const auto doc = teleprog::config::load_string(text, "fuzz.yaml");
    teleprog::link::parse_profile(doc.root());
  });
  return 0;
}
