// `teleprog robot fk|ik`: forward and inverse kinematics of the slave robot from the command line.
//   teleprog robot fk --q 0 0.785398 3.141593 0 0.785398 0 [--tool] [--robot FILE]
//   teleprog robot ik --xyz 0.45 -0.15 1.1 --rpy 0 0 0 [--branch rdn] [--tool] [--all]
//   (--robot FILE and --compact go before fk/ik: teleprog robot --compact fk --q ...)
// Output: JSON on stdout (base-to-flange pose in metres and radians, standard DH; RPY is Paul's:
// r = (theta_x, theta_y, theta_z), R = Rz * Ry * Rx). Errors go to stderr with exit code 1.
#include "tools/teleprog/command_registry.h"

#include "common/config/config.h"
#include "common/geometry/rpy.h"
#include "common/robot/kinematics.h"
#include "common/robot/limits.h"
#include "common/runtime/cli.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace teleprog::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// configs/robots/puma560.yaml beside the executable's build tree (<exe_dir>/../../configs/...),
// else relative to the working directory.
std::string default_robot_file() {
  const fs::path relative = fs::path("configs") / "robots" / "puma560.yaml";
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path candidate = exe.parent_path() / ".." / ".." / relative;
    if (fs::exists(candidate, error)) return fs::weakly_canonical(candidate, error).string();
  }
  return relative.string();
}

json pose_json(const geometry::Pose& X) {
  json matrix = json::array();
  for (int i = 0; i < 4; ++i) {
    json row = json::array();
    for (int j = 0; j < 4; ++j) row.push_back(X.matrix()(i, j));
    matrix.push_back(row);
  }
  const geometry::Vector3 p = X.translation();
  const geometry::Vector3 r = geometry::matrix_to_rpy(X.linear());
  return json{{"matrix", matrix}, {"xyz", {p.x(), p.y(), p.z()}}, {"rpy", {r.x(), r.y(), r.z()}}};
}

json joints_json(const robot::Joints& q) {
  json values = json::array();
  for (int j = 0; j < robot::kJointCount; ++j) values.push_back(q(j));
  return values;
}

struct Options {
  std::string robot_file;
  std::vector<double> q;
  std::vector<double> xyz;
  std::vector<double> rpy;
  std::string branch;
  bool tool = false;
  bool all = false;
  bool compact = false;
};

void print(const json& out, const Options& options) {
  std::cout << (options.compact ? out.dump() : out.dump(2)) << "\n";
}

void run_fk(const Options& options) {
  const robot::RobotModel model = robot::load_robot_model(options.robot_file);
  robot::Joints q;
  for (int j = 0; j < robot::kJointCount; ++j) q(j) = options.q[static_cast<std::size_t>(j)];
  const robot::FkResult fk = robot::forward_kinematics(model, q);
  json out;
  out["robot"] = model.name;
  out["q"] = joints_json(q);
  out["frame"] = options.tool ? "tool" : "flange";
  out["pose"] = pose_json(options.tool ? fk.X_BT : fk.X_B6());
  if (robot::check_ik_structure(model).empty()) {
    out["branch"] = robot::branch_of(model, q);
    const robot::SingularityMeasure s = robot::singularity_measure(model, q);
    out["singularity"] = {{"manipulability", s.manipulability},
                          {"min_singular_value", s.min_singular_value},
                          {"shoulder", s.shoulder},
                          {"elbow", s.elbow},
                          {"wrist", s.wrist},
                          {"nearest", s.nearest}};
  }
  const auto violation = robot::check_joint_limits(model, q);
  out["within_limits"] = !violation.has_value();
  if (violation) out["limit_violation"] = violation->message;
  print(out, options);
}

void run_ik(const Options& options) {
  const robot::RobotModel model = robot::load_robot_model(options.robot_file);
  const geometry::Pose X_target = geometry::make_pose_rpy(
      {options.xyz[0], options.xyz[1], options.xyz[2]},
      {options.rpy[0], options.rpy[1], options.rpy[2]});
  robot::IkOptions ik_options;
  ik_options.branch = options.branch;
  const robot::IkResult ik = options.tool
                                 ? robot::inverse_kinematics_tool(model, X_target, ik_options)
                                 : robot::inverse_kinematics(model, X_target, ik_options);
  if (!ik.reachable()) {
    std::cerr << "error: " << ik.message << "\n";
    set_exit_code(1);
    return;
  }
  json out = json::array();
  std::string reasons;
  for (const auto& solution : ik.solutions) {
    if (!solution.within_limits) {
      reasons += "\n  " + solution.branch + ": " + solution.violation->message;
      if (!options.all) continue;
    }
    json entry{{"branch", solution.branch}, {"q", joints_json(solution.q)},
               {"within_limits", solution.within_limits}};
    if (solution.violation) entry["limit_violation"] = solution.violation->message;
    out.push_back(entry);
  }
  print(out, options);
  if (ik.within_limits().empty()) {
    std::cerr << "error: no inverse kinematics solution within the joint limits:" << reasons
              << "\n";
    set_exit_code(1);
  }
}

void add_robot_command(CLI::App& app) {
  auto options = std::make_shared<Options>();
  options->robot_file = default_robot_file();
  CLI::App* robot = app.add_subcommand("robot", "Slave robot kinematics (PUMA 560, standard DH)");
  robot->require_subcommand(1);
  robot->add_option("--robot", options->robot_file, "Robot YAML file")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  robot->add_flag("--compact", options->compact, "One-line JSON");

  CLI::App* fk = robot->add_subcommand(
      "fk", "Forward kinematics: JSON with the base-to-flange (or tool) pose, xyz and Paul rpy");
  fk->add_option("--q", options->q, "Six joint angles [rad]")->required()->expected(6)->check(runtime::finite_number());
  fk->add_flag("--tool", options->tool, "Report the tool frame X_BT instead of the flange X_B6");
  fk->callback([options] { run_fk(*options); });

  CLI::App* ik = robot->add_subcommand(
      "ik", "Inverse kinematics: JSON array of the branch solutions within the joint limits");
  ik->add_option("--xyz", options->xyz, "Flange (or tool) position in the base frame [m]")
      ->required()
      ->expected(3)
      ->check(runtime::finite_number());
  ik->add_option("--rpy", options->rpy,
                 "Paul roll/pitch/yaw (theta_x, theta_y, theta_z) [rad], R = Rz Ry Rx")
      ->required()
      ->expected(3)
      ->check(runtime::finite_number());
  ik->add_option("--branch", options->branch, "Only this branch: [l|r][u|d][n|f], e.g. lun")
      ->check([](const std::string& code) {
        return robot::is_valid_branch(code)
                   ? std::string()
                   : "branch '" + code + "' is not 3 letters l|r, u|d, n|f (e.g. lun)";
      });
  ik->add_flag("--tool", options->tool, "The target is the tool frame X_BT");
  ik->add_flag("--all", options->all, "Also list solutions outside the joint limits");
  ik->callback([options] { run_ik(*options); });
}

const Registrar registrar("robot", add_robot_command);

}  // namespace
}  // namespace teleprog::cli
