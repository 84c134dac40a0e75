// Canonical printing: the seed's forms print as written, numbers read back bit for bit, and
// text -> AST -> text -> AST is lossless (also for seeded random programs).
#include "common/lang/printer.h"

#include "common/lang/parser.h"
#include "tests/common/lang/lang_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace teleprog::lang {
namespace {

std::string canonical(const std::string& text) {
  const auto r = parse_command(text);
  EXPECT_TRUE(r.ok()) << text;
  return print(r.command);
}

TEST(Printer, PrintsEverySeedFormExactlyAsTheSeedWritesIt) {
  for (const char* form : {
           "AssignMode (P, P, F, F, P, P)",
           "Force (<0, 0, -F_slide>, 0)",
           "Slide (<0, 0.05, 0>)",
           "GuardForce (0, <0.04*F_stick, 0, 0>)",
           "Pivot (edge, face; 0.04; <-0.3, 0, 0>)",
           "CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)",
           "AssignMode (P, P, F, P, P, P)",
           "Force (<0, 0, -F_stick>, 0)",
           "LabelVector (v1, <1, 0, 0>)",
           "LabelNormal (n1)",
           "LabelContactPt (cp1)",
           "TrackContactPt (cp2)",
           "AssignFrame (tf1)",
           "Velocity (<0.01, 0, 0>, 0)",
           "Time (0)",
           "GuardPosition (<0, 0, 0.004>, 0)",
           "GuardAcceleration (<0, 0, 2>, 0)",
           "Move (<0.1, 0, 0.2>, <0, 0, 0.5>)",
           "Grasp (peg.side1, peg.side2)",
           "Release ()",
           "Contact (edge, face)",
           "FreeSpace ()",
           "Tolerance (0.002, 0.02; 0.005, 0.05)",
           "Insert (peg.tip, block.hole1; <0, 0, -1>; 0.03, 0.0001; F_push)",
       }) {
    EXPECT_EQ(canonical(form), form);
  }
}

TEST(Printer, NormalisesSpacingAndNumberSpelling) {
  EXPECT_EQ(canonical("Slide(< 0 ,5e-2,0.0>)"), "Slide (<0, 0.05, 0>)");
  EXPECT_EQ(canonical("GuardForce (0, <4E-2 * F_stick, 0, 0>)"), "GuardForce (0, <0.04*F_stick, 0, 0>)");
  EXPECT_EQ(canonical("CreateFrame (tf1 : KB;cp1:KB;x1:KB;y1:KB,z1:KB)"),
            "CreateFrame (tf1:KB; cp1:KB; x1:KB; y1:KB, z1:KB)");
}

TEST(Printer, PrintsSymbolicScalarsWithTheirCoefficient) {
  EXPECT_EQ(format_scalar({1.0, "F_push"}), "F_push");
  EXPECT_EQ(format_scalar({-1.0, "F_push"}), "-F_push");
  EXPECT_EQ(format_scalar({-0.5, "F_stick"}), "-0.5*F_stick");
  EXPECT_EQ(format_scalar({0.0, "F_stick"}), "0*F_stick");
  EXPECT_EQ(format_scalar({0.25, ""}), "0.25");
}

TEST(Printer, PrintsNumbersThatReadBackBitForBit) {
  std::mt19937_64 rng(20261214);
  for (int i = 0; i < 20000; ++i) {
    const double x = testing::random_number_within(rng, limit_of(Quantity::kTime).max_abs);
    const std::string text = "Time (" + format_number(x) + ")";
    const auto r = parse_command(text);
    ASSERT_TRUE(r.ok()) << text << ": " << (r.diagnostics.empty() ? "" : r.diagnostics[0].message);
    const double y = r.command.args[0].scalars[0].coef;
    ASSERT_EQ(std::memcmp(&x, &y, sizeof x), 0) << text;
  }
}

TEST(Printer, KeepsTheSignOfNegativeZero) {
  const auto c = parse_command("Slide (<-0, 0, 0>)").command;
  EXPECT_TRUE(std::signbit(c.args[0].scalars[0].coef));
  EXPECT_EQ(print(c), "Slide (<-0, 0, 0>)");
}

TEST(Printer, PrintsProgramsWithStreamsCommentsAndIndentation) {
  const std::string text =
      "# header\n"
      "Stream 3 seq 17 {\n"
      "  # lead\n"
      "  Release ()  # trailing\n"
      "  # end of stream\n"
      "}\n"
      "\n"
      "Stream 4 seq 18 {\n"
      "}\n"
      "# tail\n";
  const auto r = parse(text);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(print(r.program), text);
}

TEST(Printer, FormatsTheExampleProgramsIdempotently) {
  for (const char* file : {"docs/examples/slide_and_pivot.tp", "docs/examples/approach_and_insert.tp"}) {
    const auto text = testing::read_source_file(file);
    const auto first = parse(text, file);
    ASSERT_TRUE(first.ok()) << file;
    const auto printed = print(first.program);
    const auto second = parse(printed, file);
    ASSERT_TRUE(second.ok()) << printed;
    EXPECT_TRUE(equivalent(first.program, second.program)) << file;
    EXPECT_EQ(print(second.program), printed) << file;
    // The examples are written in canonical form already.
    EXPECT_EQ(printed, text) << file;
  }
}

TEST(Printer, RoundTripsRandomProgramsThroughTextLosslessly) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const Program p = testing::random_program(rng);
    const std::string text = print(p);
    const auto r = parse(text);
    ASSERT_TRUE(r.ok()) << text << "\n" << format(r.diagnostics[0]);
    ASSERT_TRUE(equivalent(p, r.program)) << text;
    ASSERT_EQ(print(r.program), text);
  }
}

TEST(Printer, RoundTripsEveryConstructInEveryArgumentForm) {
  std::mt19937_64 rng(11);
  for (int op = 0; op < kOpCount; ++op) {
    for (int k = 0; k < 200; ++k) {
      const Command c = testing::random_command(rng, static_cast<Op>(op));
      const std::string text = print(c);
      const auto r = parse_command(text);
      ASSERT_TRUE(r.ok()) << text << "\n" << format(r.diagnostics[0]);
      ASSERT_TRUE(equivalent(c, r.command)) << text;
    }
  }
}

}  // namespace
}  // namespace teleprog::lang
