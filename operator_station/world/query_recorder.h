#pragma once
// A recorder of the World's narrow-phase distance queries, for benchmarks that time the same FCL
// calls bare, for the same pairs at the same poses (tests/operator_station/world/bench_timing.h). The World holds
// only a pointer to it (World::set_query_recorder; null, the default: nothing is recorded).
//
//   world::QueryRecorder recorder;
//   w.set_query_recorder(&recorder);
//   w.step(X_WE_cmd);
//   for (const world::PairPose& q : recorder.last()) engine.bare_fcl_distance(q.shape_a, q.X_WA, ...);

#include "common/geometry/pose.h"

#include <vector>

namespace teleprog::world {

/// One narrow-phase query: DistanceEngine shapes a and b at poses X_WA and X_WB.
struct PairPose {
  int shape_a, shape_b;
  geometry::Pose X_WA, X_WB;
};

class QueryRecorder {
 public:
  /// The queries of the last World call that makes them (step, evaluate, relocate), in order.
  const std::vector<PairPose>& last() const { return queries_; }

  // ---- called by the World ----
  /// A step, evaluate or relocate begins: the previous call's queries are dropped.
  void begin() { queries_.clear(); }
  void record(int shape_a, const geometry::Pose& X_WA, int shape_b, const geometry::Pose& X_WB) {
    queries_.push_back({shape_a, shape_b, X_WA, X_WB});
  }

 private:
  std::vector<PairPose> queries_;
};

}  // namespace teleprog::world
