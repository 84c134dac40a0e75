// Seeded band-limited tremor: rms amplitude, power inside the band, determinism.
#include "operator_station/operator/tremor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace teleprog::scripted {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Tremor, RmsPerAxisMatchesTheAmplitudeOverALongWindow) {
  for (std::uint64_t seed : {1u, 2u, 3u, 99u}) {
    const Tremor tr(5e-4, 8.0, 12.0, seed);
    Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero(), sum = Eigen::Vector3d::Zero();
    const int n = 60000;  // 60 s at 1 kHz
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d x = tr.at(k * 1e-3);
      sum += x;
      sum_sq += x.cwiseAbs2();
    }
    for (int i = 0; i < 3; ++i) {
      const double rms = std::sqrt(sum_sq[i] / n);
      // Cross terms of sinusoids at different frequencies average out as 1/(2 pi df T); with
      // stratified frequencies over 60 s they leave a few percent.
      EXPECT_NEAR(rms, 5e-4, 0.05 * 5e-4) << "seed " << seed << " axis " << i;
      EXPECT_NEAR(sum[i] / n, 0.0, 0.05 * 5e-4) << "zero mean";
    }
  }
}

TEST(Tremor, PowerLiesInsideTheConfiguredBand) {
  const Tremor tr(1.0, 8.0, 12.0, 7);
  const double fs = 200.0, T = 20.0;
  const int n = static_cast<int>(fs * T);
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = tr.at(k / fs).x();
  // Periodogram on a 0.05 Hz grid up to Nyquist; Hann window to limit leakage.
  double in_band = 0, total = 0;
  for (double f = 0.05; f < fs / 2; f += 0.05) {
    double re = 0, im = 0;
    for (int k = 0; k < n; ++k) {
      const double w = 0.5 - 0.5 * std::cos(2 * kPi * k / (n - 1));
      re += w * x[k] * std::cos(2 * kPi * f * k / fs);
      im -= w * x[k] * std::sin(2 * kPi * f * k / fs);
    }
    const double p = re * re + im * im;
    total += p;
    if (f >= 7.5 && f <= 12.5) in_band += p;  // the band plus the Hann main lobe (0.1 Hz)
  }
  EXPECT_GT(in_band / total, 0.99);
}

TEST(Tremor, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  const Tremor a(1e-3, 8, 12, 5), b(1e-3, 8, 12, 5), c(1e-3, 8, 12, 6);
  double diff = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.0123;
    EXPECT_EQ(a.at(t), b.at(t));  // bitwise: same computation
    diff = std::max(diff, (a.at(t) - c.at(t)).norm());
  }
  EXPECT_GT(diff, 1e-4);
}

TEST(Tremor, ZeroAmplitudeIsExactlyZeroAndBadBandsThrow) {
  const Tremor z(0.0, 8, 12, 1);
  EXPECT_EQ(z.at(1.234), Eigen::Vector3d::Zero());
  EXPECT_THROW(Tremor(1e-3, 12, 8, 1), std::invalid_argument);
  EXPECT_THROW(Tremor(-1e-3, 8, 12, 1), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::scripted
