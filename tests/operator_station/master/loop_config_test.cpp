// The station loop's parameters from a scenario's `station:` section: values applied, defaults
// kept, bad input named by file, line and key.
#include "operator_station/master/loop_config.h"

#include <gtest/gtest.h>

#include <string>

namespace teleprog::master {
namespace {

LoopParams load(const std::string& yaml) {
  const config::Document doc = config::load_string(yaml, "s.yaml");
  return load_loop_params(doc.root()["station"]);
}

std::string error_of(const std::string& yaml) {
  try {
    load(yaml);
  } catch (const config::Error& e) {
    return e.what();
  }
  return "";
}

TEST(LoopConfig, GivenValuesAreAppliedAndTheRestKeepTheirDefaults) {
  const LoopParams p = load(R"(
station:
  filter: {surface_tension_m: 0.0005, pivot_threshold_rad: 0.004, push_enter_m: 0.002}
  input: {force_deadband_N: 0.3, translation_gain_m_per_s_per_N: 0.02}
  scaling: {translation_scale: 0.5}
  device: {half_extents_m: [0.2, 0.2, 0.1], reindex: drift_back}
  coupling: {k_translation_N_per_m: 1500}
)");
  const LoopParams d;
  EXPECT_DOUBLE_EQ(p.filter.surface_tension_m, 0.0005);
  EXPECT_DOUBLE_EQ(p.filter.pivot_threshold_rad, 0.004);
  EXPECT_DOUBLE_EQ(p.filter.push_enter_m, 0.002);
  EXPECT_DOUBLE_EQ(p.filter.push_exit_m, d.filter.push_exit_m);
  EXPECT_DOUBLE_EQ(p.input.force_deadband_N, 0.3);
  EXPECT_DOUBLE_EQ(p.input.translation_gain_m_per_s_per_N, 0.02);
  EXPECT_DOUBLE_EQ(p.input.torque_deadband_Nm, d.input.torque_deadband_Nm);
  EXPECT_DOUBLE_EQ(p.scaling.translation_scale, 0.5);
  EXPECT_EQ(p.device.half_extents_m, Vector3(0.2, 0.2, 0.1));
  EXPECT_EQ(p.device.scheme, ReindexScheme::drift_back);
  EXPECT_DOUBLE_EQ(p.coupling.k_translation_N_per_m, 1500);
  EXPECT_DOUBLE_EQ(p.period_s, d.period_s);
}

TEST(LoopConfig, BadValuesAreRejectedNamingTheFileLineAndKey) {
  EXPECT_EQ(error_of("station:\n  filter: {surface_tensoin_m: 0.001}\n"),
            "s.yaml:2:12: station.filter.surface_tensoin_m: unknown key 'surface_tensoin_m' (expected one of: "
            "surface_tension_m, "
            "pivot_threshold_rad, max_pivot_step_rad, parallel_tolerance_rad, alpha_min_rad, push_enter_m, "
            "push_exit_m)");
  EXPECT_EQ(error_of("station:\n  scaling: {translation_scale: 0}\n"),
            "s.yaml:2:32: station.scaling.translation_scale: must be > 0, got 0");
  EXPECT_NE(error_of("station:\n  device: {reindex: sometimes}\n")
                .find("station.device.reindex: expected one of manual, drift_back, automatic, got 'sometimes'"),
            std::string::npos);
  EXPECT_NE(error_of("station:\n  input: {force_deadband_N: .nan}\n").find("s.yaml:2:29"), std::string::npos)
      << error_of("station:\n  input: {force_deadband_N: .nan}\n");
  EXPECT_NE(error_of("station:\n  dvice: {}\n").find("unknown key 'dvice'"), std::string::npos);
}

}  // namespace
}  // namespace teleprog::master
