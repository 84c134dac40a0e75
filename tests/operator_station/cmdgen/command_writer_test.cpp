#include "operator_station/cmdgen/command_writer.h"

#include "common/lang/parser.h"
#include "common/lang/printer.h"
#include "tests/operator_station/cmdgen/cmdgen_test_util.h"
#include "tests/operator_station/cmdgen/scripted_history.h"

#include <gtest/gtest.h>

#include <sstream>

namespace teleprog::cmdgen {
namespace {

TEST(CommandsOut, StreamBlocksOfARunFormTheCanonicalProgramText) {
  const auto task = testing::slide_and_pivot_history();
  CommandGenerator gen;
  const auto streams = testing::run(gen, task.samples);
  ASSERT_GE(streams.size(), 2u);
  // As the station writes them: ids from 1, seqs contiguous (the supervisor's numbering).
  std::ostringstream os;
  std::uint64_t seq = 1;
  for (std::size_t i = 0; i < streams.size(); ++i) {
    write_commands(os, i + 1, seq, streams[i].commands);
    seq += streams[i].commands.size();
  }
  const lang::Program expected = to_program(streams);
  EXPECT_EQ(os.str(), lang::print(expected));
  // One command per line, streams marked, and it reads back to the same program.
  const auto parsed = lang::parse(os.str(), "commands.tp");
  ASSERT_TRUE(parsed.ok()) << lang::format(parsed.diagnostics.front());
  EXPECT_TRUE(lang::equivalent(parsed.program, expected));
  EXPECT_EQ(os.str().rfind("Stream 1 seq 1 {\n", 0), 0u) << os.str();
  EXPECT_TRUE(lang::validate(parsed.program).empty());
}

TEST(CommandsOut, BlockNumbersCommandsFromFirstSeq) {
  std::ostringstream os;
  const auto c = lang::parse_command("Slide (<0, 0.05, 0>)").command;
  write_commands(os, 3, 17, {c, c});
  EXPECT_EQ(os.str(), "\nStream 3 seq 17 {\n  Slide (<0, 0.05, 0>)\n  Slide (<0, 0.05, 0>)\n}\n");
  EXPECT_THROW(write_commands(os, 0, 1, {c}), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::cmdgen
