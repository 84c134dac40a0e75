// The retransmit timeout from measured round trips (RFC 6298's estimator), against worked cases.
#include "common/transport/rtt_estimator.h"

#include <gtest/gtest.h>

#include <limits>

namespace teleprog::transport {
namespace {

RttConfig initial(double rto_s) {
  RttConfig c;
  c.initial_rto_s = rto_s;
  return c;
}

TEST(RttEstimator, BeforeAnySampleTheTimeoutIsTheInitialOne) {
  RttEstimator r(initial(7.12));
  EXPECT_DOUBLE_EQ(r.rto_s(), 7.12);
  EXPECT_FALSE(r.has_sample());
}

TEST(RttEstimator, TheFirstSampleSetsTheMeanAndHalfItAsDeviationThenJacobsonsGainsApply) {
  RttEstimator r(initial(10.0));
  r.sample(2.0);
  EXPECT_DOUBLE_EQ(r.srtt_s(), 2.0);
  EXPECT_DOUBLE_EQ(r.rttvar_s(), 1.0);
  EXPECT_DOUBLE_EQ(r.rto_s(), 2.0 + 4.0 * 1.0);
  r.sample(3.0);  // rttvar = 3/4 * 1 + 1/4 * |2 - 3|, srtt = 7/8 * 2 + 1/8 * 3
  EXPECT_DOUBLE_EQ(r.rttvar_s(), 1.0);
  EXPECT_DOUBLE_EQ(r.srtt_s(), 2.125);
  EXPECT_DOUBLE_EQ(r.rto_s(), 2.125 + 4.0);
}

TEST(RttEstimator, ASteadyRoundTripLeavesTheMarginAndBackOffDoublesUpToTheCap) {
  RttEstimator r(initial(10.0));
  for (int i = 0; i < 60; ++i) r.sample(5.0);
  EXPECT_NEAR(r.rto_s(), 5.0 + 0.5, 1e-6) << "10 % of the round trip, more than 0.25 s";
  EXPECT_NEAR(r.backed_off_rto_s(1), 11.0, 1e-6);
  EXPECT_NEAR(r.backed_off_rto_s(3), 44.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.backed_off_rto_s(4), 60.0) << "capped";
}

TEST(RttEstimator, RejectsBadConfigurationsAndIgnoresBadSamples) {
  EXPECT_THROW(RttEstimator(initial(0.0)), std::invalid_argument);
  RttConfig crossed = initial(1.0);
  crossed.min_rto_s = 5.0;
  crossed.max_rto_s = 2.0;
  EXPECT_THROW(RttEstimator{crossed}, std::invalid_argument);
  RttEstimator r;
  r.sample(-1.0);
  r.sample(std::numeric_limits<double>::quiet_NaN());
  EXPECT_FALSE(r.has_sample());
}

}  // namespace
}  // namespace teleprog::transport
