#pragma once
// Distance between convex pieces via FCL (GJK, libccd solver), certified against the B-rep
// (seed §5.3). FCL headers stay in distance.cpp (pimpl).
//
// FCL's libccd distance can overestimate near contact (TOOLCHAIN.md). Every FCL answer is
// therefore checked with support functions: the true distance lies in [lower_bound, distance].
// When that gap exceeds Options::certify_tolerance_m (or FCL reports contact), our own GJK
// (gjk.h), warm-started from FCL's direction, replaces the answer, unless the caller only needs
// to know that the pair is farther than its exact_below_m (then the certified bound is returned).

#include "operator_station/world/gjk.h"
#include "operator_station/world/polyhedron.h"

#include <limits>
#include <memory>
#include <vector>

namespace teleprog::world {

struct PairDistance {
  double distance_m = 0.0;     ///< |p_B - p_A|; 0 when overlapping
  double lower_bound_m = 0.0;  ///< certified lower bound on the true distance
  bool overlapping = false;
  Vector3 p_A_W = Vector3::Zero();  ///< nearest point on A, world frame
  Vector3 p_B_W = Vector3::Zero();  ///< nearest point on B, world frame
  bool refined = false;             ///< FCL's answer was not certified and GJK replaced it
  /// Only lower_bound_m is certified: FCL's answer was not, but its certified lower bound exceeds
  /// the caller's exact_below_m, so it was not refined (distance_m and the points are FCL's).
  bool bound_only = false;
};

class DistanceEngine {
 public:
  struct Options {
    double certify_tolerance_m = 1e-10;  ///< accept FCL when distance - lower_bound <= this
    double fcl_distance_tolerance = 1e-10;  ///< FCL's GJK stopping threshold
    bool use_fcl = true;  ///< false: our GJK only (for comparison)
  };

  DistanceEngine();
  explicit DistanceEngine(Options options);
  ~DistanceEngine();
  DistanceEngine(DistanceEngine&&) noexcept;
  DistanceEngine& operator=(DistanceEngine&&) noexcept;

  /// Registers a convex piece; returns its handle. @throws std::invalid_argument when not convex.
  int add_shape(const Polyhedron& convex_piece);
  const Polyhedron& shape(int handle) const;
  std::size_t shape_count() const;

  /// Certified distance between shapes a (pose X_WA) and b (pose X_WB). `warm` (may be null) is
  /// the per-pair warm start, updated. No allocation.
  ///
  /// exact_below_m [m]: a caller that needs the exact distance only when it is at most this much
  /// (a pair it will set aside when it is farther) gets a bound instead of a refinement when
  /// FCL's answer is not certified but its certified lower bound already exceeds it (see
  /// PairDistance::bound_only). The refinement is our GJK, ~1-5 us on 500-vertex pieces.
  PairDistance distance(int a, const Pose& X_WA, int b, const Pose& X_WB, GjkWarmStart* warm,
                        double exact_below_m = std::numeric_limits<double>::infinity()) const;

  /// The bare FCL call the engine makes (fcl::distance with nearest points, libccd), no
  /// certification: for benchmarks that compare against plain FCL. Returns FCL's distance.
  double bare_fcl_distance(int a, const Pose& X_WA, int b, const Pose& X_WB, Vector3* p_A_W,
                           Vector3* p_B_W) const;

  /// Counters since construction (for benchmarks and tests).
  struct Stats {
    long long calls = 0;
    long long refined = 0;
    long long refine_iterations = 0;  ///< GJK iterations of the refinements, summed
    long long bound_only = 0;         ///< answers not refined: bound_only (exact_below_m)
  };
  const Stats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Options options_;
  mutable Stats stats_;
};

}  // namespace teleprog::world
