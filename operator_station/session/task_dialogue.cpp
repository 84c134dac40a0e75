#include "operator_station/session/task_dialogue.h"

#include "common/scenario/scenario.h"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace teleprog::session {
namespace {

constexpr std::array<const char*, 5> kKindNames = {"set_flags", "add_wanted", "remove_wanted", "add_unwanted",
                                                   "remove_unwanted"};

[[noreturn]] void fail(const TaskEdit& e, const std::string& field, const std::string& why) {
  throw std::invalid_argument(std::string("task edit ") + to_string(e.kind) + ": " + field + ": " + why);
}

bool contains(const std::vector<std::string>& names, const std::string& n) {
  return std::find(names.begin(), names.end(), n) != names.end();
}

std::string known(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

bool same_pair(const world::NamePair& a, const world::NamePair& b) {
  return (a.first == b.first && a.second == b.second) || (a.first == b.second && a.second == b.first);
}

void set_flags(world::Scene& scene, const TaskEdit& e, const std::string& tool, const std::vector<std::string>& on_E) {
  if (e.object == tool) fail(e, "object", "'" + tool + "' is the station's tool (its flags are fixed)");
  world::Object* o = nullptr;
  for (auto& obj : scene.objects) {
    if (obj.name == e.object) o = &obj;
  }
  if (o == nullptr) {
    std::vector<std::string> names;
    for (const auto& obj : scene.objects) names.push_back(obj.name);
    fail(e, "object", "unknown object '" + e.object + "' (the scene has: " + known(names) + ")");
  }
  const bool fixed = !e.movable && !e.pushable;
  if (const std::string why = scenario::task_flags_error(fixed, e.movable, e.pushable); !why.empty()) {
    fail(e, "fixed", why);
  }
  if (fixed && contains(on_E, e.object)) {
    fail(e, "movable", "'" + e.object + "' rides on the hand (held or pushed): release it before making it fixed");
  }
  o->fixed = fixed;
  o->movable = e.movable;
  o->pushable = e.pushable;
}

void edit_list(world::Scene& scene, const TaskEdit& e, const std::vector<std::string>& bodies, const std::string& tool) {
  const bool wanted = e.kind == TaskEdit::Kind::kAddWanted || e.kind == TaskEdit::Kind::kRemoveWanted;
  const bool add = e.kind == TaskEdit::Kind::kAddWanted || e.kind == TaskEdit::Kind::kAddUnwanted;
  const std::string list_name = wanted ? "wanted" : "unwanted";
  if (!contains(bodies, e.pair.first)) fail(e, "pair[0]", "unknown object '" + e.pair.first + "' (known: " + known(bodies) + ")");
  if (!contains(bodies, e.pair.second)) fail(e, "pair[1]", "unknown object '" + e.pair.second + "' (known: " + known(bodies) + ")");
  if (const std::string why = scenario::pair_error(e.pair.first, e.pair.second); !why.empty()) fail(e, "pair", why);
  if (add && scene.wanted.empty() && scene.unwanted.empty()) {
    for (const auto& o : scene.objects) {  // the defaults (header), but for the pair being edited
      if (!same_pair({tool, o.name}, e.pair)) scene.wanted.emplace_back(tool, o.name);
    }
  }
  std::vector<world::NamePair>& list = wanted ? scene.wanted : scene.unwanted;
  std::vector<world::NamePair>& other = wanted ? scene.unwanted : scene.wanted;
  const auto in = [&](const std::vector<world::NamePair>& l) {
    return std::find_if(l.begin(), l.end(), [&](const world::NamePair& p) { return same_pair(p, e.pair); });
  };
  if (add) {
    if (in(list) != list.end()) fail(e, "pair", "[" + e.pair.first + ", " + e.pair.second + "] is in the " + list_name + " list already");
    if (in(other) != other.end()) {
      fail(e, "pair", "[" + e.pair.first + ", " + e.pair.second + "] is in the " + (wanted ? "unwanted" : "wanted") +
                          " list (remove it there first)");
    }
    list.push_back(e.pair);
    return;
  }
  const auto it = in(list);
  if (it == list.end()) fail(e, "pair", "[" + e.pair.first + ", " + e.pair.second + "] is not in the " + list_name + " list");
  list.erase(it);
}

}  // namespace

const char* to_string(TaskEdit::Kind kind) { return kKindNames.at(static_cast<std::size_t>(kind)); }

TaskEdit::Kind task_edit_kind(const std::string& name) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i) {
    if (name == kKindNames[i]) return static_cast<TaskEdit::Kind>(i);
  }
  throw std::invalid_argument("unknown task edit '" + name +
                              "' (expected set_flags, add_wanted, remove_wanted, add_unwanted or remove_unwanted)");
}

void apply_task_edit(world::Scene& scene, const TaskEdit& edit, const std::vector<std::string>& bodies,
                     const std::string& tool, const std::vector<std::string>& on_E) {
  world::Scene changed = scene;  // unchanged on a throw
  if (edit.kind == TaskEdit::Kind::kSetFlags) {
    set_flags(changed, edit, tool, on_E);
  } else {
    edit_list(changed, edit, bodies, tool);
  }
  scene = std::move(changed);
}

}  // namespace teleprog::session
