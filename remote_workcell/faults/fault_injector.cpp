#include "remote_workcell/faults/fault_injector.h"

#include <cmath>
#include <stdexcept>

namespace teleprog::faults {

using control::Termination;

FaultInjector::FaultInjector(const scenario::FaultParams& params) : params_(params), rng_(params.seed) {
  if (!(params_.probability >= 0 && params_.probability <= 1)) {
    throw std::invalid_argument("faults.probability: must be in [0, 1], got " + std::to_string(params_.probability));
  }
  if (params_.probability > 0 && params_.kinds.empty()) {
    throw std::invalid_argument("faults.kinds: at least one kind is needed for a probability > 0");
  }
}

void FaultInjector::on_start(control::PrimitiveKind kind, bool inside_procedure) {
  pending_.reset();
  if (!enabled() || inside_procedure) return;
  if (kind != control::PrimitiveKind::kMove && kind != control::PrimitiveKind::kSlide &&
      kind != control::PrimitiveKind::kPivot) {
    return;
  }
  ++candidates_;
  // Three draws per candidate whatever the outcome, so that one motion's fault does not shift
  // the next motion's draws.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double fails = u(rng_), which = u(rng_), where = u(rng_);
  if (fails >= params_.probability) return;
  const auto k = std::min(params_.kinds.size() - 1, static_cast<std::size_t>(which * static_cast<double>(params_.kinds.size())));
  pending_ = Pending{params_.kinds[k], 0.2 + 0.6 * where};
}

std::optional<std::string> FaultInjector::trip_due(double elapsed_s, double planned_s) {
  if (!pending_ || pending_->kind != scenario::FaultKind::kUnexpectedContact) return std::nullopt;
  if (elapsed_s < pending_->at_fraction * planned_s) return std::nullopt;
  pending_.reset();
  ++injected_;
  return "injected fault: unexpected contact at " + std::to_string(static_cast<int>(std::lround(elapsed_s * 1000))) +
         " ms of the motion; holding position";
}

void FaultInjector::on_finish(control::Report& report) {
  if (!pending_) return;
  const bool guard = pending_->kind == scenario::FaultKind::kGuardNotMet;
  pending_.reset();
  if (!guard || !control::succeeded(report.termination)) return;  // a real failure came first
  ++injected_;
  report.termination = Termination::kGuardNotMet;
  report.message = "injected fault: guard not met (the motion's terminating event never came)";
}

}  // namespace teleprog::faults
