#pragma once
// The retransmission timeout of the command protocol from measured round trips: Jacobson and
// Karels' smoothed mean and mean deviation (RFC 6298; the timer CCSDS COP-1's FOP-1 would set
// from the light time), with Karn's rule left to the caller (sample only what was sent once).
//
//   RttConfig config;
//   config.initial_rto_s = 7.12;
//   RttEstimator rtt(config);
//   rtt.sample(2.57);          // an acknowledgement of a message sent once, 2.57 s after it left
//   double rto = rtt.rto_s();  // srtt + max(margin, 4 rttvar), within [min_rto_s, max_rto_s]
//
// A plain value type: no clock inside.

#include <cstdint>

namespace teleprog::transport {

struct RttConfig {
  /// The timeout before the first sample [s] (e.g. supervisor::retransmit_timeout_for the
  /// profile's round trip). > 0.
  double initial_rto_s = 10.0;
  /// Least slack above the smoothed round trip [s] and as a fraction of it: a link without
  /// jitter drives the deviation to 0, while the far side's reply still varies by a physics step
  /// or a message in transmission ahead of it.
  double min_margin_s = 0.25;
  double min_margin_fraction = 0.1;
  double min_rto_s = 0.5;   ///< bounds of the timeout, back-off included [s]
  double max_rto_s = 60.0;
};

class RttEstimator {
 public:
  /// @throws std::invalid_argument for non-positive or non-finite times, or min > max.
  explicit RttEstimator(RttConfig config = {});

  /// A round trip measured on a message sent once (Karn) [s]; ignored when negative or not finite.
  void sample(double round_trip_s);
  /// The timeout: initial_rto_s before any sample, else srtt + max(margin, 4 rttvar), within
  /// [min_rto_s, max_rto_s].
  double rto_s() const;
  /// rto_s() times 2^backoffs, at most max_rto_s (exponential back-off after timeouts).
  double backed_off_rto_s(int backoffs) const;
  bool has_sample() const { return samples_ > 0; }
  /// The smoothed round trip (the initial timeout's share before any sample: initial / 3, as
  /// rto = srtt + 4 srtt / 2 would give) [s].
  double srtt_s() const;
  double rttvar_s() const { return rttvar_s_; }
  std::uint64_t samples() const { return samples_; }
  const RttConfig& config() const { return config_; }

 private:
  RttConfig config_;
  double srtt_s_ = 0;
  double rttvar_s_ = 0;
  std::uint64_t samples_ = 0;
};

}  // namespace teleprog::transport
