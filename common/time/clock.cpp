#include "common/time/clock.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::time {

double SteadyClock::steady_now_s() {
  using std::chrono::duration;
  return duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

SteadyClock::SteadyClock() : epoch_s_(steady_now_s()) {}

double SteadyClock::now_s() const { return steady_now_s() - epoch_s_; }

double SimulatedClock::now_s() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_s_;
}

void SimulatedClock::advance_to(double t_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!std::isfinite(t_s) || t_s < now_s_) {
    throw std::invalid_argument("SimulatedClock::advance_to(" + std::to_string(t_s) +
                                "): time must be finite and not before now (" +
                                std::to_string(now_s_) + ")");
  }
  now_s_ = t_s;
}

void SimulatedClock::advance_by(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s < 0) {
    throw std::invalid_argument("SimulatedClock::advance_by(" + std::to_string(dt_s) +
                                "): step must be finite and >= 0");
  }
  std::lock_guard<std::mutex> lock(mutex_);
  now_s_ += dt_s;
}

}  // namespace teleprog::time
