#pragma once
// The sweep's results (DIR/results.csv): one row per run, its grid parameters, its outcome, every
// field of its report (docs/report_schema.md; nested ones as compact JSON) and what the
// experiments derive from them (theory.h). Rows are appended as runs finish and the file is
// rewritten in grid order when a sweep or a merge completes, so the same grid gives the same file
// (wall-clock columns aside) whichever way it was run: in one go, resumed, or as merged shards.
//
//   ResultsTable t = read_results("out/results.csv");   // a missing file reads as no rows
//   if (!t.has(point.key())) ...                        // resuming: run only what is missing
//   append_row("out/results.csv", row);                 // the header first if the file is new

#include <map>
#include <string>
#include <vector>

namespace teleprog::sweep {

/// The columns, in order.
const std::vector<std::string>& result_columns();
/// Columns that measure the machine, not the run (excluded when comparing results).
bool is_wall_clock_column(const std::string& column);

/// One row by column name (missing columns are empty).
using Row = std::map<std::string, std::string>;

/// A CSV line of `cells` (RFC 4180 quoting), without the line end.
std::string csv_line(const std::vector<std::string>& cells);
/// The cells of one CSV line; false when its quoting is broken (an interrupted write).
bool parse_csv_line(const std::string& line, std::vector<std::string>& cells);

/// A row as one CSV line in column order, and back (false for a line that is not one).
std::string row_line(const Row& row);
bool row_from_line(const std::string& line, Row& row);

struct ResultsTable {
  std::vector<Row> rows;  ///< in file order
  bool has(const std::string& key) const;
};

/// Reads a results file; a missing file is empty, a truncated last line (a run killed while it
/// was written) is dropped. @throws std::runtime_error naming the file when its header is not
/// result_columns() (another tool's file, or one of an older layout: use another folder).
ResultsTable read_results(const std::string& path);
/// Appends one row (and the header first when the file is new or empty), flushed at once.
/// @throws std::runtime_error naming the file when it cannot be written.
void append_row(const std::string& path, const Row& row);
/// Writes the rows sorted by their run index, one per key (the first seen wins).
void write_results(const std::string& path, std::vector<Row> rows);

}  // namespace teleprog::sweep
