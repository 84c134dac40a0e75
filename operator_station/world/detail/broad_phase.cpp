#include "operator_station/world/detail/broad_phase.h"

namespace teleprog::world::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMinHeapCompaction = 64;  // entries before a waiting heap is first cleaned
}  // namespace

void BroadPhase::reset(const std::vector<PairPieces>& pairs, std::size_t shape_count,
                       const std::vector<MovingPiece>& moving, double margin_m) {
  pairs_ = pairs;
  margin_m_ = margin_m;
  moving_ = moving;
  const std::size_t n = pairs.size();
  parked_.assign(n, 0);
  park_lb_.assign(n, 0);
  park_travel_a_.assign(n, 0);
  park_travel_b_.assign(n, 0);
  park_count_.assign(n, 0);
  piece_travel_.assign(shape_count, 0.0);
  piece_bounds_.assign(shape_count, 0.0);
  heaps_.assign(shape_count, {});
  heap_min_.assign(shape_count, kInf);
  heap_compact_at_.assign(shape_count, kMinHeapCompaction);
  activate_all();
}

void BroadPhase::activate_all() {
  active_.resize(pairs_.size());
  for (std::size_t i = 0; i < pairs_.size(); ++i) active_[i] = i;
  std::fill(parked_.begin(), parked_.end(), 0);
  for (auto& h : heaps_) h.clear();
  std::fill(heap_min_.begin(), heap_min_.end(), kInf);
}

std::size_t BroadPhase::parked_entries() const {
  std::size_t n = 0;
  for (const auto& h : heaps_) n += h.size();
  return n;
}

void BroadPhase::compute_piece_bounds(const std::vector<ChordBound>& motions) {
  for (const MovingPiece& m : moving_) {
    piece_bounds_[static_cast<std::size_t>(m.handle)] =
        motion_bound(motions[static_cast<std::size_t>(m.frame)], m.c_F, m.radius_m);
  }
}

void BroadPhase::add_travel(double fraction) {
  for (const MovingPiece& m : moving_) {
    const auto h = static_cast<std::size_t>(m.handle);
    piece_travel_[h] += piece_bounds_[h] * fraction;
  }
}

// Precondition: lb is a certified lower bound on pair i's distance at the current travel.
void BroadPhase::park(std::size_t k, double lb) {
  const PairPieces& p = pairs_[k];
  const auto a = static_cast<std::size_t>(p.piece_a), b = static_cast<std::size_t>(p.piece_b);
  parked_[k] = 1;
  ++park_count_[k];
  park_lb_[k] = lb;
  park_travel_a_[k] = piece_travel_[a];
  park_travel_b_[k] = piece_travel_[b];
  // Active again once lb - (travel since parking) <= envelope + this step's bounds + margin:
  // before that, the travel plus this step's bound of one piece reaches its share of the slack.
  const double slack = park_lb_[k] - p.envelope_m - margin_m_;
  const double share = p.both_move ? 0.5 * slack : slack;
  push(a, k, share);
  if (p.both_move) push(b, k, share);
}

void BroadPhase::push(std::size_t piece, std::size_t k, double share) {
  auto& heap = heaps_[piece];
  heap.push_back({piece_travel_[piece] + share, static_cast<int>(k), park_count_[k]});
  std::push_heap(heap.begin(), heap.end(), std::greater<Parked>());
  if (heap.size() >= heap_compact_at_[piece]) {  // amortised O(1): the limit doubles with live entries
    heap.erase(std::remove_if(heap.begin(), heap.end(), [&](const Parked& e) { return stale(e); }), heap.end());
    std::make_heap(heap.begin(), heap.end(), std::greater<Parked>());
    heap_compact_at_[piece] = std::max(kMinHeapCompaction, 2 * heap.size());
  }
  heap_min_[piece] = heap.empty() ? kInf : heap.front().key;
}

}  // namespace teleprog::world::detail
