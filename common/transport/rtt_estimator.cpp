#include "common/transport/rtt_estimator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::transport {
namespace {

void check_positive(double v, const char* name) {
  if (!(v > 0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("RttConfig.") + name + ": must be finite and > 0, got " +
                                std::to_string(v));
  }
}

}  // namespace

RttEstimator::RttEstimator(RttConfig config) : config_(config) {
  check_positive(config_.initial_rto_s, "initial_rto_s");
  check_positive(config_.min_rto_s, "min_rto_s");
  check_positive(config_.max_rto_s, "max_rto_s");
  if (!(config_.min_margin_s >= 0) || !(config_.min_margin_fraction >= 0)) {
    throw std::invalid_argument("RttConfig: margins must be >= 0");
  }
  if (config_.min_rto_s > config_.max_rto_s) {
    throw std::invalid_argument("RttConfig: min_rto_s " + std::to_string(config_.min_rto_s) + " exceeds max_rto_s " +
                                std::to_string(config_.max_rto_s));
  }
}

void RttEstimator::sample(double r) {
  if (!(r >= 0) || !std::isfinite(r)) return;
  if (samples_ == 0) {
    srtt_s_ = r;
    rttvar_s_ = r / 2;
  } else {
    rttvar_s_ = 0.75 * rttvar_s_ + 0.25 * std::fabs(srtt_s_ - r);
    srtt_s_ = 0.875 * srtt_s_ + 0.125 * r;
  }
  ++samples_;
}

double RttEstimator::srtt_s() const { return samples_ > 0 ? srtt_s_ : config_.initial_rto_s / 3.0; }

double RttEstimator::rto_s() const {
  if (samples_ == 0) return std::clamp(config_.initial_rto_s, config_.min_rto_s, config_.max_rto_s);
  const double margin = std::max(config_.min_margin_s, config_.min_margin_fraction * srtt_s_);
  return std::clamp(srtt_s_ + std::max(margin, 4.0 * rttvar_s_), config_.min_rto_s, config_.max_rto_s);
}

double RttEstimator::backed_off_rto_s(int backoffs) const {
  return std::min(config_.max_rto_s, rto_s() * std::ldexp(1.0, std::clamp(backoffs, 0, 30)));
}

}  // namespace teleprog::transport
