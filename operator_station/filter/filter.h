#pragma once
// One kinesthetic-filter step (seed §6): the operator's incremental displacement of the slave
// wrist, the active constraints and the selected mode give the allowed displacement, which is
// applied to the virtual world and, through backdriving, to the master (§6.3.3).
//
// Frames: delta_E is in the end-effector frame E (the seed's convention for Δd, Eq. 2); X_WE is
// the current wrist pose; constraints are in W (contact.h). The modes work in W at the wrist
// (modes.h); the result is returned both in E (for World::step(Displacement)) and in W.

#include "operator_station/filter/modes.h"

#include <cstdint>
#include <vector>

namespace teleprog::filter {

/// The elementary classes of motion of §6.1.
enum class Mode : std::uint8_t {
  free_general,             ///< §6.2 (t, r)
  free_freeze_position,     ///< §6.2 (0, r)
  free_freeze_orientation,  ///< §6.2 (t, 0)
  freeze,                   ///< §6.3.5 (0, 0): the default on every new contact
  slide,                    ///< §6.3.6 (one constraint), §6.3.7 (several)
  pivot,                    ///< §6.3.8 (one constraint), §6.3.9 (two)
  push,                     ///< §6.4.1 (one other constraint), §6.4.2 sliding pushes (several)
  push_align,               ///< §6.4.2 aligning pushes: the two-contact pivot of the pushed object
};
const char* to_string(Mode m);
/// True for the three §6.2 modes.
bool is_free(Mode m);

/// Pushing state (set by ModeController when pushing starts). While pushing, the pushed object
/// is rigidly attached to E, so the world's constraints are those of the pushed object.
struct PushState {
  bool active = false;
  int pushed_object = -1;            ///< world body index of the pushed object
  Vector3 n_p_W = Vector3::UnitX();  ///< pushing contact normal at entry (from PO towards MO)
  double mu = 0.5;                   ///< friction coefficient of the sliding contact
  /// The pushing contact point at entry, from E's origin in E's axes: it rides with E while
  /// pushing (where the pushing frame of the commands sits).
  Vector3 p_EoC_E = Vector3::Zero();
};

struct FilterInput {
  Displacement delta_E;          ///< operator's wrist displacement, in E
  Pose X_WE = Pose::Identity();  ///< current wrist pose
  ConstraintSet constraints;     ///< Eq. 11, from the last world step
  Mode mode = Mode::free_general;
  FilterParams params;
  PushState push;
  /// World body indices of objects the task information marks pushable (§4.7, §6.4.1): a
  /// decisive push against one of their faces requests pushing.
  std::vector<int> pushable_objects;
};

enum class FilterEventKind : std::uint8_t {
  contact_break_intended,  ///< the filtered motion leaves constraint `index` (decisive action)
  push_enter_request,      ///< decisive push into pushable constraint `index` (§6.4.1)
  push_exit_request,       ///< decisive pull away from the pushing contact
};
const char* to_string(FilterEventKind k);

struct FilterEvent {
  FilterEventKind kind = FilterEventKind::contact_break_intended;
  int index = -1;  ///< constraint index in FilterInput::constraints (-1 when none applies)
};

struct FilterOutput {
  Displacement filtered;    ///< allowed wrist displacement, in E
  Displacement filtered_W;  ///< the same in W at the wrist (modes.h convention)
  FilterStatus status = FilterStatus::ok;
  const char* reason = "";  ///< for conditions_unmet: the failed condition (static string)
  std::vector<FilterEvent> events;
};

/// The E -> W-at-wrist conversion of a displacement and back (exact, App. A.3).
Displacement to_world(const Displacement& delta_E, const Matrix3& R_WE);
Displacement to_end_effector(const Displacement& delta_W, const Matrix3& R_WE);

/// The sliding (support) constraint while pushing: the face/face constraint with the largest
/// angle to n_p (§6.4.1 needs α > α_min). -1 when there is no face/face constraint.
int support_constraint(const ConstraintSet& c, const Vector3& n_p_W);

/// One filter step. Never throws; `out` is overwritten (its event vector keeps its capacity, so
/// steady-state calls do not allocate).
void filter_step(const FilterInput& in, FilterOutput& out);
FilterOutput filter_step(const FilterInput& in);

}  // namespace teleprog::filter
