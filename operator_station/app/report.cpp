#include "operator_station/app/report.h"

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace teleprog::station {
namespace {

template <typename T>
nlohmann::json optional_json(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

template <typename T>
std::optional<T> optional_field(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  return j.at(key).get<T>();
}

ObjectError object_error_from(const nlohmann::json& e) {
  ObjectError oe;
  oe.object = e.at("object").get<std::string>();
  oe.position_error_m = e.at("position_error_m").get<double>();
  oe.orientation_error_rad = e.at("orientation_error_rad").get<double>();
  oe.model_xyz_m = e.at("model_xyz_m").get<std::array<double, 3>>();
  oe.true_xyz_m = e.at("true_xyz_m").get<std::array<double, 3>>();
  return oe;
}

void stats_from(const nlohmann::json& j, supervisor::SupervisorStats& s) {
  s.commands_sent = j.at("commands_sent").get<std::uint64_t>();
  s.streams_sent = j.at("streams_sent").get<std::uint64_t>();
  s.commands_executed = j.at("commands_executed").get<std::uint64_t>();
  s.errors_detected = j.at("errors_detected").get<std::uint64_t>();
  s.recoveries = j.at("recoveries").get<std::uint64_t>();
  s.mean_commands_between_errors = j.at("mean_commands_between_errors").get<double>();
  s.mean_command_duration_s = j.at("mean_command_duration_s").get<double>();
  s.retransmissions = j.at("retransmissions").get<std::uint64_t>();
  s.statuses_inferred = j.at("statuses_inferred").get<std::uint64_t>();
  s.uplink_bytes = j.at("uplink_bytes").get<std::uint64_t>();
  s.stream_bytes = j.value("stream_bytes", std::uint64_t{0});  // reports before it had none
}

RunReport from_json(const nlohmann::json& j) {
  RunReport r;
  r.scenario = j.at("scenario").get<std::string>();
  r.program = j.at("program").get<std::string>();
  r.link_profile = j.at("link_profile").get<std::string>();
  r.policy = j.at("policy").get<std::string>();
  r.mode = j.at("mode").get<std::string>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.one_way_delay_s = j.at("one_way_delay_s").get<double>();
  auto& s = r.summary;
  s.success = j.at("success").get<bool>();
  s.failure_reason = optional_field<std::string>(j, "failure_reason").value_or("");
  s.task_time_s = optional_field<double>(j, "task_time_s");
  s.operator_time_s = j.at("operator_time_s").get<double>();
  stats_from(j, s.stats);
  r.downlink_bytes = j.at("downlink_bytes").get<std::uint64_t>();
  r.unwanted_collisions = optional_field<std::uint64_t>(j, "unwanted_collisions");
  r.arm_refusals = optional_field<std::uint64_t>(j, "arm_refusals");
  r.max_penetration_m = optional_field<double>(j, "max_penetration_m");
  r.final_pose_error_m = optional_field<double>(j, "final_pose_error_m");
  r.final_pose_error_rad = optional_field<double>(j, "final_pose_error_rad");
  if (j.contains("final_object_errors") && !j.at("final_object_errors").is_null()) {
    r.final_object_errors.emplace();
    for (const auto& e : j.at("final_object_errors")) r.final_object_errors->push_back(object_error_from(e));
  }
  r.wall_time_s = j.at("wall_time_s").get<double>();
  return r;
}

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
  j["task_time_s"] = optional_json(s.task_time_s);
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
  j["stream_bytes"] = s.stats.stream_bytes;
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

RunReport report_from_json(const std::string& text, const std::string& source) {
  try {
    return from_json(nlohmann::json::parse(text));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(source + ": not a run report (docs/report_schema.md): " + e.what());
  }
}

RunReport read_report(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read report '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return report_from_json(text.str(), path);
}

std::string summary_text(const RunReport& r) {
  const auto& s = r.summary;
  std::string t = fmt::format("{} {} over {} ({}, seed {}): {}\n", r.scenario, r.policy, r.link_profile, r.mode, r.seed,
                              s.success ? "success" : "FAILED: " + s.failure_reason);
  const std::string task = s.task_time_s ? fmt::format("{:.2f} s", *s.task_time_s) : "n/a (" + s.failure_reason + ")";
  t += fmt::format("  task time {}, operator time {:.2f} s, one-way delay {:.2f} s\n", task, s.operator_time_s,
                   r.one_way_delay_s);
  t += fmt::format("  {} commands in {} streams, {} executed, {} errors, {} recoveries, {} retransmissions\n",
                   s.stats.commands_sent, s.stats.streams_sent, s.stats.commands_executed, s.stats.errors_detected,
                   s.stats.recoveries, s.stats.retransmissions);
  t += fmt::format("  uplink {} B, downlink {} B, wall time {:.2f} s\n", s.stats.uplink_bytes, r.downlink_bytes,
                   r.wall_time_s);
  return t;
}

}  // namespace teleprog::station
