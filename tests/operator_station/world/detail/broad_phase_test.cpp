// The broad phase's parked heaps: a parked pair comes back exactly on the step whose motion bound
// could bring it within reach, with its bound decayed by the travel since parking; a pair of two
// moving pieces waits on both with half its slack each; stale entries are skipped and cleaned.
#include "operator_station/world/detail/broad_phase.h"

#include <gtest/gtest.h>

namespace teleprog::world::detail {
namespace {

using geometry::Pose;
using geometry::Vector3;

constexpr double kEps = 1e-4;              // the pair's envelope
constexpr double kMargin = 1e-7 + 1e-9;    // contact tolerance + 1 nm, as the World's

// Motions per frame: frame 0 translates by dx_m along x (its pieces' bound is then exactly
// dx_m for a sphere of radius 0), frame 1 by dx1_m.
std::vector<ChordBound> translations(double dx_m, double dx1_m = 0) {
  Pose X0 = Pose::Identity(), X1 = Pose::Identity();
  X0.translation().x() = dx_m;
  X1.translation().x() = dx1_m;
  return {chord_bound(X0), chord_bound(X1)};
}

// One pair: piece 0 on frame 0 against piece 1 (fixed, or on frame 1 when both_move).
BroadPhase one_pair(bool both_move) {
  BroadPhase bp;
  std::vector<MovingPiece> moving{{Vector3::Zero(), 0.0, 0, 0}};
  if (both_move) moving.push_back({Vector3::Zero(), 0.0, 1, 1});
  bp.reset({{0, 1, both_move, kEps}}, 2, moving, kMargin);
  return bp;
}

void park_all(BroadPhase& bp, double lb) {
  bp.retain_active([&](std::size_t, double* out) {
    *out = lb;
    return false;
  });
}

// One step of 1 mm on frame 0: wake, then the whole motion applied. Returns the woken pairs'
// decayed bounds.
std::vector<double> step(BroadPhase& bp, const std::vector<ChordBound>& motions) {
  std::vector<double> woken;
  bp.compute_piece_bounds(motions);
  bp.wake([&](std::size_t, double lb) { woken.push_back(lb); });
  bp.add_travel(1.0);
  return woken;
}

TEST(BroadPhase, AParkedPairWakesOnTheStepWhoseMotionBoundCouldBringItWithinReach) {
  BroadPhase bp = one_pair(false);
  ASSERT_EQ(bp.active().size(), 1u);
  park_all(bp, 0.01);  // 10 mm apart: slack 9.9 mm less the margin
  EXPECT_TRUE(bp.active().empty());
  // 1 mm per step: after 9 steps 9 mm travelled, and the 10th step's 1 mm reaches the slack.
  for (int k = 1; k <= 9; ++k) EXPECT_TRUE(step(bp, translations(1e-3)).empty()) << "step " << k;
  const std::vector<double> woken = step(bp, translations(1e-3));
  ASSERT_EQ(woken.size(), 1u);
  EXPECT_NEAR(woken[0], 0.01 - 9e-3, 1e-15);  // decayed by the travel before this step
  EXPECT_EQ(bp.active(), std::vector<std::size_t>{0});
  EXPECT_EQ(bp.pair_bound(0), 1e-3);  // the moving piece's bound; the fixed one adds 0
}

TEST(BroadPhase, APairOfTwoMovingPiecesWakesWhenEitherHasUsedUpHalfItsSlack) {
  BroadPhase bp = one_pair(true);
  park_all(bp, 0.01);
  // Only piece 1 moves, 1 mm per step: after 4 steps 4 mm travelled, the 5th reaches half the
  // slack (4.95 mm).
  for (int k = 1; k <= 4; ++k) EXPECT_TRUE(step(bp, translations(0, 1e-3)).empty()) << "step " << k;
  const std::vector<double> woken = step(bp, translations(0, 1e-3));
  ASSERT_EQ(woken.size(), 1u);
  EXPECT_NEAR(woken[0], 0.01 - 4e-3, 1e-15);
}

TEST(BroadPhase, AWokenPairIsNotWokenAgainByItsStaleEntryAndTheHeapsStaySmall) {
  BroadPhase bp = one_pair(true);
  // Piece 0 never moves; piece 1's 1 mm steps wake the pair every step (its share of a 1.5 mm
  // slack is 0.75 mm), and it is parked again: each parking leaves an entry in piece 0's heap
  // that goes stale when the pair wakes through piece 1's, and no travel of piece 0 reaches.
  int wakes = 0;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(bp.active().size(), 1u) << k;
    park_all(bp, kEps + kMargin + 1.5e-3);
    wakes += static_cast<int>(step(bp, translations(0, 1e-3)).size());
  }
  EXPECT_EQ(wakes, 2000);
  EXPECT_LT(bp.parked_entries(), 2 * 64u + 8u) << "heaps are cleaned at 64 entries, then at twice the live ones";
  // Piece 0 now travels far past every entry of its heap: only the live one wakes the pair.
  park_all(bp, 1.0);
  EXPECT_EQ(step(bp, translations(10.0)).size(), 1u);
}

TEST(BroadPhase, ActivatingAllDropsEveryParkedEntry) {
  BroadPhase bp = one_pair(true);
  park_all(bp, 0.5);
  EXPECT_EQ(bp.parked_entries(), 2u);  // one per moving piece
  bp.activate_all();
  EXPECT_EQ(bp.parked_entries(), 0u);
  EXPECT_EQ(bp.active(), std::vector<std::size_t>{0});
  EXPECT_TRUE(step(bp, translations(10.0, 10.0)).empty());  // nothing parked to wake
}

}  // namespace
}  // namespace teleprog::world::detail
