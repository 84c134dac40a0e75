#pragma once
// The on-line task dialogue (seed §4.7): while she works, the operator corrects the task
// information of her model — which objects may be grasped (movable) or pushed (pushable), and the
// wanted and unwanted collision lists (§5.6) — and the virtual world uses it from the next cycle.
// Every edit passes the checks the scenario file's loader makes (common/scenario:
// task_flags_error, pair_error) and names the field at fault.
//
//   session::TaskEdit e;
//   e.kind = session::TaskEdit::Kind::kAddWanted;
//   e.pair = {"tool", "block"};
//   session.edit_task(e);   // throws std::invalid_argument "task edit add_wanted: pair[1]: ..."
//
// Lists. As in the file, a scene without lists uses the defaults (the held object vs every
// other object wanted, other moving bodies unwanted; docs/scene_schema.md); once it has lists they
// replace the defaults. The first pair added to a scene without lists therefore starts from the
// defaults' pairs while the hand holds nothing: the tool vs every scene object, wanted (but for
// the pair being added, which goes where the operator puts it).

#include "operator_station/world/scene.h"

#include <string>
#include <vector>

namespace teleprog::session {

struct TaskEdit {
  enum class Kind : std::uint8_t { kSetFlags, kAddWanted, kRemoveWanted, kAddUnwanted, kRemoveUnwanted };
  Kind kind = Kind::kSetFlags;
  std::string object;     ///< kSetFlags: the scene object
  bool movable = false;   ///< kSetFlags: can be grasped (fixed = neither movable nor pushable)
  bool pushable = false;  ///< kSetFlags: can be pushed
  world::NamePair pair;   ///< the list edits: two body names of the virtual world
};
/// "set_flags", "add_wanted", "remove_wanted", "add_unwanted", "remove_unwanted".
const char* to_string(TaskEdit::Kind kind);
/// The kind named `name`. @throws std::invalid_argument naming the value and the known names.
TaskEdit::Kind task_edit_kind(const std::string& name);

/// Applies `edit` to `scene` (the operator's model). `bodies` are the names the lists may use
/// (the scene objects and the tool), `tool` the tool's name, `on_E` the objects riding on E now
/// (held or pushed: they cannot become fixed).
/// @throws std::invalid_argument "task edit KIND: FIELD: reason" (unknown object, the tool's
/// flags, fixed and movable, a pair of one object, a pair already listed or not listed, an
/// object on E made fixed); the scene is then unchanged.
void apply_task_edit(world::Scene& scene, const TaskEdit& edit, const std::vector<std::string>& bodies,
                     const std::string& tool, const std::vector<std::string>& on_E);

}  // namespace teleprog::session
