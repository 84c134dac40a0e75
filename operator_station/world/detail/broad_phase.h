#pragma once
// The step's broad phase: a monitored pair is either active (looked at every step) or parked: far
// from contact, with a certified lower bound on its distance that only the steps' motion bounds
// can shrink. A parked pair waits in its moving piece's heap, keyed by the accumulated motion
// bound ("travel") of that piece at which its bound could reach the contact envelope, so that a
// step touches only the pairs that can matter. A pair of two moving pieces waits in both
// pieces' heaps with half its slack each (it cannot reach the envelope before one of them has
// used up its half). Internal to tp_world.
//
//   BroadPhase bp;
//   bp.reset(pieces_of_each_pair, engine.shape_count(), moving_pieces, margin_m);
//   bp.compute_piece_bounds(motions);                    // this step's motion bound per piece
//   bp.wake([&](std::size_t i, double lb) { ... });      // pairs it can bring within reach
//   ... evaluate bp.active() ...
//   bp.add_travel(fraction);                             // the part of the motion applied
//   bp.retain_active([&](std::size_t i, double* lb) { return near(i) || (*lb = bound(i), false); });

#include "operator_station/world/motion.h"

#include <algorithm>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

namespace teleprog::world::detail {

/// A convex piece that rides on a frame, with its bounding sphere in that frame: what every step
/// reads for the motion bounds and the heaps, in one array (the bodies and the engine's polyhedra
/// are scattered in memory, and reading them cost a cache miss per piece and step).
struct MovingPiece {
  geometry::Vector3 c_F;  ///< bounding sphere centre in the frame
  double radius_m;  ///< bounding sphere radius
  int handle;       ///< engine handle of the piece
  int frame;        ///< the frame it rides on
};

class BroadPhase {
 public:
  /// What parking needs to know of a monitored pair.
  struct PairPieces {
    int piece_a = -1, piece_b = -1;  ///< engine handles; piece_a moves
    bool both_move = false;          ///< piece_b moves too
    double envelope_m = 0;           ///< the pair's contact envelope
  };

  /// Every pair active, no piece has travelled, no heap holds an entry: the state of a new
  /// World. shape_count: engine handles (heaps and travel are per handle). margin_m: added to a
  /// pair's envelope for the distance at which it must be active again.
  void reset(const std::vector<PairPieces>& pairs, std::size_t shape_count,
             const std::vector<MovingPiece>& moving, double margin_m);
  /// Every pair active again (parked entries dropped); the pieces' travel stays.
  void activate_all();

  /// The active pairs, sorted.
  const std::vector<std::size_t>& active() const { return active_; }
  /// Entries in the waiting heaps, stale ones included (diagnostics: they stay within a small
  /// multiple of the parked pairs).
  std::size_t parked_entries() const;

  /// This step's motion bound of every moving piece from its frame's motion (motions: per frame).
  void compute_piece_bounds(const std::vector<ChordBound>& motions);
  /// This step's bound [m] on how far pair i's distance can shrink: its pieces' motion bounds
  /// (0 for a piece that does not move).
  double pair_bound(std::size_t i) const {
    const PairPieces& p = pairs_[i];
    return piece_bounds_[static_cast<std::size_t>(p.piece_a)] + piece_bounds_[static_cast<std::size_t>(p.piece_b)];
  }
  /// Adds `fraction` of this step's piece bounds to the pieces' travel.
  void add_travel(double fraction);

  /// Moves the parked pairs that this step's motion (compute_piece_bounds) could bring within
  /// reach back to the active ones, calling on_wake(i, lb) for each with its lower bound
  /// decayed by the travel since parking.
  template <class OnWake>
  void wake(OnWake&& on_wake);

  /// Keeps the active pairs for which keep(i, &lb) returns true; parks the others with the
  /// certified lower bound lb it set (valid at the current travel).
  template <class Keep>
  void retain_active(Keep&& keep);

 private:
  struct Parked {
    double key;  // piece_travel_ of the heap's piece at which the pair must be active again
    int pair;
    unsigned parking;  // the pair's park_count_ when pushed (older entries are stale)
    bool operator>(const Parked& o) const { return key > o.key; }
  };
  void park(std::size_t i, double lb);
  void push(std::size_t piece, std::size_t pair, double share);
  bool stale(const Parked& p) const {
    const auto k = static_cast<std::size_t>(p.pair);
    return !parked_[k] || park_count_[k] != p.parking;
  }

  std::vector<PairPieces> pairs_;
  double margin_m_ = 0;
  std::vector<MovingPiece> moving_;
  std::vector<std::size_t> active_;   // sorted pair indices
  std::vector<char> parked_;          // per pair
  std::vector<unsigned> park_count_;  // per pair
  std::vector<double> park_lb_, park_travel_a_, park_travel_b_;  // per pair, at parking
  std::vector<double> piece_bounds_;  // per engine handle: this step's motion bound
  std::vector<double> piece_travel_;  // per handle: motion bounds summed over applied steps
  std::vector<std::vector<Parked>> heaps_;  // per handle, min-heaps
  std::vector<double> heap_min_;  // per handle: its heap's smallest key [m of travel] (+inf when empty)
  // Size at which a heap is cleared of stale entries (those of a pair since woken through its
  // other piece's heap: a piece that never moves would otherwise keep them for ever).
  std::vector<std::size_t> heap_compact_at_;
};

template <class OnWake>
void BroadPhase::wake(OnWake&& on_wake) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  bool woke = false;
  for (const MovingPiece& m : moving_) {
    const auto h = static_cast<std::size_t>(m.handle);
    const double reach = piece_travel_[h] + piece_bounds_[h];
    if (heap_min_[h] > reach) continue;  // the usual case: the heap itself is not touched
    auto& heap = heaps_[h];
    while (!heap.empty() && heap.front().key <= reach) {
      const Parked top = heap.front();
      std::pop_heap(heap.begin(), heap.end(), std::greater<Parked>());
      heap.pop_back();
      if (stale(top)) continue;
      const auto k = static_cast<std::size_t>(top.pair);
      const PairPieces& p = pairs_[k];
      parked_[k] = 0;
      on_wake(k, park_lb_[k] - (piece_travel_[static_cast<std::size_t>(p.piece_a)] - park_travel_a_[k]) -
                     (piece_travel_[static_cast<std::size_t>(p.piece_b)] - park_travel_b_[k]));
      active_.push_back(k);
      woke = true;
    }
    heap_min_[h] = heap.empty() ? kInf : heap.front().key;
  }
  if (woke) std::sort(active_.begin(), active_.end());
}

template <class Keep>
void BroadPhase::retain_active(Keep&& keep) {
  std::size_t kept = 0;
  for (const std::size_t i : active_) {
    double lb = 0;
    if (keep(i, &lb)) {
      active_[kept++] = i;
    } else {
      park(i, lb);
    }
  }
  active_.resize(kept);
}

}  // namespace teleprog::world::detail
