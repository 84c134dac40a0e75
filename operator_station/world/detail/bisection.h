#pragma once
// The step's search for its contact coefficient t (seed §5.4, §5.7): the largest fraction s of the
// commanded motion at which no monitored pair is closer than its threshold, with the pair that
// limits it. A bracket [s_lo, s_hi]: s_lo feasible (evaluated), s_hi infeasible once known. Each
// iteration tries the smallest time of contact the pairs predict from the bracket's ends
// (time_of_contact.h), and bisects when the prediction is unreliable (it does not shrink the
// bracket: a distance at s_hi that is not a distance, an overlap). Internal to tp_world.
//
// The problem (the step's pairs, or a test's functions of s) provides:
//   double propose(double s_lo, double s_hi, bool hi_known, int* limiting)
//       the smallest predicted time of contact in [s_lo, s_hi] (s_hi when none), and the pair
//       predicting it (-1: none);
//   bool try_at(double s, int* worst)   evaluates at s; false (worst: the deepest pair) when a
//       pair is below its threshold by more than the penetration tolerance;
//   void keep_lo() / keep_hi()          the trial's evaluation becomes the bracket's end;
//   bool at_contact(int pair) const     the pair is at contact at the kept s_lo;
//   int closest() const                 the pair closest to its threshold at s_lo (-1: none).

namespace teleprog::world::detail {

struct ContactFraction {
  double s = 0;       ///< the largest feasible fraction found (1: the whole motion)
  int blocking = -1;  ///< the pair that limits s (-1 when s = 1 or none could be named)
};

template <class Problem>
ContactFraction search_contact_fraction(Problem& p, int max_iterations) {
  constexpr double kClosed = 1e-13;  // a bracket this narrow is closed
  double s_lo = 0, s_hi = 1;
  bool hi_known = false;
  int blocking = -1;
  bool done = false;
  for (int iter = 0; iter < max_iterations && !done; ++iter) {
    int lim = -1;
    double prop = p.propose(s_lo, s_hi, hi_known, &lim);
    if (hi_known && prop >= s_hi) {
      prop = 0.5 * (s_lo + s_hi);  // unreliable distance at s_hi (overlap): bisect
      lim = -1;
    }
    if (prop - s_lo <= kClosed) {
      if (lim >= 0) blocking = lim;
      break;
    }
    int worst = -1;
    if (p.try_at(prop, &worst)) {
      s_lo = prop;
      p.keep_lo();
      if (s_lo >= 1.0) {
        done = true;
      } else if (lim >= 0 && p.at_contact(lim)) {
        blocking = lim;
        done = true;
      } else if (hi_known && s_hi - s_lo <= kClosed) {
        done = true;
      }
    } else {
      s_hi = prop;
      hi_known = true;
      p.keep_hi();
      if (blocking < 0 || s_hi - s_lo <= kClosed) blocking = worst;
      if (s_hi - s_lo <= kClosed) done = true;
    }
  }
  // Ran out of iterations: the last infeasible pair, else the closest one.
  if (s_lo < 1.0 && blocking < 0) blocking = p.closest();
  return {s_lo, blocking};
}

}  // namespace teleprog::world::detail
