#include "common/robot/robot_model.h"

#include "common/config/config.h"
#include "common/geometry/rpy.h"
#include "tests/common/robot/test_model.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

namespace teleprog::robot {
namespace {

using testing::puma;
using testing::puma_file;

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const config::Error& e) {
    return e.what();
  }
  return "(no error)";
}

// 1-based line of the first line containing `needle`.
int line_of(const std::string& text, const std::string& needle) {
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find(needle) != std::string::npos) return number;
  }
  return 0;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

RobotModel from_text(const std::string& text, const std::string& name) {
  const auto doc = config::load_string(text, name);
  return robot_model_from_node(doc.root());
}

TEST(RobotModel, ReadsTheShippedPuma560DhRowsLimitsAndConfigurations) {
  const RobotModel& model = puma();
  EXPECT_EQ(model.source, puma_file());
  EXPECT_DOUBLE_EQ(model.dh[0].d_m, 0.67183);
  EXPECT_DOUBLE_EQ(model.dh[1].a_m, 0.4318);
  EXPECT_DOUBLE_EQ(model.dh[2].d_m, 0.15005);
  EXPECT_DOUBLE_EQ(model.dh[2].a_m, 0.0203);
  EXPECT_DOUBLE_EQ(model.dh[3].d_m, 0.4318);
  EXPECT_DOUBLE_EQ(model.dh[2].alpha_rad, -1.5707963267949);
  EXPECT_DOUBLE_EQ(model.limits[2].upper_rad, 2.356194);
  EXPECT_DOUBLE_EQ(model.limits[4].lower_rad, -1.745329);
  ASSERT_EQ(model.named_configurations.size(), 4u);
  EXPECT_EQ(model.named_configurations[0].name, "qz");
  EXPECT_DOUBLE_EQ(model.configuration("qn")(2), 3.141593);
  EXPECT_TRUE(model.X_WB.isApprox(geometry::Pose::Identity()));
  EXPECT_TRUE(model.X_6T.isApprox(geometry::Pose::Identity()));
}

TEST(RobotModel, ReadsLinkInertiaAsASymmetricMatrixAndTheDriveParameters) {
  const LinkInertia& link2 = puma().links[1];
  EXPECT_DOUBLE_EQ(link2.mass_kg, 17.4);
  EXPECT_TRUE(link2.p_LoCm_L.isApprox(geometry::Vector3(-0.3638, 0.006, 0.2275)));
  EXPECT_DOUBLE_EQ(link2.I_Cm_L(0, 0), 0.13);
  EXPECT_DOUBLE_EQ(link2.I_Cm_L(1, 1), 0.524);
  EXPECT_DOUBLE_EQ(link2.I_Cm_L(2, 2), 0.539);
  EXPECT_TRUE(link2.I_Cm_L.isApprox(link2.I_Cm_L.transpose()));
  EXPECT_DOUBLE_EQ(link2.gear_ratio, 107.815);
  EXPECT_DOUBLE_EQ(link2.motor_inertia_kgm2, 0.0002);
  EXPECT_DOUBLE_EQ(link2.viscous_friction_Nms_per_rad, 0.000817);
  EXPECT_DOUBLE_EQ(link2.coulomb_friction_plus_Nm, 0.126);
  EXPECT_DOUBLE_EQ(link2.coulomb_friction_minus_Nm, -0.071);
}

TEST(RobotModel, OffDiagonalInertiaGoesToBothSymmetricEntries) {
  const std::string text = replaced(file_text(puma_file()),
                                    "inertia_xx_yy_zz_xy_yz_xz: [0.13, 0.524, 0.539, 0, 0, 0]",
                                    "inertia_xx_yy_zz_xy_yz_xz: [0.13, 0.524, 0.539, 0.01, 0.02, 0.03]");
  const RobotModel model = from_text(text, "robot.yaml");
  const auto& I = model.links[1].I_Cm_L;
  EXPECT_DOUBLE_EQ(I(0, 1), 0.01);
  EXPECT_DOUBLE_EQ(I(1, 0), 0.01);
  EXPECT_DOUBLE_EQ(I(1, 2), 0.02);
  EXPECT_DOUBLE_EQ(I(2, 1), 0.02);
  EXPECT_DOUBLE_EQ(I(0, 2), 0.03);
  EXPECT_DOUBLE_EQ(I(2, 0), 0.03);
}

TEST(RobotModel, MissingDhFieldNamesFileLineAndField) {
  const std::string row3 = "- {joint: 3, d: 0.15005, a: 0.0203, alpha: -1.5707963267949";
  const std::string text =
      replaced(file_text(puma_file()), row3, "- {joint: 3, d: 0.15005, alpha: -1.5707963267949");
  const int line = line_of(text, "{joint: 3, d: 0.15005");
  ASSERT_GT(line, 0);
  const std::string message = error_of([&] { from_text(text, "robots/bad.yaml"); });
  EXPECT_NE(message.find("robots/bad.yaml:" + std::to_string(line) + ":"), std::string::npos)
      << message;
  EXPECT_NE(message.find("dh[2].a: missing field"), std::string::npos) << message;
}

TEST(RobotModel, MissingTopLevelSectionNamesFileLineAndField) {
  std::string text = file_text(puma_file());
  text = text.substr(0, text.find("links:"));
  const int line = line_of(text, "dh:");  // the root map starts at its first key
  const std::string message = error_of([&] { from_text(text, "r.yaml"); });
  EXPECT_EQ(message, "r.yaml:" + std::to_string(line) + ":1: links: missing field");
}

TEST(RobotModel, AMisspelledSectionIsRejectedAsAnUnknownKey) {
  std::string text = file_text(puma_file());
  text = replaced(text, "joint_limits_rad:", "joint_limits:");
  const std::string message = error_of([&] { from_text(text, "r.yaml"); });
  EXPECT_NE(message.find("r.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("joint_limits: unknown key 'joint_limits'"), std::string::npos)
      << message;
}

TEST(RobotModel, MissingLinkFieldNamesTheLinkRow) {
  const std::string text = replaced(file_text(puma_file()), "gear_ratio_G: -53.7063, ", "");
  const int line = line_of(text, "{joint: 3, mass: 4.8");
  const std::string message = error_of([&] { from_text(text, "r.yaml"); });
  EXPECT_NE(message.find("r.yaml:" + std::to_string(line) + ":"), std::string::npos) << message;
  EXPECT_NE(message.find("links[2].gear_ratio_G: missing field"), std::string::npos) << message;
}

TEST(RobotModel, RowsOutOfOrderAreRejectedWithTheJointExpected) {
  const std::string text = replaced(file_text(puma_file()), "{joint: 2, d: 0.0", "{joint: 5, d: 0.0");
  const std::string message = error_of([&] { from_text(text, "r.yaml"); });
  EXPECT_NE(message.find("dh[1].joint: expected joint 2 in this row, found 5"), std::string::npos)
      << message;
}

TEST(RobotModel, ALimitPairWithLowerAboveUpperIsRejected) {
  const std::string text =
      replaced(file_text(puma_file()), "[-2.356194, 2.356194]", "[2.356194, -2.356194]");
  const int line = line_of(text, "[2.356194, -2.356194]");
  const std::string message = error_of([&] { from_text(text, "r.yaml"); });
  EXPECT_NE(message.find("r.yaml:" + std::to_string(line) + ":"), std::string::npos) << message;
  EXPECT_NE(message.find("joint_limits_rad[2]: expected lower < upper"), std::string::npos)
      << message;
}

TEST(RobotModel, ANamedConfigurationWithFiveValuesIsRejected) {
  const std::string text = replaced(file_text(puma_file()),
                                    "qs: [0.000000, 0.000000, -1.570796, 0.000000, 0.000000, 0.000000]",
                                    "qs: [0.000000, 0.000000, -1.570796, 0.000000, 0.000000]");
  const std::string message = error_of([&] { from_text(text, "r.yaml"); });
  EXPECT_NE(message.find("named_configurations_rad.qs: expected a list of 6 numbers, found 5"),
            std::string::npos)
      << message;
}

TEST(RobotModel, SevenDhRowsAreRejected) {
  const std::string extra = "  - {joint: 6, d: 0.0, a: 0.0, alpha: 0.0, offset: 0.0}  # alpha = 0\n";
  const std::string text = replaced(file_text(puma_file()), "joint_limits_rad:", extra + "joint_limits_rad:");
  const std::string message = error_of([&] { from_text(text, "r.yaml"); });
  EXPECT_NE(message.find("dh: expected 6 DH rows, found 7"), std::string::npos) << message;
}

TEST(RobotModel, ReadsOptionalBaseAndToolTransformsInPaulRpy) {
  const std::string text = file_text(puma_file()) +
                           "base: {xyz: [1.0, 2.0, 0.5], rpy: [0.0, 0.0, 1.5707963267948966]}\n"
                           "tool: {xyz: [0.0, 0.0, 0.1]}\n";
  const RobotModel model = from_text(text, "r.yaml");
  EXPECT_TRUE(model.X_WB.translation().isApprox(geometry::Vector3(1.0, 2.0, 0.5)));
  EXPECT_TRUE(model.X_WB.linear().isApprox(geometry::rpy_to_matrix({0.0, 0.0, 1.5707963267948966})));
  EXPECT_TRUE(model.X_6T.translation().isApprox(geometry::Vector3(0.0, 0.0, 0.1)));
  EXPECT_TRUE(model.X_6T.linear().isApprox(geometry::Matrix3::Identity()));
}

TEST(RobotModel, AnUnknownConfigurationNameListsTheKnownOnes) {
  try {
    puma().configuration("qq");
    FAIL() << "no exception";
  } catch (const std::out_of_range& e) {
    EXPECT_EQ(std::string(e.what()), "robot 'puma560' has no configuration 'qq' (known: qz, qr, qs, qn)");
  }
}

TEST(RobotModel, AMissingFileIsAConfigErrorNamingThePath) {
  const std::string message = error_of([] { load_robot_model("/nonexistent/robot.yaml"); });
  EXPECT_EQ(message, "/nonexistent/robot.yaml: cannot open file");
}

}  // namespace
}  // namespace teleprog::robot
