// The Cartesian station loop: backdriving keeps master-slave correspondence in contact, the
// rendered force opposes the rejected motion, reindexing decouples the display.
#include "operator_station/master/station_loop.h"
#include "tests/operator_station/master/station_scene.h"

#include <gtest/gtest.h>

namespace teleprog::master {
namespace {

using station_test::CornerSceneOptions;
using station_test::make_corner_world;

HandleSample push(const Vector3& f_H, std::uint32_t buttons = 0) {
  HandleSample s;
  s.wrench_H.f = f_H;
  s.buttons = buttons;
  return s;
}

LoopParams loop_params(double scale) {
  LoopParams p;
  p.period_s = 0.001;
  p.input.smoothing_time_constant_s = 0.0;
  p.scaling.translation_scale = scale;
  p.device.half_extents_m = Vector3(0.5, 0.5, 0.5);
  p.clutch_button_mask = 1;
  return p;
}

// X_E0^-1 X_E == S(X_M0^-1 X_M) with S[R, p] = [R, s p] (R_EH = I, X_MH = I).
void expect_correspondence(const Pose& M0, const Pose& M, const Pose& E0, const Pose& E, double s) {
  const Pose m = M0.inverse() * M, e = E0.inverse() * E;
  // Accumulated over a few thousand steps of double rounding: 1e-9 m / rad.
  EXPECT_NEAR((e.translation() - s * m.translation()).norm(), 0, 1e-9);
  EXPECT_NEAR((e.linear() - m.linear()).norm(), 0, 1e-9);
}

TEST(KinestheticLoop, BackdrivingKeepsCorrespondenceThroughContactAndSliding) {
  CornerSceneOptions o;
  o.box_center_W = Vector3(0.1, 0, 0.07);
  world::World w = make_corner_world(o);
  const double s = 2.0;
  KinestheticLoop loop(w, loop_params(s));
  const Pose M0 = loop.device().X_BM(), E0 = w.X_WE();
  int k = 0;
  for (; k < 3000 && loop.last_world().constraints.empty(); ++k) loop.step(push(Vector3(0, 0, -5.5)));
  ASSERT_FALSE(loop.last_world().constraints.empty());
  EXPECT_EQ(loop.modes().mode(), filter::Mode::freeze);
  expect_correspondence(M0, loop.device().X_BM(), E0, w.X_WE(), s);
  // Frozen: pushing on does not move the master either (it follows the slave).
  const Pose M_frozen = loop.device().X_BM();
  const LoopStep& frozen = loop.step(push(Vector3(3, 0, -5.5)));
  EXPECT_TRUE(loop.device().X_BM().isApprox(M_frozen, 1e-15));
  // The operator feels the whole commanded motion as resistance: f = k (proxy - commanded).
  EXPECT_GT(frozen.rendered_B.f.z(), 0.0);
  EXPECT_LT(frozen.rendered_B.f.x(), 0.0);
  loop.modes().select(filter::Mode::slide);
  for (int j = 0; j < 500; ++j) {
    const LoopStep& st = loop.step(push(Vector3(3, 1, -5.5)));
    // Sliding on the table: the pushing-down component is rejected and rendered upwards.
    if (j > 0) {
      EXPECT_GT(st.rendered_B.f.z(), 0.0);
    }
    EXPECT_NEAR(st.rendered_B.f.x(), 0.0, 1e-9);
  }
  EXPECT_GT((w.X_WE().translation() - E0.translation()).x(), 0.01);
  expect_correspondence(M0, loop.device().X_BM(), E0, w.X_WE(), s);
}

TEST(KinestheticLoop, ManualClutchMovesTheMasterOnlyAndCorrespondenceResumesFromThere) {
  world::World w = make_corner_world({});
  KinestheticLoop loop(w, loop_params(1.0));
  const Pose E_before = w.X_WE();
  for (int j = 0; j < 200; ++j) loop.step(push(Vector3(-3, 0, 0), 1));  // clutched
  EXPECT_TRUE(w.X_WE().isApprox(E_before, 1e-15));
  EXPECT_LT(loop.device().X_BM().translation().x(), -1e-3);
  const Pose M1 = loop.device().X_BM(), E1 = w.X_WE();
  for (int j = 0; j < 200; ++j) loop.step(push(Vector3(0, 3, 0)));  // released
  expect_correspondence(M1, loop.device().X_BM(), E1, w.X_WE(), 1.0);
  EXPECT_GT(w.X_WE().translation().y() - E1.translation().y(), 1e-3);
}

TEST(KinestheticLoop, AutomaticReindexingReturnsHomeWithoutMovingTheSlave) {
  world::World w = make_corner_world({});
  LoopParams p = loop_params(1.0);
  p.device.scheme = ReindexScheme::automatic;
  p.device.half_extents_m = Vector3(0.02, 0.02, 0.02);
  KinestheticLoop loop(w, p);
  bool alert = false;
  for (int j = 0; j < 5000 && !alert; ++j) alert = loop.step(push(Vector3(0, -10, 0))).device.alert;
  ASSERT_TRUE(alert);
  const Pose E_alert = w.X_WE();
  bool resumed = false;
  for (int j = 0; j < 5000 && !resumed; ++j) {
    const LoopStep& st = loop.step(push(Vector3(0, -10, 0)));
    resumed = st.device.resumed;
    EXPECT_TRUE(st.commanded_E.is_zero());  // input ignored while returning
  }
  ASSERT_TRUE(resumed);
  EXPECT_TRUE(w.X_WE().isApprox(E_alert, 1e-15));
  EXPECT_TRUE(loop.device().X_BM().isApprox(p.device.X_BM_home, 1e-12));
}

// Accepts every motion until E passes x_limit_m, then refuses like an arm at its reach.
class FenceGuard final : public MotionGuard {
 public:
  explicit FenceGuard(double x_limit_m, bool collision) : x_limit_m_(x_limit_m), collision_(collision) {}
  GuardVerdict follow(const Pose& X_WE) override {
    ++calls;
    GuardVerdict v;
    if (X_WE.translation().x() <= x_limit_m_) return v;
    v.accepted = false;
    v.collision = collision_;
    if (collision_) v.object_1 = "puma.link3", v.object_2 = "wall";
    v.message = "fence";
    return v;
  }
  int calls = 0;

 private:
  double x_limit_m_;
  bool collision_;
};

TEST(KinestheticLoop, AMotionTheGuardRefusesIsUndoneFreezesTheMasterAndNamesThePair) {
  for (const bool collision : {false, true}) {
    world::World w = make_corner_world({});
    KinestheticLoop loop(w, loop_params(1.0));
    const double x0 = w.X_WE().translation().x();
    FenceGuard fence(x0 + 0.01, collision);
    loop.set_guard(&fence);
    const LoopStep* st = nullptr;
    Pose E_before = w.X_WE(), M_before = loop.device().X_BM();
    int j = 0;
    for (; j < 3000; ++j) {
      E_before = w.X_WE();
      M_before = loop.device().X_BM();
      st = &loop.step(push(Vector3(3, 0, 0)));
      if (!st->guard.accepted) break;
    }
    ASSERT_LT(j, 3000);
    EXPECT_EQ(fence.calls, j + 1);
    EXPECT_EQ(st->guard.message, "fence");
    // Nothing moved: the world is back where the cycle started, the master was not backdriven.
    EXPECT_TRUE(w.X_WE().isApprox(E_before, 1e-15));
    EXPECT_TRUE(loop.device().X_BM().isApprox(M_before, 1e-15));
    EXPECT_TRUE(st->achieved_E.is_zero());
    const world::StepResult& r = loop.last_world();
    EXPECT_EQ(r.status, collision ? world::StepStatus::refused_unwanted_collision : world::StepStatus::refused_kinematics);
    EXPECT_EQ(st->world_status, r.status);
    EXPECT_EQ(r.fraction, 0.0);
    EXPECT_EQ(r.blocking_1, collision ? "puma.link3" : "");
    EXPECT_EQ(r.blocking_2, collision ? "wall" : "");
    // The operator feels the refused motion as resistance.
    EXPECT_LT(st->rendered_B.f.x(), 0.0);
    // Backing off is followed again.
    bool back = false;
    for (int k = 0; k < 100 && !back; ++k) back = loop.step(push(Vector3(-3, 0, 0))).guard.accepted;
    EXPECT_TRUE(back);
    EXPECT_LT(w.X_WE().translation().x(), x0 + 0.01);
  }
}

TEST(LoopParams, RejectsANonPositivePeriodNamingTheField) {
  world::World w = make_corner_world({});
  LoopParams p;
  p.period_s = 0;
  try {
    KinestheticLoop loop(w, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("period_s"), std::string::npos);
  }
}

}  // namespace
}  // namespace teleprog::master
