#include "operator_station/app/report.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <stdexcept>

namespace teleprog::station {
namespace {

template <typename T>
nlohmann::json optional_json(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json time_or_null(double t) { return t >= 0 ? nlohmann::json(t) : nlohmann::json(nullptr); }

}  // namespace

std::string to_json(const RunReport& r) {
  const auto& s = r.summary;
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["program"] = r.program;
  j["link_profile"] = r.link_profile;
  j["policy"] = r.policy;
  j["mode"] = r.mode;
  j["seed"] = r.seed;
  j["one_way_delay_s"] = r.one_way_delay_s;
  j["success"] = s.success;
  j["failure_reason"] = s.success ? nlohmann::json(nullptr) : nlohmann::json(s.failure_reason);
  j["task_time_s"] = time_or_null(s.task_time_s);
  j["operator_time_s"] = s.operator_time_s;
  j["commands_sent"] = s.stats.commands_sent;
  j["streams_sent"] = s.stats.streams_sent;
  j["commands_executed"] = s.stats.commands_executed;
  j["errors_detected"] = s.stats.errors_detected;
  j["recoveries"] = s.stats.recoveries;
  j["mean_commands_between_errors"] = s.stats.mean_commands_between_errors;
  j["mean_command_duration_s"] = s.stats.mean_command_duration_s;
  j["retransmissions"] = s.stats.retransmissions;
  j["statuses_inferred"] = s.stats.statuses_inferred;
  j["uplink_bytes"] = s.stats.uplink_bytes;
  j["downlink_bytes"] = r.downlink_bytes;
  j["unwanted_collisions"] = optional_json(r.unwanted_collisions);
  j["arm_refusals"] = optional_json(r.arm_refusals);
  j["max_penetration_m"] = optional_json(r.max_penetration_m);
  j["final_pose_error_m"] = optional_json(r.final_pose_error_m);
  j["final_pose_error_rad"] = optional_json(r.final_pose_error_rad);
  if (r.final_object_errors) {
    j["final_object_errors"] = nlohmann::json::array();
    for (const auto& e : *r.final_object_errors) {
      j["final_object_errors"].push_back({{"object", e.object},
                                          {"position_error_m", e.position_error_m},
                                          {"orientation_error_rad", e.orientation_error_rad},
                                          {"model_xyz_m", e.model_xyz_m},
                                          {"true_xyz_m", e.true_xyz_m}});
    }
  } else {
    j["final_object_errors"] = nullptr;
  }
  j["wall_time_s"] = r.wall_time_s;
  return j.dump(2);
}

void write_report(const std::string& path, const RunReport& report) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write report '" + path + "'");
  out << to_json(report) << "\n";
}

}  // namespace teleprog::station
