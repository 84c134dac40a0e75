// Bad input: a seeded mutator (byte flips, insertions, deletions, splices of seed forms, line
// duplication) run over valid programs. The parser must never crash or hang, every rejection
// carries a position inside the text, and whatever is accepted round-trips through the printer
// and validates without crashing.
#include "common/lang/parser.h"
#include "common/lang/printer.h"
#include "common/lang/validator.h"
#include "common/lang/wire.h"
#include "tests/common/lang/lang_test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

namespace teleprog::lang {
namespace {

const std::vector<std::string>& fragments() {
  static const std::vector<std::string> f = {
      "AssignMode (P, P, F, F, P, P)", "Force (<0, 0, -F_slide>, 0)", "Slide (<0, 0.05, 0>)",
      "GuardForce (0, <0.04*F_stick, 0, 0>)", "Pivot (edge, face; 0.04; <-0.3, 0, 0>)",
      "CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)", "Stream 3 seq 17 {", "}", "#", "<",
      ">", "(", ")", ";", ",", ":", "*", "-", "1e308", "1e999", "θ", "\xff", "\n", "Stream",
      "seq", "-F_push", "0.5*", "KB", "WST", "Release ()", "Insert (a, b; <0, 0, -1>; 0.03, 0.0001; F_push)",
  };
  return f;
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  const auto n_mutations = 1 + rng() % 4;
  for (std::uint64_t m = 0; m < n_mutations; ++m) {
    const std::size_t pos = s.empty() ? 0 : rng() % (s.size() + 1);
    switch (rng() % 6) {
      case 0:  // flip one byte
        if (!s.empty()) s[std::min(pos, s.size() - 1)] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1:  // insert a random byte
        s.insert(pos, 1, static_cast<char>(rng() % 256));
        break;
      case 2: {  // delete a range
        if (s.empty()) break;
        const std::size_t start = std::min(pos, s.size() - 1);
        s.erase(start, 1 + rng() % std::min<std::size_t>(16, s.size() - start));
        break;
      }
      case 3:  // splice a seed form or token
        s.insert(pos, fragments()[rng() % fragments().size()]);
        break;
      case 4: {  // duplicate a line
        const auto a = s.rfind('\n', pos == 0 ? 0 : pos - 1);
        const auto b = s.find('\n', pos);
        const std::size_t start = a == std::string::npos ? 0 : a + 1;
        const std::size_t end = b == std::string::npos ? s.size() : b;
        if (start <= end) s.insert(end, "\n" + s.substr(start, end - start));
        break;
      }
      default:  // truncate
        s.resize(pos);
        break;
    }
  }
  return s;
}

TEST(Fuzz, MutatedProgramsNeverCrashAndEveryRejectionHasAPosition) {
  std::vector<std::string> corpus = {
      testing::read_source_file("docs/examples/slide_and_pivot.tp"),
      testing::read_source_file("docs/examples/approach_and_insert.tp"),
  };
  for (const auto& c : corpus) ASSERT_FALSE(c.empty());
  std::mt19937_64 rng(1990);  // the seed's year
  for (int i = 0; i < 8; ++i) corpus.push_back(print(testing::random_program(rng)));

  const auto start = std::chrono::steady_clock::now();
  constexpr int kIterations = 20000;
  int accepted = 0;
  for (int i = 0; i < kIterations; ++i) {
    const std::string text = mutate(corpus[rng() % corpus.size()], rng);
    const int lines = 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
    const auto r = parse(text, "fuzz.tp");
    ASSERT_LE(r.diagnostics.size(), kMaxDiagnostics);
    for (const auto& d : r.diagnostics) {
      ASSERT_GE(d.pos.line, 1) << text;
      ASSERT_GE(d.pos.col, 1) << text;
      ASSERT_LE(d.pos.line, lines) << text;
      ASSERT_FALSE(d.message.empty());
      ASSERT_EQ(d.file, "fuzz.tp");
    }
    if (!r.ok()) continue;
    ++accepted;
    // Accepted programs: validation reports positions too; print/parse and wire are lossless.
    for (const auto& d : validate(r.program)) {
      ASSERT_GE(d.pos.line, 1) << text;
      ASSERT_GE(d.pos.col, 1) << text;
    }
    const auto printed = print(r.program);
    const auto again = parse(printed);
    ASSERT_TRUE(again.ok()) << printed;
    ASSERT_TRUE(equivalent(r.program, again.program)) << printed;
    for (const auto& s : r.program.streams) {
      if (s.commands.size() > kWireMaxCommands) continue;
      const auto back = from_wire(to_wire(s));
      ASSERT_TRUE(back.ok()) << back.error;
      ASSERT_TRUE(equivalent(s, *back.value));
    }
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Both outcomes must occur, or the mutator is not exercising the parser.
  EXPECT_GT(accepted, 100);
  EXPECT_LT(accepted, kIterations - 1000);
  // Bounded time (no hang): 20000 parses of ~2 kB take well under a second here; 30 s leaves
  // room for a slow, shared CI machine.
  EXPECT_LT(elapsed_s, 30.0);
}

TEST(Fuzz, RandomBytesNeverCrashAndEveryRejectionHasAPosition) {
  std::mt19937_64 rng(31337);
  for (int i = 0; i < 5000; ++i) {
    std::string text(rng() % 200, '\0');
    for (auto& ch : text) ch = static_cast<char>(rng() % 256);
    const auto r = parse(text);
    for (const auto& d : r.diagnostics) {
      ASSERT_GE(d.pos.line, 1);
      ASSERT_GE(d.pos.col, 1);
    }
  }
}

TEST(Fuzz, DeeplyRepeatedOpenersTerminate) {
  // No recursion in the grammar: long runs of openers are handled in bounded time and stack.
  const std::string text = "Slide (" + std::string(200000, '<') + "\n" + std::string(200000, '(');
  const auto r = parse(text);
  EXPECT_FALSE(r.ok());
  EXPECT_GE(r.diagnostics.front().pos.line, 1);
}

}  // namespace
}  // namespace teleprog::lang
