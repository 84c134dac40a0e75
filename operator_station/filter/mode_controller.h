#pragma once
// The motion-mode state machine of seed §6.1, §6.3.4-6.3.5 and §6.4.1 around filter_step:
//  - free modes (§6.2) while there is no constraint; the operator picks the free sub-mode;
//  - every new contact (a new MO/environment object pair, or more contacts with the same pair)
//    freezes the motion (§6.3.5) until the operator selects slide or pivot;
//  - contact-type changes within a pair (vertex -> edge -> face during a pivot) are not new
//    contacts: the seed transitions through them "with no burden to the operator" (§5.7);
//  - lowering the contact order needs a decisive action (the filters' ε and ξ thresholds);
//  - losing every contact returns to the remembered free sub-mode;
//  - a decisive push against a pushable object's face enters pushing (the station then attaches
//    the pushed object to E), a decisive pull ends it (the station releases it). New contacts of
//    the pushed object do not freeze (§6.4.2 multi-contact pushing).
// The controller is a plain object: no clock, thread or I/O.

#include "operator_station/filter/filter.h"

#include <utility>
#include <vector>

namespace teleprog::filter {

enum class ControllerEventKind : std::uint8_t {
  new_contact_frozen,  ///< a new contact appeared: mode set to freeze
  contact_broken,      ///< a contact pair disappeared, others remain
  contact_lost,        ///< no contact remains: back to the free sub-mode
  mode_selected,       ///< an operator selection was applied
  mode_refused,        ///< an operator selection was refused (reason says why)
  push_started,        ///< attach `object` to E (World::grasp) and push
  push_ended,          ///< release `object` (World::release)
};
const char* to_string(ControllerEventKind k);

struct ControllerEvent {
  ControllerEventKind kind = ControllerEventKind::mode_selected;
  Mode mode = Mode::free_general;  ///< mode after the event
  int object = -1;                 ///< world body index involved, when any
  const char* reason = "";
};

class ModeController {
 public:
  explicit ModeController(const FilterParams& params = {});

  Mode mode() const { return mode_; }
  /// The §6.2 sub-mode used whenever there is no contact.
  Mode free_mode() const { return free_mode_; }
  const PushState& push() const { return input_.push; }
  const FilterParams& params() const { return input_.params; }
  void set_params(const FilterParams& p) { input_.params = p; }

  /// Task information (§4.7): `object` (world body index) is pushable with sliding friction mu.
  void set_pushable(int object, double mu);

  /// Operator selection (the hand-held push buttons); applied at the next step(). Free modes are
  /// applied when there is no contact and otherwise remembered for when contact is lost; contact
  /// modes need a contact; push is entered by a decisive push, not selected; push_align only
  /// while pushing (and push to return from it).
  void select(Mode requested);

  /// One Cartesian cycle: observe the constraints of the last world step (new contacts freeze,
  /// lost contacts return to free), apply a pending selection, filter delta_E (in E) at pose X_WE
  /// and act on the filter's push requests. Returns the filter output (valid until the next
  /// call); events() lists what changed in this cycle.
  const FilterOutput& step(const Displacement& delta_E, const Pose& X_WE,
                           const ConstraintSet& constraints);
  const std::vector<ControllerEvent>& events() const { return events_; }

  /// Observes the constraints of a world step right away (new contacts freeze, lost contacts
  /// return to free) so mode() is current before the next step(); idempotent, and step() makes
  /// the same observation itself. Events are appended to events().
  void update_contacts(const ConstraintSet& constraints) { observe(constraints); }

  /// Forgets the contact history and returns to the free sub-mode (teleport, reset).
  void reset();
  /// Continues pushing with `state` (its pushed_object a body index of the current world), e.g.
  /// after the station rebuilt its world with the pushed object attached. @throws
  /// std::invalid_argument when state is not active or names no object.
  void resume_push(const PushState& state);

 private:
  void observe(const ConstraintSet& constraints);
  void apply_selection(bool in_contact);
  void start_push(const Constraint& c);
  void end_push();
  void emit(ControllerEventKind k, int object = -1, const char* reason = "");

  Mode mode_ = Mode::free_general;
  Mode free_mode_ = Mode::free_general;
  bool has_pending_ = false;
  Mode pending_ = Mode::free_general;
  std::vector<std::pair<long long, int>> pairs_, scratch_;  // (object1, object2) key -> count
  std::vector<std::pair<int, double>> pushable_;
  FilterInput input_;
  FilterOutput output_;
  std::vector<ControllerEvent> events_;
};

}  // namespace teleprog::filter
