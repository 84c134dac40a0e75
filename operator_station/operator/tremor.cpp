#include "operator_station/operator/tremor.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::scripted {

namespace {
// SplitMix64: a tiny, fully specified generator (same sequence everywhere).
struct SplitMix64 {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};
constexpr double kPi = 3.14159265358979323846;
}  // namespace

Tremor::Tremor(double rms_amplitude, double low_hz, double high_hz, std::uint64_t seed)
    : rms_(rms_amplitude) {
  if (!(rms_amplitude >= 0) || !std::isfinite(rms_amplitude)) {
    throw std::invalid_argument("Tremor: amplitude must be finite and >= 0, got " +
                                std::to_string(rms_amplitude));
  }
  if (!(low_hz > 0 && high_hz > low_hz) || !std::isfinite(high_hz)) {
    throw std::invalid_argument("Tremor: band must satisfy 0 < low < high, got [" +
                                std::to_string(low_hz) + ", " + std::to_string(high_hz) + "]");
  }
  SplitMix64 rng{seed};
  // K independent sinusoids of amplitude a have rms a sqrt(K / 2).
  const double a = rms_amplitude * std::sqrt(2.0 / kComponents);
  // Stratified frequencies: component j drawn in the j-th of K equal sub-bands, so the band is
  // covered and no two components beat slowly against each other too often.
  const double w = (high_hz - low_hz) / kComponents;
  for (auto& axis : c_) {
    for (int j = 0; j < kComponents; ++j) {
      Component& k = axis[static_cast<std::size_t>(j)];
      k.amplitude = a;
      k.omega_rad_per_s = 2 * kPi * (low_hz + w * (j + rng.uniform()));
      k.phase_rad = 2 * kPi * rng.uniform();
    }
  }
}

geometry::Vector3 Tremor::at(double t_s) const {
  geometry::Vector3 x = geometry::Vector3::Zero();
  if (rms_ == 0.0) return x;
  for (int i = 0; i < 3; ++i) {
    double s = 0;
    for (const auto& k : c_[i]) s += k.amplitude * std::sin(k.omega_rad_per_s * t_s + k.phase_rad);
    x[i] = s;
  }
  return x;
}

}  // namespace teleprog::scripted
