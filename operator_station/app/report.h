#pragma once
// The run report (docs/report_schema.md): one JSON object per run, the same fields in the
// distributed and in-process modes. Fields a run mode cannot measure are written as null.
//
//   station::write_report("r.json", report);
//   const station::RunReport back = station::read_report("r.json");   // the same fields
//   std::puts(station::summary_text(back).c_str());

#include "operator_station/supervisor/run_summary.h"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::station {

/// How far the operator's model of a movable object is from where it really ended up.
struct ObjectError {
  std::string object;
  double position_error_m = 0;
  double orientation_error_rad = 0;
  std::array<double, 3> model_xyz_m{};  ///< final origin in the operator's model, W
  std::array<double, 3> true_xyz_m{};   ///< final origin at the remote site, W
};

struct RunReport {
  std::string scenario;
  std::string program;
  std::string link_profile;
  std::string policy;
  std::string mode;  ///< "distributed" or "in-process"
  std::uint64_t seed = 1;
  double one_way_delay_s = 0;
  supervisor::RunSummary summary;
  std::uint64_t downlink_bytes = 0;
  std::optional<std::uint64_t> unwanted_collisions;  ///< virtual-world runs only
  std::optional<std::uint64_t> arm_refusals;         ///< virtual-world runs only
  std::optional<double> max_penetration_m;
  std::optional<double> final_pose_error_m;
  std::optional<double> final_pose_error_rad;
  /// In-process live runs: every movable object, virtual world's final pose vs the workcell's
  /// true one (the distributed station cannot see the truth).
  std::optional<std::vector<ObjectError>> final_object_errors;
  double wall_time_s = 0;
};

/// The report as JSON text (2-space indentation).
std::string to_json(const RunReport& report);
/// Writes it. @throws std::runtime_error naming the path when it cannot be written.
void write_report(const std::string& path, const RunReport& report);
/// The report from its JSON text. @throws std::runtime_error naming `source` and the field when
/// a field is missing or of the wrong type.
RunReport report_from_json(const std::string& text, const std::string& source);
/// Reads a report file. @throws std::runtime_error naming the path (cannot read, bad field).
RunReport read_report(const std::string& path);

/// The run's outcome for a person, a few lines: "SCENARIO POLICY over LINK (MODE, seed N):
/// success", task time (or "n/a" and the cause for a failed run), commands, errors, bytes.
std::string summary_text(const RunReport& report);

}  // namespace teleprog::station
