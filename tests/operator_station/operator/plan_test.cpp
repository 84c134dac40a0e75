// The `plan:` schema: every error names file:line:col and the field; the documented example
// loads; the names of a plan are checked against the operator's model.
#include "operator_station/operator/plan.h"
#include "tests/operator_station/operator/operator_scene.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace teleprog::scripted {
namespace {

std::string load_error(const std::string& yaml) {
  try {
    test::plan_from(yaml);
  } catch (const config::Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlanLoading, ReadsOperatorParametersAndEveryAction) {
  const Plan p = test::plan_from(R"(plan:
  operator:
    speed_m_per_s: 0.08
    speed_rad_per_s: 0.25
    input_rate_hz: 60
    tremor_amplitude_m: 0.0004
    tremor_frequency_hz: [7, 11]
    seed: 42
    timeout_s: 12
  steps:
    - move_to: {relative_to: block, offset_m: [0, 0, 0.1]}
    - move_to: {pose: {xyz_m: [0.1, 0.2, 0.3], rpy_rad: [0, 0, 0.5]}, frame: held}
      until: {pose_reached: {position_m: 0.002, orientation_rad: 0.02}}
    - approach: {direction: [0, 0, -2], max_distance_m: 0.2}
      until: {contact_with: table, timeout_s: 5}
    - mode: slide
    - slide: {direction: [1, 1, 0]}
      until: {contact_with: wall, contact_type: face/face}
    - pivot: {axis: [0, 1, 0], angle_rad: -0.3}
    - push: {direction: [1, 0, 0], distance_m: 0.05}
      in_mode: freeze
    - grasp: block
    - release
    - release: {}
    - insert: {hole: hole1, depth_m: 0.03, clearance_m: 0.0005}
      label: peg in
)");
  EXPECT_DOUBLE_EQ(p.op.speed_m_per_s, 0.08);
  EXPECT_DOUBLE_EQ(p.op.speed_rad_per_s, 0.25);
  EXPECT_DOUBLE_EQ(p.op.input_rate_hz, 60);
  EXPECT_DOUBLE_EQ(p.op.tremor_amplitude_m, 0.0004);
  EXPECT_DOUBLE_EQ(p.op.tremor_low_hz, 7);
  EXPECT_DOUBLE_EQ(p.op.tremor_high_hz, 11);
  EXPECT_EQ(p.op.seed, 42u);
  ASSERT_EQ(p.steps.size(), 11u);
  const auto& s = p.steps;
  EXPECT_EQ(s[0].action, Action::move_to);
  EXPECT_EQ(*s[0].target.relative_to, "block");
  EXPECT_TRUE(s[0].target.offset_m_W.isApprox(Vector3(0, 0, 0.1)));
  EXPECT_FALSE(s[0].target.rpy_rad.has_value());
  EXPECT_TRUE(s[0].until.pose_reached);
  EXPECT_DOUBLE_EQ(s[0].until.timeout_s, 12);  // the operator's default
  EXPECT_EQ(s[1].target.frame, TargetFrame::held);
  EXPECT_TRUE(s[1].target.X_W_target.translation().isApprox(Vector3(0.1, 0.2, 0.3)));
  EXPECT_DOUBLE_EQ(s[1].until.position_tolerance_m, 0.002);
  EXPECT_DOUBLE_EQ(s[1].until.orientation_tolerance_rad, 0.02);
  EXPECT_EQ(s[2].action, Action::approach);
  EXPECT_TRUE(s[2].direction_W.isApprox(Vector3(0, 0, -1)));  // normalised
  EXPECT_DOUBLE_EQ(*s[2].max_distance_m, 0.2);
  EXPECT_EQ(*s[2].until.contact_with, "table");
  EXPECT_DOUBLE_EQ(s[2].until.timeout_s, 5);
  EXPECT_EQ(s[3].action, Action::mode);
  EXPECT_EQ(*s[3].mode, filter::Mode::slide);
  EXPECT_EQ(*s[4].mode, filter::Mode::slide);  // implied by the action
  EXPECT_EQ(*s[4].until.contact_type, world::ContactType::face_face);
  EXPECT_TRUE(s[5].axis_W.isApprox(Vector3(0, -1, 0)));  // a negative angle turns the other way
  EXPECT_DOUBLE_EQ(*s[5].angle_rad, 0.3);
  EXPECT_EQ(*s[6].mode, filter::Mode::freeze);
  EXPECT_DOUBLE_EQ(*s[6].distance_m, 0.05);
  EXPECT_EQ(s[7].object, "block");
  EXPECT_EQ(s[8].action, Action::release);
  EXPECT_EQ(s[9].action, Action::release);
  EXPECT_EQ(s[10].insert.hole, "hole1");
  EXPECT_DOUBLE_EQ(s[10].insert.depth_m, 0.03);
  EXPECT_DOUBLE_EQ(s[10].insert.clearance_m, 0.0005);
  EXPECT_EQ(s[10].label, "peg in");
  EXPECT_EQ(s[10].where.str(), "plan.yaml:25:7: plan.steps[10]");
}

TEST(PlanLoading, NamesAnUnknownActionKeyWithItsLocation) {
  EXPECT_EQ(load_error("plan:\n  steps:\n    - slid: {direction: [1, 0, 0]}\n"),
            "plan.yaml:3:7: plan.steps[0].slid: unknown key 'slid' (expected one of: move_to, approach, "
            "mode, slide, pivot, push, grasp, release, insert, until, in_mode, speed_m_per_s, "
            "speed_rad_per_s, label)");
}

TEST(PlanLoading, RejectsAStepWithTwoActionsOrNone) {
  EXPECT_EQ(load_error("plan:\n  steps:\n    - {slide: {direction: [1, 0, 0], distance_m: 0.1}, "
                       "release: {}}\n"),
            "plan.yaml:3:7: plan.steps[0]: a step has one action, found both 'slide' and 'release'");
  EXPECT_EQ(load_error("plan:\n  steps:\n    - {label: nothing}\n"),
            "plan.yaml:3:7: plan.steps[0]: a step needs one action (move_to, approach, mode, slide, "
            "pivot, push, grasp, release, insert)");
}

TEST(PlanLoading, RejectsAZeroDirection) {
  EXPECT_EQ(load_error("plan:\n  steps:\n    - approach: {direction: [0, 0, 0]}\n"
                       "      until: {contact_with: table}\n"),
            "plan.yaml:3:29: plan.steps[0].approach.direction: must not be zero");
}

TEST(PlanLoading, RejectsUnknownModeAndContactTypeNames) {
  EXPECT_EQ(load_error("plan:\n  steps:\n    - mode: slip\n"),
            "plan.yaml:3:13: plan.steps[0].mode: unknown mode 'slip' (expected free, free_general, "
            "free_freeze_position, free_freeze_orientation, freeze, slide, pivot, push, push_align)");
  EXPECT_EQ(load_error("plan:\n  steps:\n    - slide: {direction: [1, 0, 0]}\n"
                       "      until: {contact_type: face-face}\n"),
            "plan.yaml:4:29: plan.steps[0].until.contact_type: unknown contact type 'face-face' "
            "(expected vertex/face, face/vertex, edge/face, face/edge, face/face, edge/edge (crossing), "
            "edge/edge (parallel), vertex/edge, edge/vertex, vertex/vertex)");
}

TEST(PlanLoading, RejectsOutOfRangeOperatorParameters) {
  EXPECT_EQ(load_error("plan:\n  operator: {speed_m_per_s: -0.1}\n  steps: [release]\n"),
            "plan.yaml:2:29: plan.operator.speed_m_per_s: expected a value > 0, found -0.1");
  EXPECT_EQ(load_error("plan:\n  operator: {tremor_amplitude_m: .nan}\n  steps: [release]\n"),
            "plan.yaml:2:34: plan.operator.tremor_amplitude_m: expected a finite number, found '.nan'");
  EXPECT_EQ(load_error("plan:\n  operator: {input_rate_hz: 20, tremor_frequency_hz: [8, 12]}\n  steps: [release]\n"),
            "plan.yaml:2:54: plan.operator.tremor_frequency_hz: a tremor band up to 12 Hz needs "
            "input_rate_hz > 24, found 20");
  EXPECT_EQ(load_error("plan:\n  operator: {tremor_frequency_hz: [12, 8]}\n  steps: [release]\n"),
            "plan.yaml:2:35: plan.operator.tremor_frequency_hz: expected 0 < low < high, found [12, 8]");
  EXPECT_EQ(load_error("plan:\n  operator: {speed: 0.1}\n  steps: [release]\n"),
            "plan.yaml:2:14: plan.operator.speed: unknown key 'speed' (expected one of: speed_m_per_s, "
            "speed_rad_per_s, ramp_time_s, input_rate_hz, press_speed_m_per_s, tremor_amplitude_m, "
            "tremor_amplitude_rad, tremor_frequency_hz, seed, timeout_s, position_tolerance_m, "
            "orientation_tolerance_rad)");
}

TEST(PlanLoading, RequiresAGoalOrAContactConditionForEachMotion) {
  EXPECT_EQ(load_error("plan:\n  steps:\n    - slide: {direction: [1, 0, 0]}\n"),
            "plan.yaml:3:14: plan.steps[0].slide: slide needs distance_m or an until contact condition "
            "(contact_with or contact_type)");
  EXPECT_EQ(load_error("plan:\n  steps:\n    - approach: {direction: [0, 0, -1]}\n"),
            "plan.yaml:3:7: plan.steps[0]: approach needs an until contact condition (contact_with or "
            "contact_type)");
  EXPECT_EQ(load_error("plan:\n  steps:\n    - pivot: {axis: [0, 1, 0]}\n"),
            "plan.yaml:3:14: plan.steps[0].pivot: pivot needs angle_rad or an until contact condition "
            "(contact_with or contact_type)");
  EXPECT_EQ(load_error("plan:\n  steps:\n    - move_to: {relative_to: block, pose: {xyz_m: [0, 0, 1]}}\n"),
            "plan.yaml:3:16: plan.steps[0].move_to: needs exactly one of 'pose' or 'relative_to'");
  EXPECT_EQ(load_error("plan:\n  steps:\n    - insert: {hole: h1, clearance_m: 0.001}\n"),
            "plan.yaml:3:15: plan.steps[0].insert.depth_m: missing field");
}

TEST(PlanLoading, RejectsAMissingOrEmptyStepList) {
  EXPECT_EQ(load_error("plan:\n  operator: {seed: 3}\n"), "plan.yaml:2:3: plan.steps: missing field");
  EXPECT_EQ(load_error("plan:\n  steps: []\n"), "plan.yaml:2:10: plan.steps: the plan has no steps");
}

TEST(PlanLoading, RejectsInModeOnActionsThatSetTheMode) {
  EXPECT_EQ(load_error("plan:\n  steps:\n    - slide: {direction: [1, 0, 0], distance_m: 0.1}\n"
                       "      in_mode: pivot\n"),
            "plan.yaml:4:16: plan.steps[0].in_mode: not allowed with slide (the action sets the mode)");
}

TEST(PlanCheck, NamesUnknownObjectsAndFixedGraspsAtTheirField) {
  const world::Scene scene = test::make_scene({});
  const Plan unknown = test::plan_from(
      "plan:\n  steps:\n    - approach: {direction: [0, 0, -1]}\n      until: {contact_with: tabel}\n");
  try {
    check_plan(unknown, scene);
    FAIL() << "no error";
  } catch (const config::Error& e) {
    EXPECT_STREQ(e.what(),
                 "plan.yaml:4:29: plan.steps[0].until.contact_with: unknown object 'tabel' (the scene "
                 "has: table, wall, mo)");
  }
  const Plan fixed = test::plan_from("plan:\n  steps:\n    - grasp: table\n");
  try {
    check_plan(fixed, scene);
    FAIL() << "no error";
  } catch (const config::Error& e) {
    EXPECT_STREQ(e.what(), "plan.yaml:3:14: plan.steps[0].grasp: cannot grasp 'table': it is fixed");
  }
  EXPECT_NO_THROW(check_plan(test::plan_from("plan:\n  steps:\n    - grasp: mo\n"), scene));
}

// The full example of docs/plan_schema.md is a valid plan for its scene.
TEST(PlanSchemaDoc, TheFullExampleLoadsAndChecks) {
  std::ifstream in(std::string(TELEPROG_SOURCE_DIR) + "/docs/plan_schema.md");
  ASSERT_TRUE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::size_t h = doc.find("## Full example");
  ASSERT_NE(h, std::string::npos);
  const std::size_t a = doc.find("```yaml\n", h);
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = doc.find("```", a + 8);
  const std::string yaml = doc.substr(a + 8, b - (a + 8));
  const config::Document d = config::load_string(yaml, "plan_schema.md");
  const world::Scene scene = world::load_scene(d.root()["scene"], ".");
  const Plan p = load_plan(d.root()["plan"]);
  EXPECT_GE(p.steps.size(), 8u);
  EXPECT_NO_THROW(check_plan(p, scene));
}

}  // namespace
}  // namespace teleprog::scripted

namespace teleprog::scripted {
namespace {

TEST(PlanSemantics, SlidesPivotsAndPushesNeedAContactAndRestartFromTheLastApproach) {
  const Plan p = test::plan_from(
      "plan:\n  steps:\n"
      "    - move_to: {pose: {xyz_m: [0, 0, 0.3]}}\n"
      "    - approach: {direction: [0, 0, -1], max_distance_m: 0.1}\n      until: {contact_with: table}\n"
      "    - slide: {direction: [1, 0, 0], distance_m: 0.05}\n"
      "    - pivot: {axis: [0, 1, 0], angle_rad: 0.1}\n"
      "    - move_to: {pose: {xyz_m: [0, 0, 0.3]}}\n");
  EXPECT_FALSE(needs_contact(Action::move_to));
  EXPECT_FALSE(needs_contact(Action::approach));
  EXPECT_TRUE(needs_contact(Action::slide));
  EXPECT_TRUE(needs_contact(Action::pivot));
  EXPECT_TRUE(needs_contact(Action::push));
  EXPECT_EQ(restart_fallback(p, 0), -1);  // nothing before it
  EXPECT_EQ(restart_fallback(p, 1), -1);  // an approach restarts itself
  EXPECT_EQ(restart_fallback(p, 2), 1);
  EXPECT_EQ(restart_fallback(p, 3), 1);   // across the slide, back to the approach
  EXPECT_EQ(restart_fallback(p, 4), 1);
  EXPECT_THROW(restart_fallback(p, 5), std::out_of_range);
  EXPECT_THROW(restart_fallback(p, -1), std::out_of_range);
}

TEST(PlanSemantics, AnInsertStepMayNameItsAxisAndAZeroAxisIsRejectedAtItsField) {
  const Plan p = test::plan_from("plan:\n  steps:\n    - insert: {hole: h, depth_m: 0.01, axis: [0, 0, -2]}\n");
  ASSERT_TRUE(p.steps[0].insert.axis_W.has_value());
  EXPECT_EQ(*p.steps[0].insert.axis_W, Vector3(0, 0, -1));
  EXPECT_FALSE(test::plan_from("plan:\n  steps:\n    - insert: {hole: h, depth_m: 0.01}\n").steps[0].insert.axis_W);
  try {
    test::plan_from("plan:\n  steps:\n    - insert: {hole: h, depth_m: 0.01, axis: [0, 0, 0]}\n");
    FAIL() << "no error";
  } catch (const config::Error& e) {
    EXPECT_NE(std::string(e.what()).find("plan.steps[0].insert.axis: must not be zero"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleprog::scripted
