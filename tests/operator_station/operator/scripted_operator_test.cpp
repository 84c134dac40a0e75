// The scripted operator in closed loop with master::KinestheticLoop and world::World: approach to
// contact, speed and tremor statistics, determinism, a multi-step plan, failures and restarts.
#include "operator_station/operator/scripted_operator.h"
#include "tests/operator_station/operator/operator_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace teleprog::scripted {
namespace {

using test::Rig;
using test::Sample;
using test::SceneOptions;

constexpr double kEps = 1e-4;  // world::WorldParams::epsilon_m: contact at d = epsilon

std::string with_operator(const std::string& op, const std::string& steps) {
  return "plan:\n  operator: {" + op + "}\n  steps:\n" + steps;
}

TEST(ScriptedOperator, FreeApproachToTheTableStopsAtContactAndCompletesTheStep) {
  SceneOptions o;
  o.cube_centre_W = Vector3(0.0, 0.0, 0.11);  // 0.06 m above the table
  Rig rig(test::make_world(o), test::plan_from(with_operator("seed: 3",
                                                             "    - approach: {direction: [0, 0, -1]}\n"
                                                             "      until: {contact_with: table}\n")));
  rig.run(2000);
  ASSERT_TRUE(rig.op.done()) << rig.op.failure();
  EXPECT_FALSE(rig.op.failed());
  // Stopped by the world exactly at the contact envelope (bisection tolerance 1e-7 m).
  EXPECT_NEAR(rig.world->X_WE().translation().z(), 0.05 + 0.1 + kEps, 1e-6);
  EXPECT_EQ(rig.loop->modes().mode(), filter::Mode::freeze);
  ASSERT_FALSE(rig.loop->last_world().contacts.empty());
  EXPECT_EQ(rig.loop->last_world().contacts[0].type, world::ContactType::face_face);
  // Human speed: 0.06 m at 0.05 m/s takes 1.2 s plus half the 0.3 s ramp, plus a reading or two
  // to notice the contact.
  EXPECT_GT(rig.op.time_s(), 1.2);
  EXPECT_LT(rig.op.time_s(), 1.2 + 0.15 + 0.2);
  // The step completed once, at the reading after the contact appeared.
  int completed = 0;
  for (const auto& s : rig.log) completed += s.out.completed_step == 0;
  EXPECT_EQ(completed, 1);
}

// Straight free motion over 0.5 m: the cruise speed, the tremor the hand adds, and the tremor
// left in the achieved path after the pipeline's smoother.
struct LineStats {
  double cruise_speed = 0, perpendicular_rms = 0, total_time = 0;
  Vector3 tremor_rms = Vector3::Zero();
};

LineStats run_line(const std::string& op, const master::LoopParams& p = test::loop_params()) {
  SceneOptions o;
  o.cube_centre_W = Vector3(0.0, 0.0, 0.4);  // far from everything
  const Vector3 start = o.cube_centre_W + Vector3(0, 0, 0.1), goal = start + Vector3(-0.4, 0.3, 0.0);
  Rig rig(test::make_world(o),
          test::plan_from(with_operator(op, "    - move_to: {pose: {xyz_m: [" + std::to_string(goal.x()) + ", " +
                                                std::to_string(goal.y()) + ", " + std::to_string(goal.z()) +
                                                "]}}\n")),
          p);
  rig.run(3000);
  EXPECT_TRUE(rig.op.done()) << rig.op.failure();
  LineStats s;
  s.total_time = rig.op.time_s();
  const Vector3 dir = (goal - start).normalized();
  // Cruise window: 1 s after the start to 1 s before the end (ramps are 0.3 s).
  const Sample* a = nullptr;
  const Sample* b = nullptr;
  double sum_perp = 0, n_perp = 0;
  Vector3 sum_tr = Vector3::Zero();
  double n_tr = 0;
  for (const auto& x : rig.log) {
    if (x.t_s < 1.0 || x.t_s > s.total_time - 1.0) continue;
    if (!a) a = &x;
    b = &x;
    const Vector3 d = x.X_WE.translation() - start;
    sum_perp += (d - d.dot(dir) * dir).squaredNorm();
    ++n_perp;
    sum_tr += x.out.tremor_p_H.cwiseAbs2();
    ++n_tr;
  }
  if (!a || a == b) {
    ADD_FAILURE() << "no cruise window";
    return s;
  }
  s.cruise_speed = (b->X_WE.translation() - a->X_WE.translation()).norm() / (b->t_s - a->t_s);
  s.perpendicular_rms = std::sqrt(sum_perp / n_perp);
  s.tremor_rms = (sum_tr / n_tr).cwiseSqrt();
  return s;
}

TEST(ScriptedOperator, MeanSpeedIsWithinTenPercentOfTheConfiguredSpeedWithTremor) {
  for (double v : {0.05, 0.1}) {
    const LineStats s = run_line("speed_m_per_s: " + std::to_string(v) + ", seed: 11");
    EXPECT_NEAR(s.cruise_speed, v, 0.1 * v) << "v " << v;
    // Whole move: 0.5 m at v plus one ramp time (trapezoid), give or take the tremor.
    EXPECT_NEAR(s.total_time, 0.5 / v + 0.3, 0.1 * (0.5 / v + 0.3)) << "v " << v;
  }
}

TEST(ScriptedOperator, HandTremorHasTheConfiguredRmsAndIsAttenuatedButPresentInThePath) {
  const LineStats s = run_line("speed_m_per_s: 0.05, tremor_amplitude_m: 0.0005, seed: 5");
  for (int i = 0; i < 3; ++i) {
    // ~9 s of readings at 30 Hz: the rms of a sum of 8 sinusoids over that window is within 20 %.
    EXPECT_NEAR(s.tremor_rms[i], 5e-4, 0.2 * 5e-4) << "axis " << i;
  }
  // The 50 ms smoother attenuates 8-12 Hz to about a third; the closed loop re-aims at the goal
  // but does not pull back sideways, so the path keeps roughly that much tremor (2 axes).
  EXPECT_GT(s.perpendicular_rms, 0.05 * 5e-4);
  EXPECT_LT(s.perpendicular_rms, 1.0 * 5e-4);
}

TEST(ScriptedOperator, WithoutTremorThePathIsStraightAndTheCruiseSpeedExact) {
  const LineStats s = run_line("speed_m_per_s: 0.05, tremor_amplitude_m: 0");
  // The operator inverts deadband, gain and smoother exactly: only rounding remains.
  EXPECT_NEAR(s.cruise_speed, 0.05, 1e-9);
  EXPECT_LT(s.perpendicular_rms, 1e-9);
}

TEST(ScriptedOperator, KeepsTheIntendedSpeedThroughScalingHandleRotationAndASlowerInputRate) {
  master::LoopParams p = test::loop_params();
  p.period_s = 1.0 / 60.0;
  p.scaling.translation_scale = 2.0;
  p.scaling.R_EH = geometry::rpy_to_matrix(Vector3(0.3, -0.2, 1.0));
  p.input.max_speed_m_per_s = 0.05;  // hand speed 0.025 m/s for 0.05 m/s at the slave
  // 20 Hz readings held for 3 loop cycles each; tremor band below the 10 Hz Nyquist limit.
  const LineStats s = run_line("speed_m_per_s: 0.05, input_rate_hz: 20, tremor_frequency_hz: [6, 9], seed: 2", p);
  EXPECT_NEAR(s.cruise_speed, 0.05, 0.1 * 0.05);
}

TEST(ScriptedOperator, TurnsAtTheConfiguredAngularSpeed) {
  SceneOptions o;
  o.cube_centre_W = Vector3(0.0, 0.0, 0.4);
  Rig rig(test::make_world(o), test::plan_from(with_operator(
                                   "speed_rad_per_s: 0.3, seed: 4",
                                   "    - move_to: {pose: {xyz_m: [0, 0, 0.5], rpy_rad: [0, 0, 1.2]}}\n")));
  rig.run(2000);
  ASSERT_TRUE(rig.op.done()) << rig.op.failure();
  EXPECT_LT(geometry::rotation_angle(rig.world->X_WE(), geometry::make_pose_rpy(Vector3(0, 0, 0.5), Vector3(0, 0, 1.2))),
            1e-2);  // the default orientation tolerance
  // Cruise: 1.2 rad at 0.3 rad/s is 4 s; measure between 1 s and 3 s.
  double yaw1 = 0, yaw3 = 0;
  for (const auto& x : rig.log) {
    const double yaw = geometry::matrix_to_rpy(x.X_WE.linear()).z();
    if (std::abs(x.t_s - 1.0) < 1e-6) yaw1 = yaw;
    if (std::abs(x.t_s - 3.0) < 1e-6) yaw3 = yaw;
  }
  EXPECT_NEAR((yaw3 - yaw1) / 2.0, 0.3, 0.03);
}

TEST(ScriptedOperator, IsDeterministicForASeed) {
  const std::string plan = with_operator("seed: 21",
                                         "    - approach: {direction: [0, 0, -1]}\n"
                                         "      until: {contact_with: table}\n"
                                         "    - slide: {direction: [1, 0, 0]}\n"
                                         "      until: {contact_with: wall}\n");
  auto run = [&](const std::string& p) {
    Rig rig(test::make_world({}), test::plan_from(p));
    rig.run(3000);
    EXPECT_TRUE(rig.op.done()) << rig.op.failure();
    return rig.log;
  };
  const auto a = run(plan), b = run(plan);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].out.input.handle.wrench_H.f, b[k].out.input.handle.wrench_H.f) << "cycle " << k;
    ASSERT_EQ(a[k].out.input.handle.wrench_H.tau, b[k].out.input.handle.wrench_H.tau) << "cycle " << k;
    ASSERT_TRUE(a[k].X_WE.isApprox(b[k].X_WE, 0.0)) << "cycle " << k;
  }
  std::string other = plan;
  other.replace(other.find("seed: 21"), 8, "seed: 22");
  const auto c = run(other);
  double diff = 0;
  for (std::size_t k = 0; k < std::min(a.size(), c.size()); ++k) {
    diff = std::max(diff, (a[k].out.input.handle.wrench_H.f - c[k].out.input.handle.wrench_H.f).norm());
  }
  EXPECT_GT(diff, 0.01);  // newtons: the tremor differs
}

TEST(ScriptedOperator, ApproachSlideUntilTheWallAndReleaseRunsToCompletion) {
  Rig rig(test::make_world({}), test::plan_from(with_operator("seed: 8",
                                                              "    - approach: {direction: [0, 0, -1]}\n"
                                                              "      until: {contact_with: table}\n"
                                                              "    - slide: {direction: [1, 0, 0]}\n"
                                                              "      until: {contact_with: wall}\n"
                                                              "    - release\n")));
  rig.run(5000);
  ASSERT_TRUE(rig.op.done()) << rig.op.failure();
  EXPECT_TRUE(rig.world->held().empty());
  const Pose X_WO = rig.world->body_pose(rig.world->find_body("mo"));
  // The cube rests on the table against the wall, both at the contact envelope (1e-6: the
  // world's bisection and realignment tolerances).
  EXPECT_NEAR(X_WO.translation().x(), 0.30 - 0.05 - kEps, 1e-6);
  EXPECT_NEAR(X_WO.translation().z(), 0.05 + kEps, 1e-6);
  // The slide kept the table contact despite the tremor (the hand presses into it): from the
  // first slide cycle until the wall contact froze the motion, the mode stayed slide.
  std::size_t first_slide = rig.log.size(), slide_done = rig.log.size();
  for (std::size_t k = 0; k < rig.log.size(); ++k) {
    if (first_slide == rig.log.size() && rig.log[k].mode == filter::Mode::slide) first_slide = k;
    if (rig.log[k].out.completed_step == 1) slide_done = k;
  }
  ASSERT_LT(first_slide, slide_done);
  int not_sliding = 0;
  for (std::size_t k = first_slide; k < slide_done; ++k) {
    const auto& s = rig.log[k];
    if (s.mode != filter::Mode::slide) {
      ++not_sliding;
      continue;
    }
    EXPECT_GE(s.constraints, 1u);
    EXPECT_NEAR(s.X_WE.translation().z(), 0.05 + 0.1 + kEps, 1e-6);
  }
  EXPECT_LE(not_sliding, 1);  // the wall contact, seen at the next reading
  EXPECT_GT(slide_done - first_slide, 100u);  // ~0.25 m at 0.05 m/s = 5 s = 150 cycles
  bool selected = false;
  for (const auto& e : rig.log[first_slide].out.input.events) {
    selected = selected || (e.kind == master::OperatorEventKind::select_mode && rig.log[first_slide].out.events_step == 1 &&
                            e.mode == filter::Mode::slide);
  }
  EXPECT_TRUE(selected);  // the slide step selected slide mode at its start
  // Completion order: 0, 1, 2 once each.
  std::vector<int> completed;
  for (const auto& s : rig.log) {
    if (s.out.completed_step >= 0) completed.push_back(s.out.completed_step);
  }
  EXPECT_EQ(completed, (std::vector<int>{0, 1, 2}));
}

TEST(ScriptedOperator, ASlideFrozenByARenewedContactSelectsSlideAgain) {
  // Without pressing, this seed's tremor lifts the cube off the table (a decisive pull beyond the
  // surface tension) and puts it back: the new contact freezes the motion, and the operator
  // selects slide again, so the slide still reaches the wall.
  Rig rig(test::make_world({}), test::plan_from(with_operator("seed: 8, press_speed_m_per_s: 0",
                                                              "    - approach: {direction: [0, 0, -1]}\n"
                                                              "      until: {contact_with: table}\n"
                                                              "    - slide: {direction: [1, 0, 0]}\n"
                                                              "      until: {contact_with: wall}\n")));
  rig.run(5000);
  ASSERT_TRUE(rig.op.done()) << rig.op.failure();
  int selections = 0;
  for (const auto& s : rig.log) {
    for (const auto& e : s.out.input.events) {
      selections += e.kind == master::OperatorEventKind::select_mode && s.out.events_step == 1;
    }
  }
  EXPECT_GE(selections, 2);
  EXPECT_NEAR(rig.world->body_pose(rig.world->find_body("mo")).translation().x(), 0.30 - 0.05 - kEps, 1e-6);
}

TEST(ScriptedOperator, ReleaseAndGraspEmitTheirEventsAndCompleteWhenObserved) {
  Rig rig(test::make_world({}), test::plan_from(with_operator("tremor_amplitude_m: 0",
                                                              "    - release\n    - grasp: mo\n")));
  rig.cycle();
  ASSERT_EQ(rig.log.back().out.input.events.size(), 1u);
  EXPECT_EQ(rig.log.back().out.input.events[0].kind, master::OperatorEventKind::release);
  EXPECT_TRUE(rig.world->held().empty());
  rig.cycle();  // release observed: complete, grasp starts
  EXPECT_EQ(rig.log.back().out.completed_step, 0);
  ASSERT_EQ(rig.log.back().out.input.events.size(), 1u);
  EXPECT_EQ(rig.log.back().out.input.events[0].kind, master::OperatorEventKind::grasp);
  EXPECT_EQ(rig.log.back().out.input.events[0].object, "mo");
  EXPECT_EQ(rig.world->held(), "mo");
  rig.cycle();
  EXPECT_TRUE(rig.op.done());
}

TEST(ScriptedOperator, MovesTheHeldObjectToAPoseRelativeToANamedObject) {
  SceneOptions o;
  o.cube_centre_W = Vector3(0.0, 0.0, 0.3);
  Rig rig(test::make_world(o), test::plan_from(with_operator(
                                   "tremor_amplitude_m: 0",
                                   "    - move_to: {relative_to: wall, offset_m: [-0.2, 0.1, 0.0], "
                                   "rpy_rad: [0, 0, 0.4], frame: held}\n"
                                   "      until: {pose_reached: {position_m: 0.0001, orientation_rad: 0.001}}\n"
                                   "    - insert: {hole: h1, depth_m: 0.02}\n")));
  rig.run(3000);
  ASSERT_TRUE(rig.op.done()) << rig.op.failure();
  // The wall's origin is at (0.35, 0, 0.3): the cube's centre goes 0.2 m in front of it.
  const Pose X_WO = rig.world->body_pose(rig.world->find_body("mo"));
  EXPECT_LT((X_WO.translation() - Vector3(0.15, 0.1, 0.3)).norm(), 1e-4);  // the step's tolerance
  EXPECT_LT(geometry::rotation_angle(X_WO, geometry::make_pose_rpy(Vector3::Zero(), Vector3(0, 0, 0.4))), 1e-3);
  // The insert step hands its request to the caller and completes at the next reading.
  bool insert = false;
  for (const auto& s : rig.log) {
    for (const auto& e : s.out.input.events) {
      if (e.kind == master::OperatorEventKind::insert) {
        insert = true;
        EXPECT_EQ(e.insert.hole, "h1");
        EXPECT_DOUBLE_EQ(e.insert.depth_m, 0.02);
        EXPECT_EQ(s.out.events_step, 1);
      }
    }
  }
  EXPECT_TRUE(insert);
}

TEST(ScriptedOperator, PivotsAboutTheContactEdgeUntilFaceFace) {
  SceneOptions o;
  o.cube_centre_W = Vector3(0.0, 0.0, 0.2);
  Rig rig(test::make_world(o), test::plan_from(with_operator(
                                   "tremor_amplitude_m: 0",
                                   "    - move_to: {pose: {xyz_m: [0, 0, 0.3], rpy_rad: [0, 0.2, 0]}}\n"
                                   "    - approach: {direction: [0, 0, -1]}\n"
                                   "      until: {contact_with: table}\n"
                                   "    - pivot: {axis: [0, -1, 0]}\n"
                                   "      until: {contact_type: face/face, timeout_s: 5}\n")));
  rig.run(3000);
  ASSERT_TRUE(rig.op.done()) << rig.op.failure();
  const auto& contacts = rig.loop->last_world().contacts;
  ASSERT_FALSE(contacts.empty());
  EXPECT_EQ(contacts[0].type, world::ContactType::face_face);
  // Tilted 0.2 rad, the cube first touched with an edge; turned about it onto its face (the
  // world's realignment removes what is left within its 1e-2 rad upgrade tolerance).
  EXPECT_LT(geometry::rotation_angle(rig.world->X_WE(), Pose::Identity()), 1e-6);
  EXPECT_NEAR(rig.world->X_WE().translation().z(), 0.05 + 0.1 + kEps, 1e-6);
  // The wrist moved rigidly about the edge: it went down and back by |p| (sin 0.2) with the edge
  // fixed, not just turned in place.
  EXPECT_LT(rig.world->X_WE().translation().x(), -0.01);
}

TEST(ScriptedOperator, AModeThatCannotBeEnteredFailsTheStepOnTimeoutWithItsLocation) {
  Rig rig(test::make_world({}), test::plan_from("plan:\n  steps:\n    - mode: slide\n      until: {timeout_s: 0.5}\n"));
  rig.run(100);
  ASSERT_TRUE(rig.op.failed());
  EXPECT_EQ(rig.op.current_step(), 0);
  // Slide needs a contact: the controller refuses it in free space.
  EXPECT_EQ(rig.op.failure(),
            "plan step 0 (mode at plan.yaml:3): timeout after 0.5 s: mode is free_general, wanted slide");
  EXPECT_NEAR(rig.op.time_s(), 0.5, 2.0 / 30);
  // Once failed the hand is off the handle.
  rig.cycle();
  EXPECT_EQ(rig.log.back().out.input.handle.wrench_H.f, Vector3::Zero());
}

TEST(ScriptedOperator, RestartStepReRunsAFailedApproachAgainstTheUpdatedModel) {
  // The model's table is 0.05 m below the cube; the plan expects contact within 0.03 m.
  SceneOptions o;
  o.cube_centre_W = Vector3(0.05, 0.0, 0.10);
  const std::string plan = with_operator("seed: 13",
                                         "    - move_to: {pose: {xyz_m: [0, 0, 0.2]}}\n"
                                         "    - approach: {direction: [0, 0, -1], max_distance_m: 0.03}\n"
                                         "      until: {contact_with: table}\n"
                                         "    - release\n");
  Rig rig(test::make_world(o), test::plan_from(plan));
  rig.run(3000);
  ASSERT_TRUE(rig.op.failed());
  EXPECT_EQ(rig.op.current_step(), 1);
  EXPECT_NE(rig.op.failure().find("plan step 1 (approach at plan.yaml:5): no contact with 'table' within "
                                  "max_distance_m 0.03 (travelled 0.03"),
            std::string::npos)
      << rig.op.failure();
  const double z_failed = rig.world->X_WE().translation().z();

  // restart_step(0) re-runs the move_to (back up to z = 0.2), then the same approach fails again.
  rig.op.restart_step(0);
  EXPECT_FALSE(rig.op.failed());
  const std::size_t before = rig.log.size();
  rig.run(3000);
  ASSERT_TRUE(rig.op.failed());
  bool move_completed = false;
  double z_max = 0;
  for (std::size_t k = before; k < rig.log.size(); ++k) {
    move_completed = move_completed || rig.log[k].out.completed_step == 0;
    z_max = std::max(z_max, rig.log[k].X_WE.translation().z());
  }
  EXPECT_TRUE(move_completed);
  EXPECT_NEAR(z_max, 0.2, 1e-3);  // the pose tolerance
  EXPECT_NEAR(rig.world->X_WE().translation().z(), z_failed, 2e-3);  // same failure point (tremor)

  // The model is updated (the table is 0.01 m higher than modelled) and the wrist stays where it
  // is: re-approaching the failed step now finds the table within 0.03 m.
  SceneOptions updated;
  updated.table_top_m = 0.01;
  updated.cube_centre_W = rig.world->X_WE().translation() - Vector3(0, 0, 0.1);
  rig.replace_world(test::make_world(updated));
  rig.op.restart_step(1);
  rig.run(3000);
  ASSERT_TRUE(rig.op.done()) << rig.op.failure();
  EXPECT_NEAR(rig.world->body_pose(rig.world->find_body("mo")).translation().z(), 0.01 + 0.05 + kEps, 1e-6);
  EXPECT_THROW(rig.op.restart_step(3), std::out_of_range);
}

TEST(ScriptedOperator, HoldStopsTheHandUntilRestart) {
  SceneOptions o;
  o.cube_centre_W = Vector3(0.0, 0.0, 0.4);
  Rig rig(test::make_world(o),
          test::plan_from(with_operator("seed: 1", "    - move_to: {pose: {xyz_m: [0.2, 0, 0.5]}}\n")));
  for (int k = 0; k < 30; ++k) rig.cycle();
  rig.op.hold();
  for (int k = 0; k < 30; ++k) rig.cycle();  // the smoother decays within a few cycles
  const Vector3 p = rig.world->X_WE().translation();
  for (int k = 0; k < 30; ++k) {
    rig.cycle();
    EXPECT_EQ(rig.log.back().out.input.handle.wrench_H.f, Vector3::Zero());
  }
  // 50 ms smoother, 2 s after letting go: residual motion below a micrometre.
  EXPECT_LT((rig.world->X_WE().translation() - p).norm(), 1e-6);
  rig.op.restart_step(0);
  rig.run(2000);
  EXPECT_TRUE(rig.op.done()) << rig.op.failure();
  EXPECT_NEAR(rig.world->X_WE().translation().x(), 0.2, 1e-3);
}

TEST(ScriptedOperator, RejectsSpeedsTheInputPipelineCannotPass) {
  master::LoopParams p = test::loop_params();
  p.input.max_speed_m_per_s = 0.04;
  EXPECT_THROW(ScriptedOperator(test::plan_from(with_operator("speed_m_per_s: 0.05", "    - release\n")), p),
               std::invalid_argument);
  p = test::loop_params();
  EXPECT_THROW(ScriptedOperator(test::plan_from(with_operator("input_rate_hz: 60, tremor_amplitude_m: 0", "    - release\n")), p),
               std::invalid_argument);  // faster than the 30 Hz loop
}

}  // namespace
}  // namespace teleprog::scripted
