#include "tools/sweep/results.h"

#include "operator_station/app/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <stdexcept>

namespace teleprog::sweep {
namespace {

std::vector<std::string> make_columns() {
  std::vector<std::string> c = {"run",       "key",        "grid_scenario", "grid_policy", "grid_link",
                                "grid_tau_s", "grid_seed", "grid_fault_p",  "grid_fault_n", "status", "error"};
  // Every field of the report, in its JSON order (the schema's one place is report.cpp).
  const nlohmann::json report = nlohmann::json::parse(station::to_json(station::RunReport{}));
  for (const auto& [k, v] : report.items()) c.push_back(k);
  for (const char* d : {"motions_done", "motions_failed", "faults_injected", "jumped_steps", "t_s", "n", "T_task_s",
                        "eq1_s", "eq3_s", "sim_per_wall"}) {
    c.push_back(d);
  }
  return c;
}

std::vector<std::string> cells_of(const Row& row) {
  std::vector<std::string> cells;
  for (const auto& c : result_columns()) {
    const auto it = row.find(c);
    cells.push_back(it == row.end() ? "" : it->second);
  }
  return cells;
}

long run_index(const Row& r) {
  const auto it = r.find("run");
  return it == r.end() || it->second.empty() ? -1 : std::stol(it->second);
}

}  // namespace

const std::vector<std::string>& result_columns() {
  static const std::vector<std::string> columns = make_columns();
  return columns;
}

bool is_wall_clock_column(const std::string& column) { return column == "wall_time_s" || column == "sim_per_wall"; }

std::string csv_line(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) line += ',';
    const std::string& c = cells[i];
    if (c.find_first_of(",\"\n\r") == std::string::npos) {
      line += c;
      continue;
    }
    line += '"';
    for (const char ch : c) line += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    line += '"';
  }
  return line;
}

bool parse_csv_line(const std::string& line, std::vector<std::string>& cells) {
  cells.assign(1, "");
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char ch = line[i];
    if (quoted) {
      if (ch != '"') {
        cells.back() += ch;
      } else if (i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else {
        quoted = false;
      }
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == ',') {
      cells.emplace_back();
    } else {
      cells.back() += ch;
    }
  }
  return !quoted;
}

std::string row_line(const Row& row) { return csv_line(cells_of(row)); }

bool row_from_line(const std::string& line, Row& row) {
  std::vector<std::string> cells;
  if (!parse_csv_line(line, cells) || cells.size() != result_columns().size()) return false;
  for (std::size_t i = 0; i < cells.size(); ++i) row[result_columns()[i]] = cells[i];
  return true;
}

bool ResultsTable::has(const std::string& key) const {
  return std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return r.count("key") && r.at("key") == key; });
}

ResultsTable read_results(const std::string& path) {
  ResultsTable t;
  std::ifstream in(path);
  if (!in) return t;
  std::string line;
  std::vector<std::string> cells;
  if (!std::getline(in, line)) return t;
  if (!parse_csv_line(line, cells) || cells != result_columns()) {
    throw std::runtime_error(path + ": not a results file of this sweep tool (its columns differ); use another folder");
  }
  while (std::getline(in, line)) {
    Row r;
    if (row_from_line(line, r)) t.rows.push_back(std::move(r));  // else a row cut short
  }
  return t;
}

void append_row(const std::string& path, const Row& row) {
  bool fresh = true;
  {
    std::ifstream in(path);
    fresh = !in || in.peek() == std::ifstream::traits_type::eof();
  }
  std::ofstream out(path, std::ios::app);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  if (fresh) out << csv_line(result_columns()) << "\n";
  out << csv_line(cells_of(row)) << "\n";
  out.flush();
}

void write_results(const std::string& path, std::vector<Row> rows) {
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return run_index(a) < run_index(b); });
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
    out << csv_line(result_columns()) << "\n";
    std::set<std::string> seen;
    for (const auto& r : rows) {
      const auto key = r.count("key") ? r.at("key") : "";
      if (!seen.insert(key).second) continue;
      out << csv_line(cells_of(r)) << "\n";
    }
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot replace '" + path + "'");
}

}  // namespace teleprog::sweep
