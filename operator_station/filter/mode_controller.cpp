#include "operator_station/filter/mode_controller.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace teleprog::filter {

const char* to_string(ControllerEventKind k) {
  switch (k) {
    case ControllerEventKind::new_contact_frozen: return "new_contact_frozen";
    case ControllerEventKind::contact_broken: return "contact_broken";
    case ControllerEventKind::contact_lost: return "contact_lost";
    case ControllerEventKind::mode_selected: return "mode_selected";
    case ControllerEventKind::mode_refused: return "mode_refused";
    case ControllerEventKind::push_started: return "push_started";
    case ControllerEventKind::push_ended: return "push_ended";
  }
  return "?";
}

ModeController::ModeController(const FilterParams& params) { input_.params = params; }

void ModeController::set_pushable(int object, double mu) {
  for (auto& p : pushable_) {
    if (p.first == object) {
      p.second = mu;
      return;
    }
  }
  pushable_.emplace_back(object, mu);
  input_.pushable_objects.push_back(object);
}

void ModeController::select(Mode requested) {
  has_pending_ = true;
  pending_ = requested;
}

void ModeController::reset() {
  pairs_.clear();
  if (input_.push.active) end_push();
  mode_ = free_mode_;
  has_pending_ = false;
}

void ModeController::emit(ControllerEventKind k, int object, const char* reason) {
  events_.push_back({k, mode_, object, reason});
}

void ModeController::observe(const ConstraintSet& constraints) {
  scratch_.clear();
  for (const Constraint& c : constraints) {
    const long long key = (static_cast<long long>(c.object1) << 32) ^ static_cast<unsigned>(c.object2);
    auto it = std::find_if(scratch_.begin(), scratch_.end(), [&](const auto& p) { return p.first == key; });
    if (it == scratch_.end()) {
      scratch_.emplace_back(key, 1);
    } else {
      ++it->second;
    }
  }
  bool fresh = false, broken = false;
  int fresh_object = -1, broken_object = -1;
  for (const auto& now : scratch_) {
    auto it = std::find_if(pairs_.begin(), pairs_.end(), [&](const auto& p) { return p.first == now.first; });
    if (it == pairs_.end() || it->second < now.second) {
      fresh = true;
      fresh_object = static_cast<int>(static_cast<unsigned>(now.first & 0xffffffff));
    }
  }
  for (const auto& before : pairs_) {
    auto it = std::find_if(scratch_.begin(), scratch_.end(), [&](const auto& p) { return p.first == before.first; });
    if (it == scratch_.end()) broken = true, broken_object = static_cast<int>(before.first & 0xffffffff);
  }
  pairs_.swap(scratch_);

  const bool pushing = mode_ == Mode::push || mode_ == Mode::push_align;
  if (constraints.empty()) {
    if (pushing) end_push();
    if (!is_free(mode_)) {
      mode_ = free_mode_;
      emit(ControllerEventKind::contact_lost, broken_object);
    }
    return;
  }
  if (pushing) return;  // §6.4.2: the pushed object's contacts are handled by the push filters
  if (fresh) {
    mode_ = Mode::freeze;
    emit(ControllerEventKind::new_contact_frozen, fresh_object);
  } else if (broken) {
    emit(ControllerEventKind::contact_broken, broken_object);
  }
}

void ModeController::apply_selection(bool in_contact) {
  if (!has_pending_) return;
  has_pending_ = false;
  const Mode m = pending_;
  const bool pushing = mode_ == Mode::push || mode_ == Mode::push_align;
  if (is_free(m)) {
    free_mode_ = m;
    if (in_contact) {
      emit(ControllerEventKind::mode_refused, -1,
           "in contact: the free sub-mode applies once every contact is broken");
      return;
    }
    mode_ = m;
    emit(ControllerEventKind::mode_selected);
    return;
  }
  if (m == Mode::push) {
    if (mode_ == Mode::push_align) {
      mode_ = Mode::push;
      emit(ControllerEventKind::mode_selected);
    } else {
      emit(ControllerEventKind::mode_refused, -1,
           "pushing is entered by a decisive push against a pushable object");
    }
    return;
  }
  if (m == Mode::push_align) {
    if (!pushing) {
      emit(ControllerEventKind::mode_refused, -1, "push_align needs pushing mode");
      return;
    }
    mode_ = m;
    emit(ControllerEventKind::mode_selected);
    return;
  }
  // freeze, slide, pivot
  if (!in_contact) {
    emit(ControllerEventKind::mode_refused, -1, "contact modes need a contact");
    return;
  }
  if (pushing) {
    emit(ControllerEventKind::mode_refused, -1, "pushing ends by a decisive pull");
    return;
  }
  mode_ = m;
  emit(ControllerEventKind::mode_selected);
}

void ModeController::start_push(const Constraint& c) {
  double mu = 0.5;
  for (const auto& p : pushable_) {
    if (p.first == c.object2) mu = p.second;
  }
  input_.push.active = true;
  input_.push.pushed_object = c.object2;
  input_.push.n_p_W = c.n_W.normalized();
  input_.push.mu = mu;
  input_.push.p_EoC_E = input_.X_WE.linear().transpose() * c.p_EoC_W;
  mode_ = Mode::push;
  emit(ControllerEventKind::push_started, c.object2);
}

void ModeController::resume_push(const PushState& state) {
  if (!state.active || state.pushed_object < 0) {
    throw std::invalid_argument("resume_push: the push state is not active (pushed_object " +
                                std::to_string(state.pushed_object) + ")");
  }
  input_.push = state;
  mode_ = Mode::push;
}

void ModeController::end_push() {
  const int object = input_.push.pushed_object;
  input_.push = PushState{};
  mode_ = Mode::freeze;
  emit(ControllerEventKind::push_ended, object);
}

const FilterOutput& ModeController::step(const Displacement& delta_E, const Pose& X_WE,
                                         const ConstraintSet& constraints) {
  events_.clear();
  observe(constraints);
  apply_selection(!constraints.empty());
  input_.delta_E = delta_E;
  input_.X_WE = X_WE;
  input_.constraints = constraints;  // reuses capacity
  input_.mode = mode_;
  filter_step(input_, output_);
  for (const FilterEvent& e : output_.events) {
    if (e.kind == FilterEventKind::push_enter_request && !input_.push.active && e.index >= 0) {
      start_push(constraints[static_cast<std::size_t>(e.index)]);
      // The pushed object is attached by the station before the next world step: no motion now.
      output_.filtered = Displacement{};
      output_.filtered_W = Displacement{};
      break;
    }
    if (e.kind == FilterEventKind::push_exit_request && input_.push.active) {
      end_push();
      break;
    }
  }
  return output_;
}

}  // namespace teleprog::filter
