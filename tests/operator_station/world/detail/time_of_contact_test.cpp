// Time of contact along screw motions (seed Eq. 8-9): exact for translations, the first crossing
// of the exact gap for turning frames, the start when already at contact and closing in, the
// interval's end when the gap does not close, no model below the threshold.
#include "operator_station/world/detail/time_of_contact.h"

#include <gtest/gtest.h>

#include <cmath>

namespace teleprog::world::detail {
namespace {

using geometry::Pose;
using geometry::Vector3;

constexpr double kEps = 1e-4;
constexpr TocTolerances kTol{1e-9, 1e-7};  // the World's penetration and contact tolerances

// A frame moving from X0 along the twist xi (X1 = X0 exp(xi)), owning its poses.
struct Motion {
  Pose X0 = Pose::Identity(), X1 = Pose::Identity();
  Twist xi;
  Motion(const Pose& start, const Twist& twist) : X0(start), X1(start * exp_se3(twist, 1.0)), xi(twist) {}
  ScrewPath path() const { return {&X0, &X1, &xi}; }
};

Twist translation(const Vector3& v) {
  Twist t;
  t.v = v;
  return t;
}

TEST(TimeOfContact, APureTranslationGivesTheEq9FractionExactly) {
  // A point 0.1 m above a fixed one moving 0.2 m down: t = -(d - eps) / delta_d.
  const Motion m(Pose::Identity(), translation({0, 0, -0.2}));
  const ScrewPath A = m.path();
  const TimeOfContact t = time_of_contact(A, nullptr, {{0, 0, 0.1}, {0, 0, 0}, 0.1}, 0.0, kEps, 0.0, 1.0, kTol);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.s, (0.1 - kEps) / 0.2, 1e-15);
  EXPECT_GE(0.1 - 0.2 * t.s, kEps - 1e-15);  // never past the threshold
}

TEST(TimeOfContact, TwoMovingPointsClosingFromBothSidesMeetAtTheSumOfTheirSpeeds) {
  const Motion a(Pose::Identity(), translation({0.05, 0, 0}));
  const Motion b(Pose::Identity(), translation({-0.05, 0, 0}));
  const ScrewPath A = a.path(), B = b.path();
  const TimeOfContact t = time_of_contact(A, &B, {{0, 0, 0}, {0.02, 0, 0}, 0.02}, 0.0, kEps, 0.0, 1.0, kTol);
  ASSERT_TRUE(t.valid);
  EXPECT_NEAR(t.s, (0.02 - kEps) / 0.1, 1e-14);
}

TEST(TimeOfContact, ATurningFrameStopsAtTheFirstCrossingOfTheExactGap) {
  // A point at (0.1, 0, 0.05) on a frame turning 0.6 rad about y through the origin, above a
  // fixed point on the x axis: its height 0.05 cos(a) - 0.1 sin(a) reaches eps first at
  // a = atan2(0.05, 0.1) - asin(eps / |(0.1, 0.05)|) (then it would go on below).
  Twist turn;
  turn.omega = Vector3(0, 0.6, 0);
  const Motion m(Pose::Identity(), turn);
  const ScrewPath A = m.path();
  const Vector3 p(0.1, 0, 0.05), q(0.1, 0, 0);
  const TimeOfContact t = time_of_contact(A, nullptr, {p, q, 0.05}, 0.0, kEps, 0.0, 1.0, kTol);
  ASSERT_TRUE(t.valid);
  const double r = std::hypot(0.1, 0.05);
  const double angle = std::atan2(0.05, 0.1) - std::asin(kEps / r);
  EXPECT_NEAR(t.s, angle / 0.6, 1e-12);
  EXPECT_GE(0.05 * std::cos(0.6 * t.s) - 0.1 * std::sin(0.6 * t.s), kEps - 1e-12);
}

TEST(TimeOfContact, AtContactAndClosingInTheAnswerIsTheStart) {
  const Motion m(Pose::Identity(), translation({0, 0, -0.01}));
  const ScrewPath A = m.path();
  const TimeOfContact t = time_of_contact(A, nullptr, {{0, 0, kEps}, {0, 0, 0}, kEps}, 0.3, kEps, 0.3, 1.0, kTol);
  ASSERT_TRUE(t.valid);
  EXPECT_EQ(t.s, 0.3);
}

TEST(TimeOfContact, AGapThatDoesNotCloseGivesTheIntervalsEnd) {
  const Motion m(Pose::Identity(), translation({0.05, 0, 0.01}));  // sliding and lifting off
  const ScrewPath A = m.path();
  const TimeOfContact t = time_of_contact(A, nullptr, {{0, 0, kEps}, {0, 0, 0}, kEps}, 0.0, kEps, 0.0, 0.7, kTol);
  ASSERT_TRUE(t.valid);
  EXPECT_EQ(t.s, 0.7);
}

TEST(TimeOfContact, APointAlreadyBelowTheThresholdGivesNoModel) {
  const Motion m(Pose::Identity(), translation({0, 0, -0.01}));
  const ScrewPath A = m.path();
  EXPECT_FALSE(time_of_contact(A, nullptr, {{0, 0, 0.5 * kEps}, {0, 0, 0}, 0.5 * kEps}, 0.0, kEps, 0.0, 1.0, kTol).valid);
  EXPECT_FALSE(time_of_contact(A, nullptr, {{0, 0, 0}, {0, 0, 0}, 0.0}, 0.0, kEps, 0.0, 1.0, kTol).valid);
}

TEST(FirstCrossing, OfAGapCrossingTwiceTheFirstCrossingIsFound) {
  // cos(10 s) crosses 0 at pi/20 and 3 pi/20 in [0, 1]: the samples at 1/8 bracket the first.
  const double kPi = std::acos(-1.0);
  auto h = [](double s) { return std::cos(10 * s); };
  const double s = first_crossing(h, 0.0, 1.0, h(0.0), 0.0);
  EXPECT_NEAR(s, kPi / 20, 1e-14);
  EXPECT_GE(h(s), 0.0);  // on the feasible side
}

TEST(FirstCrossing, WithoutASampleBelowTheToleranceTheAnswerIsTheEnd) {
  auto h = [](double s) { return 0.5 - s * (1 - s); };  // >= 0.25
  EXPECT_EQ(first_crossing(h, 0.0, 1.0, h(0.0), 1e-9), 1.0);
}

}  // namespace
}  // namespace teleprog::world::detail
