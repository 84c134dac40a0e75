#pragma once
// The sweep's progress: on a terminal a bar redrawn in place with the runs done, the failures,
// the time so far and the estimated time to go; elsewhere (a log, CI, a batch job) one plain line
// per finished run. The estimate is the mean wall time per finished run times the runs left,
// divided by the runs in parallel.
//
//   Progress p(std::cerr, 40, /*terminal=*/isatty(2), 2);
//   p.finished("fig1 move-and-wait tau 5 s motions 60: ok, 1282.0 s", false, 2.4);
//   p.close();

#include <ostream>
#include <string>

namespace teleprog::sweep {

class Progress {
 public:
  Progress(std::ostream& out, std::size_t total, bool terminal, int parallel);
  /// A run ended: `what` names it and its result.
  void finished(const std::string& what, bool failed, double wall_s);
  /// Ends the bar's line (a terminal) and prints the totals.
  void close();

  /// "1:02:03" or "4:05".
  static std::string clock_text(double seconds);

 private:
  void draw();
  std::ostream& out_;
  std::size_t total_, done_ = 0, failed_ = 0;
  bool terminal_;
  int parallel_;
  double start_s_;
  double run_wall_s_ = 0;
};

}  // namespace teleprog::sweep
