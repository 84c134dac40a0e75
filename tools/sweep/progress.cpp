#include "tools/sweep/progress.h"

#include "common/time/clock.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace teleprog::sweep {

Progress::Progress(std::ostream& out, std::size_t total, bool terminal, int parallel)
    : out_(out), total_(total), terminal_(terminal), parallel_(std::max(1, parallel)),
      start_s_(time::SteadyClock::steady_now_s()) {
  if (terminal_ && total_ > 0) draw();
}

std::string Progress::clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60) : fmt::format("{}:{:02}", s / 60, s % 60);
}

void Progress::finished(const std::string& what, bool failed, double wall_s) {
  ++done_;
  failed_ += failed ? 1 : 0;
  run_wall_s_ += wall_s;
  if (terminal_) {
    draw();
  } else {
    out_ << fmt::format("[{}/{}] {}\n", done_, total_, what) << std::flush;
  }
}

void Progress::draw() {
  constexpr int kWidth = 30;
  const double elapsed = time::SteadyClock::steady_now_s() - start_s_;
  const int filled = total_ == 0 ? kWidth : static_cast<int>(kWidth * done_ / total_);
  std::string eta = "--:--";
  if (done_ > 0) eta = clock_text(run_wall_s_ / static_cast<double>(done_) * static_cast<double>(total_ - done_) / parallel_);
  out_ << fmt::format("\r[{}{}] {}/{} runs, {} failed, {} elapsed, ETA {}  ", std::string(filled, '#'),
                      std::string(kWidth - filled, '.'), done_, total_, failed_, clock_text(elapsed), eta)
       << std::flush;
}

void Progress::close() {
  if (terminal_ && total_ > 0) out_ << "\n";
  out_ << fmt::format("{} runs, {} failed, {} wall\n", done_, failed_,
                      clock_text(time::SteadyClock::steady_now_s() - start_s_))
       << std::flush;
}

}  // namespace teleprog::sweep
