#pragma once
// Seeded, band-limited hand tremor: per axis a sum of sinusoids with frequencies drawn stratified
// in [low_hz, high_hz] and random phases, scaled so that the rms over a long window is the given
// amplitude. A pure function of time once constructed (deterministic for a seed on every
// platform: the generator and the uniform draws are implemented here, not by <random>'s
// implementation-defined distributions).

#include "common/geometry/pose.h"

#include <array>
#include <cstdint>

namespace teleprog::scripted {

class Tremor {
 public:
  static constexpr int kComponents = 8;  ///< sinusoids per axis

  /// @throws std::invalid_argument for a negative amplitude or a band not 0 < low < high.
  Tremor(double rms_amplitude, double low_hz, double high_hz, std::uint64_t seed);
  /// Offset at time t_s [s] (units of the amplitude), per axis.
  geometry::Vector3 at(double t_s) const;
  double rms_amplitude() const { return rms_; }

 private:
  struct Component {
    double amplitude = 0, omega_rad_per_s = 0, phase_rad = 0;
  };
  double rms_ = 0;
  std::array<std::array<Component, kComponents>, 3> c_{};
};

}  // namespace teleprog::scripted
