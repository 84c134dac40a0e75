#pragma once
// The rounding of the numbers the generator sends (internal to tp_cmdgen).

#include <cmath>

namespace teleprog::cmdgen::detail {

/// `value` rounded to a multiple of 1 / inverse_quantum (e.g. 1e5 for 5 decimals), never -0 (it
/// would print as "-0").
inline double round_to(double value, double inverse_quantum) {
  const double r = std::round(value * inverse_quantum) / inverse_quantum;
  return r == 0.0 ? 0.0 : r;
}

/// 10^decimals, the inverse quantum of `decimals` decimals.
inline double pow10(int decimals) {
  double q = 1.0;
  for (int i = 0; i < decimals; ++i) q *= 10.0;
  return q;
}

}  // namespace teleprog::cmdgen::detail
