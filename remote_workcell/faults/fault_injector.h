#pragma once
// The workcell's fault injector (experiments on seed §4.10 Eq. 3, docs/experiments.md): with the
// per-motion probability of scenario::FaultParams it turns an elementary motion into a remote
// error, so that n, the commands executed per error, is set by the experiment (n = 1 / p on
// average with guard_not_met). Two kinds, as the seed's §4.8-4.9 errors:
//  - guard not met: the motion runs to its planned end and is then reported failed as a guarded
//    motion whose terminating event never came (control::Termination::kGuardNotMet);
//  - unexpected contact: the motion stops at a point of its plan drawn uniformly in [0.2, 0.8] of
//    its planned time, holding the commanded pose as a small static safety trip does
//    (control::Termination::kSafetyHold).
// Either goes through the interpreter like any failure: the queue is discarded, the workcell halts
// and the error report goes out. Only the physics is left alone: there is no obstacle.
//
// A plain step object fed by the workcell runner at three points of a primitive's life; the same
// seed and the same sequence of motions give the same faults.
//
//   faults::FaultInjector injector(scenario.workcell.faults);
//   on start:    injector.on_start(primitive.kind, interpreter.inserting());
//   every step:  if (auto why = injector.trip_due(controller.elapsed_s(), controller.planned_s()))
//                  controller.trip(control::Termination::kSafetyHold, *why, input);
//   on finish:   injector.on_finish(report);   // a guard not met rewrites a success

#include "common/scenario/scenario.h"
#include "remote_workcell/control/hybrid_controller.h"

#include <cstdint>
#include <optional>
#include <random>
#include <string>

namespace teleprog::faults {

class FaultInjector {
 public:
  /// @throws std::invalid_argument for a probability outside [0, 1] or no kinds with p > 0.
  explicit FaultInjector(const scenario::FaultParams& params);

  /// A primitive starts. Motions (Move, Slide, Pivot) outside an autonomous Insert are the
  /// candidates: each draws whether it fails, and how.
  void on_start(control::PrimitiveKind kind, bool inside_procedure);
  /// While the primitive runs: the message of an unexpected contact that strikes now (once).
  std::optional<std::string> trip_due(double elapsed_s, double planned_s);
  /// The primitive ended with `report`: a guard-not-met fault turns its success into the failure.
  void on_finish(control::Report& report);

  bool enabled() const { return params_.probability > 0; }
  std::uint64_t candidates() const { return candidates_; }  ///< motions that drew
  std::uint64_t injected() const { return injected_; }      ///< faults that took effect

 private:
  struct Pending {
    scenario::FaultKind kind;
    double at_fraction;  ///< unexpected contact: where in the planned time it strikes
  };
  scenario::FaultParams params_;
  std::mt19937_64 rng_;
  std::optional<Pending> pending_;
  std::uint64_t candidates_ = 0;
  std::uint64_t injected_ = 0;
};

}  // namespace teleprog::faults
