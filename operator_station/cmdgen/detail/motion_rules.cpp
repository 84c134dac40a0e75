#include "operator_station/cmdgen/detail/motion_rules.h"

namespace teleprog::cmdgen::detail {

MotionKind motion_kind(MotionMode mode, bool in_contact) {
  if (mode == MotionMode::kFreeze) return MotionKind::kNone;
  if (!in_contact) return MotionKind::kFreeMove;
  switch (mode) {
    case MotionMode::kSlide: return MotionKind::kSlide;
    case MotionMode::kPivot: return MotionKind::kPivot;
    case MotionMode::kPush: return MotionKind::kPush;
    default: return MotionKind::kContactMove;
  }
}

EndGuard end_guard(MotionKind kind, Transition transition) {
  if (transition == Transition::kInto) {
    switch (kind) {
      case MotionKind::kFreeMove:
      case MotionKind::kContactMove: return EndGuard::kApproach;
      case MotionKind::kSlide: return EndGuard::kSlideInto;
      case MotionKind::kPivot: return EndGuard::kPivotInto;
      default: return EndGuard::kNone;
    }
  }
  if (transition == Transition::kSlideOff && kind == MotionKind::kSlide) return EndGuard::kSlideOff;
  return EndGuard::kNone;
}

std::array<bool, 6> carried_axes(MotionKind kind, const std::array<bool, 6>& force) {
  switch (kind) {
    case MotionKind::kSlide: return {!force[0], !force[1], !force[2], false, false, false};
    case MotionKind::kPivot: return {false, false, false, !force[3], !force[4], !force[5]};
    case MotionKind::kPush: return {true, true, true, false, false, false};
    default: return {true, true, true, true, true, true};
  }
}

std::array<bool, 6> filtered_dof(MotionKind kind, MotionMode mode, const std::array<bool, 6>& force) {
  if (kind == MotionKind::kFreeMove && mode == MotionMode::kFreeFrozenOrientation)
    return {true, true, true, false, false, false};
  if (kind == MotionKind::kFreeMove && mode == MotionMode::kFreeFrozenPosition)
    return {false, false, false, true, true, true};
  return carried_axes(kind, force);
}

bool timed(MotionKind kind, bool time_in_contact) {
  return kind == MotionKind::kFreeMove || time_in_contact;
}

bool turns_about_wrist(MotionKind kind) {
  return kind == MotionKind::kFreeMove || kind == MotionKind::kContactMove ||
         kind == MotionKind::kPush;
}

}  // namespace teleprog::cmdgen::detail
