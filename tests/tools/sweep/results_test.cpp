// The results file: CSV quoting, what resuming reads back, the order it is rewritten in.
#include "tools/sweep/results.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace teleprog::sweep {
namespace {

std::string temp_file(const std::string& name) {
  const auto dir = std::filesystem::path(TELEPROG_BINARY_DIR) / "sweep_results_test";
  std::filesystem::create_directories(dir);
  std::filesystem::remove(dir / name);
  return (dir / name).string();
}

Row row(int run, const std::string& key, const std::string& error = "") {
  return {{"run", std::to_string(run)}, {"key", key}, {"status", error.empty() ? "ok" : "error"}, {"error", error}};
}

TEST(Results, CellsWithCommasQuotesAndNewlinesSurviveALine) {
  const std::vector<std::string> cells = {"plain", "a,b", "say \"hi\"", "two\nlines", "", "[{\"x\": 1}]"};
  std::vector<std::string> back;
  ASSERT_TRUE(parse_csv_line(csv_line(cells), back));
  EXPECT_EQ(back, cells);
  EXPECT_FALSE(parse_csv_line("a,\"open", back)) << "a quote left open: the line was cut";
}

TEST(Results, EveryReportFieldIsAColumn) {
  const auto& c = result_columns();
  for (const char* field : {"task_time_s", "mean_commands_between_errors", "downlink_bytes", "final_object_errors",
                            "wall_time_s", "eq1_s", "eq3_s", "grid_tau_s"}) {
    EXPECT_NE(std::find(c.begin(), c.end(), field), c.end()) << field;
  }
}

TEST(Results, AppendedRowsReadBackAndACutLastRowIsDropped) {
  const std::string path = temp_file("append.csv");
  append_row(path, row(3, "k3", "a run failed, \"quoted\""));
  append_row(path, row(1, "k1"));
  std::ofstream(path, std::ios::app) << "7,k7,\"unfinished";
  const ResultsTable t = read_results(path);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].at("error"), "a run failed, \"quoted\"");
  EXPECT_TRUE(t.has("k1"));
  EXPECT_FALSE(t.has("k7"));
}

TEST(Results, RewritingSortsByRunAndKeepsOneRowPerKey) {
  const std::string path = temp_file("sorted.csv");
  write_results(path, {row(2, "b"), row(0, "a"), row(2, "b"), row(1, "c")});
  const ResultsTable t = read_results(path);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0].at("key"), "a");
  EXPECT_EQ(t.rows[1].at("key"), "c");
  EXPECT_EQ(t.rows[2].at("key"), "b");
}

TEST(Results, AnotherToolsCsvIsRefusedNamingTheFile) {
  const std::string path = temp_file("other.csv");
  std::ofstream(path) << "tau_s,policy\n1,move-and-wait\n";
  try {
    read_results(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace teleprog::sweep
