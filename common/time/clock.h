#pragma once
// Time comes into every component through this interface; no algorithm reads the wall clock.

#include <mutex>

namespace teleprog::time {

/// A source of mission time in seconds. now_s() is monotonic non-decreasing.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now_s() const = 0;
};

/// std::chrono::steady_clock, with zero at construction (or at a given steady epoch).
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double now_s() const override;
  /// Seconds of std::chrono::steady_clock since its own epoch (shared by processes on one host,
  /// so two processes can compare stamps).
  static double steady_now_s();

 private:
  double epoch_s_;
};

/// A steady clock whose zero is the host's steady-clock epoch, so stamps taken in different
/// processes on one host are directly comparable (used by the distributed mode).
class HostSteadyClock final : public Clock {
 public:
  double now_s() const override { return SteadyClock::steady_now_s(); }
};

/// Simulated time, advanced explicitly by a discrete-event executor. Thread-safe.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(double start_s = 0.0) : now_s_(start_s) {}
  double now_s() const override;
  /// Moves time forward to t_s. @throws std::invalid_argument if t_s is before now (time never
  /// runs backwards) or not finite.
  void advance_to(double t_s);
  /// Moves time forward by dt_s >= 0. @throws std::invalid_argument if dt_s < 0 or not finite.
  void advance_by(double dt_s);

 private:
  mutable std::mutex mutex_;
  double now_s_;
};

}  // namespace teleprog::time
