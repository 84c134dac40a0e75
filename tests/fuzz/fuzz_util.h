#pragma once
// Shared by the libFuzzer harnesses (tests/fuzz/README.md): the oracle for loaders of bad input.
// An error must be a std::exception whose message starts with the name the input was loaded
// under ("fuzz.yaml: ..."), as the executables print it; anything else (another exception, a
// message without the file, a crash, a hang, an unbounded allocation) is a finding.

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

namespace teleprog::fuzz {

/// Runs `load`; aborts (a libFuzzer finding) when it throws a message not prefixed by `name`.
template <typename F>
void expect_located_errors(const char* name, F&& load) {
  try {
    load();
  } catch (const std::exception& e) {
    if (std::strncmp(e.what(), name, std::strlen(name)) != 0) {
      std::fprintf(stderr, "error message without the file name '%s': %s\n", name, e.what());
      std::abort();
    }
  }
}

/// Aborts with `what` when `ok` is false (an invariant of a round trip).
inline void require(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "invariant broken: %s\n", what.c_str());
    std::abort();
  }
}

}  // namespace teleprog::fuzz
