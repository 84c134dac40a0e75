#include "common/time/clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace teleprog::time {
namespace {

TEST(SimulatedClock, StartsWhereToldAndAdvancesExactly) {
  SimulatedClock clock(2.5);
  EXPECT_EQ(clock.now_s(), 2.5);
  clock.advance_by(0.5);
  EXPECT_EQ(clock.now_s(), 3.0);
  clock.advance_to(10.0);
  EXPECT_EQ(clock.now_s(), 10.0);
}

TEST(SimulatedClock, RefusesToRunBackwardsAndSaysWhy) {
  SimulatedClock clock(5.0);
  try {
    clock.advance_to(4.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not before now"), std::string::npos);
  }
  EXPECT_THROW(clock.advance_by(-1.0), std::invalid_argument);
  EXPECT_THROW(clock.advance_by(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_EQ(clock.now_s(), 5.0);
}

TEST(SteadyClock, IsMonotonicAndStartsNearZero) {
  SteadyClock clock;
  const double a = clock.now_s();
  const double b = clock.now_s();
  EXPECT_GE(a, 0.0);
  EXPECT_LT(a, 1.0);
  EXPECT_GE(b, a);
}

}  // namespace
}  // namespace teleprog::time
