// Where a rollback goes: the step each stream ended in, from the cycles' samples, over a long
// session without keeping a sample per cycle.
#include "operator_station/session/rollback_points.h"

#include <gtest/gtest.h>

namespace teleprog::session {
namespace {

TEST(RollbackPoints, AStreamEndsInTheStepOfTheLastSampleAtOrBeforeItsEnd) {
  RollbackPoints r;
  r.sample(0.0, 0);
  r.sample(1.0, 1);
  r.sample(2.0, 2);
  r.stream_closed(7, 1.5);
  r.stream_closed(8, 2.0 - 1e-12);  // a rounding of the cycle time: the sample at 2.0 counts
  EXPECT_EQ(r.step_of_stream(7, -1), 1);
  EXPECT_EQ(r.step_of_stream(8, -1), 2);
  EXPECT_EQ(r.step_of_stream(9, -1), -1) << "unknown";
}

TEST(RollbackPoints, ADayOfCyclesKeepsOnlyTheSamplesSinceTheLastClosedStream) {
  RollbackPoints r;
  const double dt = 1.0 / 30.0;
  std::uint64_t stream = 0;
  for (int k = 0; k < 30 * 3600; ++k) {  // an hour at 30 Hz, a stream closing every 2 s
    r.sample(k * dt, k / 300);
    if (k % 60 == 59) r.stream_closed(++stream, k * dt);
  }
  EXPECT_LT(r.samples_kept(), 62u);
  EXPECT_EQ(r.step_of_stream(stream, -1), (30 * 3600 - 1) / 300);
  EXPECT_EQ(r.step_of_stream(1, -1), 0);
}

}  // namespace
}  // namespace teleprog::session
