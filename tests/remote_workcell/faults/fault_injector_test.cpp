// The fault injector alone: which motions draw, how often they fail, what each kind does to a
// primitive's report. The workcell's use of it is in tests/remote_workcell/app.
#include "remote_workcell/faults/fault_injector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace teleprog::faults {
namespace {

using control::PrimitiveKind;
using control::Termination;
using scenario::FaultKind;

scenario::FaultParams params(double p, std::vector<FaultKind> kinds, std::uint64_t seed = 1) {
  scenario::FaultParams f;
  f.probability = p;
  f.kinds = std::move(kinds);
  f.seed = seed;
  return f;
}

control::Report completed() {
  control::Report r;
  r.termination = Termination::kCompleted;
  r.message = "displacement reached";
  return r;
}

/// Runs `motions` motions of 1 s planned time through the injector: how many failed.
int failures(FaultInjector& injector, int motions) {
  int failed = 0;
  for (int i = 0; i < motions; ++i) {
    injector.on_start(PrimitiveKind::kMove, false);
    bool tripped = false;
    for (double t = 0; t <= 1.0 && !tripped; t += 0.001) tripped = injector.trip_due(t, 1.0).has_value();
    control::Report r = completed();
    if (!tripped) injector.on_finish(r);
    failed += tripped || !control::succeeded(r.termination);
  }
  return failed;
}

TEST(FaultInjector, WithoutAProbabilityNothingIsInjected) {
  FaultInjector injector(scenario::FaultParams{});
  EXPECT_FALSE(injector.enabled());
  EXPECT_EQ(failures(injector, 200), 0);
  EXPECT_EQ(injector.candidates(), 0u);
}

TEST(FaultInjector, MotionsFailAtTheGivenProbability) {
  FaultInjector injector(params(0.1, {FaultKind::kGuardNotMet, FaultKind::kUnexpectedContact}, 7));
  const int n = 10000;
  const int failed = failures(injector, n);
  // Binomial(10000, 0.1): standard deviation 30; 5 sigma keeps the seeded test far from chance.
  EXPECT_NEAR(failed, 1000, 150);
  EXPECT_EQ(injector.injected(), static_cast<std::uint64_t>(failed));
  EXPECT_EQ(injector.candidates(), static_cast<std::uint64_t>(n));
}

TEST(FaultInjector, TheSameSeedGivesTheSameFaults) {
  FaultInjector a(params(0.2, {FaultKind::kGuardNotMet, FaultKind::kUnexpectedContact}, 3));
  FaultInjector b(params(0.2, {FaultKind::kGuardNotMet, FaultKind::kUnexpectedContact}, 3));
  FaultInjector c(params(0.2, {FaultKind::kGuardNotMet, FaultKind::kUnexpectedContact}, 4));
  std::string fa, fb, fc;
  for (int i = 0; i < 200; ++i) {
    fa += std::to_string(failures(a, 1));
    fb += std::to_string(failures(b, 1));
    fc += std::to_string(failures(c, 1));
  }
  EXPECT_EQ(fa, fb);
  EXPECT_NE(fa, fc);
}

TEST(FaultInjector, AGuardNotMetTurnsTheMotionsSuccessIntoTheFailureAtItsEnd) {
  FaultInjector injector(params(0.999, {FaultKind::kGuardNotMet}));
  injector.on_start(PrimitiveKind::kSlide, false);
  EXPECT_FALSE(injector.trip_due(10.0, 1.0).has_value()) << "it never stops the motion";
  control::Report r = completed();
  injector.on_finish(r);
  EXPECT_EQ(r.termination, Termination::kGuardNotMet);
  EXPECT_NE(r.message.find("injected fault"), std::string::npos);
}

TEST(FaultInjector, AnUnexpectedContactStopsTheMotionOnceInTheMiddleOfItsPlan) {
  FaultInjector injector(params(0.999, {FaultKind::kUnexpectedContact}, 5));
  for (int i = 0; i < 50; ++i) {
    injector.on_start(PrimitiveKind::kPivot, false);
    double at_s = -1;
    for (double t = 0; t <= 2.0 && at_s < 0; t += 0.001) {
      if (injector.trip_due(t, 2.0)) at_s = t;
    }
    EXPECT_GE(at_s, 0.2 * 2.0 - 1e-9);
    EXPECT_LE(at_s, 0.8 * 2.0 + 0.001);
    EXPECT_FALSE(injector.trip_due(2.0, 2.0).has_value()) << "once";
    control::Report r = completed();
    injector.on_finish(r);
    EXPECT_EQ(r.termination, Termination::kCompleted) << "the trip was the failure";
  }
}

TEST(FaultInjector, ARealFailureIsLeftAsItIsAndNotCountedAsInjected) {
  FaultInjector injector(params(0.999, {FaultKind::kGuardNotMet}));
  injector.on_start(PrimitiveKind::kMove, false);
  control::Report r;
  r.termination = Termination::kSafetyHold;
  r.message = "unexpected obstacle";
  injector.on_finish(r);
  EXPECT_EQ(r.termination, Termination::kSafetyHold);
  EXPECT_EQ(r.message, "unexpected obstacle");
  EXPECT_EQ(injector.injected(), 0u);
}

TEST(FaultInjector, OnlyMotionsOutsideAnAutonomousProcedureDraw) {
  FaultInjector injector(params(0.999, {FaultKind::kGuardNotMet}));
  for (const auto kind : {PrimitiveKind::kGrasp, PrimitiveKind::kRelease, PrimitiveKind::kHold}) {
    injector.on_start(kind, false);
    control::Report r = completed();
    injector.on_finish(r);
    EXPECT_EQ(r.termination, Termination::kCompleted);
  }
  injector.on_start(PrimitiveKind::kMove, /*inside_procedure=*/true);  // an Insert's approach
  control::Report r = completed();
  injector.on_finish(r);
  EXPECT_EQ(r.termination, Termination::kCompleted);
  EXPECT_EQ(injector.candidates(), 0u);
}

TEST(FaultInjector, AProbabilityOutsideItsRangeOrWithoutKindsIsRejected) {
  EXPECT_THROW(FaultInjector(params(1.5, {FaultKind::kGuardNotMet})), std::invalid_argument);
  EXPECT_NO_THROW(FaultInjector(params(1.0, {FaultKind::kGuardNotMet}))) << "n = 1: every motion an error";
  EXPECT_THROW(FaultInjector(params(-0.1, {FaultKind::kGuardNotMet})), std::invalid_argument);
  EXPECT_THROW(FaultInjector(params(0.1, {})), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::faults
