// The workcell's autonomous tight-tolerance insertion (Insert, seed §8 high-level procedure),
// run in-process on the Bullet world: a 16 mm square peg, grasped from a support, goes into a
// 17 mm square hole (1 mm clearance) made of four boxes on the table. The station's model puts
// the hole under the peg; the truth moves it by a few mm, so the workcell must search.
#include "remote_workcell/app/workcell_runner.h"

#include "common/lang/parser.h"
#include "common/robot/kinematics.h"
#include "common/robot/robot_model.h"
#include "remote_workcell/sim/workcell_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace teleprog::workcell {
namespace {

constexpr double kTableTop = 0.07;
constexpr double kPlateTop = 0.09;      // 20 mm plate on the table (the hole's bottom is the table)
constexpr double kHoleX = 0.73, kHoleY = -0.15;  // modelled hole centre
constexpr double kPegX = 0.65, kPegY = -0.15;    // peg standing on its support

robot::RobotModel puma() {
  return robot::load_robot_model(std::string(TELEPROG_SOURCE_DIR) + "/configs/robots/puma560.yaml");
}

std::string box(const std::string& name, double sx, double sy, double sz, double x, double y, double z,
                bool fixed) {
  std::ostringstream o;
  o << "    - name: " << name << "\n      shape: {type: box, size_m: [" << sx << ", " << sy << ", " << sz
    << "]}\n      pose: {xyz_m: [" << x << ", " << y << ", " << z << "]}\n";
  o << (fixed ? "      fixed: true\n" : "      movable: true\n      mass_kg: 0.05\n");
  return o.str();
}

// Table, peg support, peg and the four plate pieces; the truth moves the plate by (dx, dy).
scenario::Scenario insert_scenario(const std::string& name, double dx, double dy) {
  const double h = 0.0085, outer = 0.03, side = outer - h, mid = 0.5 * (outer + h);
  std::ostringstream s;
  s << "robot: " << TELEPROG_SOURCE_DIR << "/configs/robots/puma560.yaml\nscene:\n  objects:\n"
    << box("table", 0.6, 0.6, 0.05, 0.65, -0.15, kTableTop - 0.025, true)
    << box("support", 0.03, 0.03, 0.02, kPegX, kPegY, kTableTop + 0.01, true)
    << box("peg", 0.016, 0.016, 0.06, kPegX, kPegY, kPlateTop + 0.03, false)
    << box("plate_w", side, 2 * outer, 0.02, kHoleX - mid, kHoleY, kTableTop + 0.01, true)
    << box("plate_e", side, 2 * outer, 0.02, kHoleX + mid, kHoleY, kTableTop + 0.01, true)
    << box("plate_n", 2 * h, side, 0.02, kHoleX, kHoleY + mid, kTableTop + 0.01, true)
    << box("plate_s", 2 * h, side, 0.02, kHoleX, kHoleY - mid, kTableTop + 0.01, true);
  if (dx != 0 || dy != 0) {
    s << "truth:\n  offsets:\n";
    for (const char* piece : {"plate_w", "plate_e", "plate_n", "plate_s"}) {
      s << "    - {object: " << piece << ", dxyz_m: [" << dx << ", " << dy << ", 0]}\n";
    }
  }
  const std::string path = std::string(TELEPROG_BINARY_DIR) + "/" + name + ".yaml";
  std::ofstream(path) << s.str();
  return scenario::load_scenario(path);
}

RunnerOptions start_at_the_peg() {
  // Fingertips (151.25 mm below the flange) 25 mm above the support, around the peg, so they
  // stay 10 mm above the plate when the peg is 15 mm deep.
  RunnerOptions o;
  o.q0 = robot::flange_down_configuration(puma(), geometry::Vector3(kPegX, kPegY, kPlateTop + 0.025 + 0.15125));
  return o;
}

// Grasp the peg, lift it, carry it over the modelled hole, lower it to 0.5 mm above the plate,
// then Insert 15 mm deep (the hole is 20 mm deep) with 1 mm clearance, pushing with F_push.
// Tolerance: 2 mm maximum guarded displacement, so the search radius is 4 mm.
const char* kProgram =
    "Tolerance (0.001, 0.01; 0.002, 0.05)\n"
    "Grasp (peg.side1, peg.side2)\n"
    "Move (<0, 0, 0.0105>, 0)\n"
    "Move (<0.08, 0, 0>, 0)\n"
    "Move (<0, 0, -0.01>, 0)\n"
    "Insert (peg.tip, hole.mouth; <0, 0, -1>; 0.015, 0.001; F_push)\n";

struct InsertRun {
  std::vector<CommandResult> results;
  geometry::Pose X_WPeg;
  
};

InsertRun run_insert(WorkcellRunner& runner, double max_s = 40) {
  const auto parsed = lang::parse(kProgram);
  EXPECT_TRUE(parsed.ok());
  runner.step(0.2);
  std::uint32_t index = 0;
  for (const auto& c : parsed.program.streams.at(0).commands) runner.feed(1, index++, c);
  while (!runner.idle() && !runner.halted() && runner.time_s() < max_s) runner.step(0.01);
  InsertRun r;
  r.results = runner.results();
  r.X_WPeg = runner.simulation().object("peg")->X_WO;
  return r;
}

const CommandResult& insert_result(const InsertRun& r) {
  EXPECT_EQ(r.results.size(), 6u);
  return r.results.back();
}

TEST(Insert, FindsAHoleOffsetByAFewMillimetresWithTheSpiralSearchAndReachesTheDepth) {
  const double dx = 0.0025, dy = -0.0015;  // truth: the hole is 2.9 mm from where it is modelled
  WorkcellRunner runner(insert_scenario("insert_search", dx, dy), puma(), start_at_the_peg());
  const InsertRun r = run_insert(runner);
  for (std::size_t i = 0; i + 1 < r.results.size(); ++i) {
    ASSERT_EQ(r.results[i].status, "done") << r.results[i].text << ": " << r.results[i].reason;
  }
  const auto& ins = insert_result(r);
  ASSERT_EQ(ins.status, "done") << ins.reason;
  EXPECT_EQ(ins.termination, "inserted");
  EXPECT_NE(ins.reason.find("found by the search"), std::string::npos) << ins.reason;
  // The peg's centre is within the clearance (0.5 mm each side, + 0.2 mm for the wrist's
  // deflection and the contact slop) of the true hole centre ...
  const auto p = r.X_WPeg.translation();
  EXPECT_NEAR(p.x(), kHoleX + dx, 0.0007);
  EXPECT_NEAR(p.y(), kHoleY + dy, 0.0007);
  // ... and its bottom 15 mm below the plate top (2 mm: the depth tolerance of bottoming and
  // the flange-to-tip estimate through the wrist compliance).
  EXPECT_NEAR(p.z() - 0.03, kPlateTop - 0.015, 0.002);
  // The achieved pose reported is the flange's: the peg hangs below it.
  EXPECT_NEAR(ins.achieved_pose.p_m[0], p.x(), 0.002);
}

TEST(Insert, AnAlignedHoleIsEnteredOnTheApproachWithoutASearch) {
  WorkcellRunner runner(insert_scenario("insert_aligned", 0, 0), puma(), start_at_the_peg());
  const InsertRun r = run_insert(runner);
  const auto& ins = insert_result(r);
  ASSERT_EQ(ins.status, "done") << ins.reason;
  EXPECT_EQ(ins.termination, "inserted");
  EXPECT_EQ(ins.reason.find("search"), std::string::npos) << ins.reason;
  EXPECT_NE(ins.reason.find("aligned"), std::string::npos) << ins.reason;
  const auto p = r.X_WPeg.translation();
  EXPECT_NEAR(p.x(), kHoleX, 0.0007);
  EXPECT_NEAR(p.y(), kHoleY, 0.0007);
  // Started 0.5 mm above the plate, moved 15 mm: bottom 14.5 mm below the top (1 mm: the
  // servo's tracking and the peg's sag in the weld).
  EXPECT_NEAR(p.z() - 0.03, kPlateTop + 0.0005 - 0.015, 0.001);
}

TEST(Insert, AHoleFartherThanTheSearchRadiusFailsNamingTheSearchAndHalts) {
  // 6 mm off in x and y: outside the 4 mm (Chebyshev) search square.
  WorkcellRunner runner(insert_scenario("insert_far", 0.006, 0.006), puma(), start_at_the_peg());
  const InsertRun r = run_insert(runner);
  const auto& ins = insert_result(r);
  EXPECT_EQ(ins.status, "failed");
  EXPECT_EQ(ins.termination, "insert_search");
  EXPECT_NE(ins.reason.find("Insert search failed: hole not found within the search radius 4.00 mm"),
            std::string::npos)
      << ins.reason;
  EXPECT_TRUE(runner.halted());
  // The peg stayed on the plate surface (it never dropped).
  EXPECT_GT(r.X_WPeg.translation().z() - 0.03, kPlateTop - 0.001);
}

}  // namespace
}  // namespace teleprog::workcell
