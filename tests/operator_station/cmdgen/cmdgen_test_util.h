#pragma once
// Helpers for the command generation tests: hand-built contact histories and checks.

#include "common/lang/printer.h"
#include "common/lang/validator.h"
#include "operator_station/cmdgen/command_generator.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace teleprog::cmdgen::testing {

/// A contact in B (the tests' histories put the robot base at W's origin, unrotated, unless
/// they say otherwise).
inline Contact make_contact(world::FeatureType t1, int index1, world::FeatureType t2, int index2,
                            world::ContactType type, const Vector3& p_B, const Vector3& n_B,
                            const Vector3& e_B = Vector3::Zero(), int object2 = 0) {
  Contact c;
  c.f1 = {1, t1, index1, world::Convexity::convex};
  c.f2 = {object2, t2, index2, world::Convexity::convex};
  c.type = type;
  c.p_B = p_B;
  c.n_B = n_B;
  c.e_B = e_B;
  return c;
}

inline Sample make_sample(double t_s, const Pose& X_BE, MotionMode mode,
                          std::vector<Contact> contacts = {}) {
  Sample s;
  s.t_s = t_s;
  s.X_BE = X_BE;
  s.mode = mode;
  s.contacts = std::move(contacts);
  return s;
}

/// Feeds every sample, then flushes.
inline std::vector<GeneratedStream> run(CommandGenerator& gen, const std::vector<Sample>& samples) {
  std::vector<GeneratedStream> out;
  for (const auto& s : samples) {
    for (auto& g : gen.step(s)) out.push_back(std::move(g));
  }
  if (auto g = gen.flush()) out.push_back(std::move(*g));
  return out;
}

inline std::vector<std::string> lines(const GeneratedStream& stream) {
  std::vector<std::string> out;
  for (const auto& c : stream.commands) out.push_back(lang::print(c));
  return out;
}

inline std::string joined(const GeneratedStream& stream) {
  std::string out;
  for (const auto& l : lines(stream)) out += l + "\n";
  return out;
}

/// Every generated stream must be valid as the workcell sees it: the whole run as one program
/// (the validator's state carries across streams, as the workcell's does).
inline void expect_valid(const std::vector<GeneratedStream>& streams) {
  const lang::Program program = to_program(streams);
  const auto diagnostics = lang::validate(program);
  std::string all;
  for (const auto& d : diagnostics) all += lang::format(d) + "\n";
  EXPECT_TRUE(diagnostics.empty()) << all << "program:\n" << lang::print(program);
}

/// True when `needle` occurs as a contiguous run of lines in `hay`.
inline bool contains_run(const std::vector<std::string>& hay, const std::vector<std::string>& needle) {
  if (needle.size() > hay.size()) return false;
  for (std::size_t i = 0; i + needle.size() <= hay.size(); ++i) {
    bool all = true;
    for (std::size_t j = 0; j < needle.size() && all; ++j) all = hay[i + j] == needle[j];
    if (all) return true;
  }
  return false;
}

}  // namespace teleprog::cmdgen::testing
