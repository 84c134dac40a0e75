// The on-line task dialogue's checks: the scenario file's rules (fixed vs movable/pushable, a pair
// of two objects), names that must exist, lists that must (not) hold the pair, and an object on
// the hand that cannot become fixed. A refused edit leaves the scene as it was.
#include "operator_station/session/task_dialogue.h"

#include <gtest/gtest.h>

namespace teleprog::session {
namespace {

world::Scene scene() {
  world::Scene s;
  for (const char* n : {"table", "block"}) {
    world::Object o;
    o.name = n;
    o.shape = world::Polyhedron::box(geometry::Vector3(0.1, 0.1, 0.1));
    s.objects.push_back(o);
  }
  return s;
}

const std::vector<std::string> kBodies = {"table", "block", "tool"};

std::string refusal(world::Scene& s, const TaskEdit& e, const std::vector<std::string>& on_E = {}) {
  try {
    apply_task_edit(s, e, kBodies, "tool", on_E);
  } catch (const std::invalid_argument& x) {
    return x.what();
  }
  return "";
}

TaskEdit flags(const std::string& object, bool movable, bool pushable) {
  TaskEdit e;
  e.object = object;
  e.movable = movable;
  e.pushable = pushable;
  return e;
}

TaskEdit pair(TaskEdit::Kind kind, const std::string& a, const std::string& b) {
  TaskEdit e;
  e.kind = kind;
  e.pair = {a, b};
  return e;
}

TEST(TaskDialogue, FlagsFollowTheFilesRule) {
  world::Scene s = scene();
  EXPECT_EQ(refusal(s, flags("block", true, false)), "");
  EXPECT_FALSE(s.find("block")->fixed);
  EXPECT_TRUE(s.find("block")->movable);
  EXPECT_EQ(refusal(s, flags("block", false, false)), "");
  EXPECT_TRUE(s.find("block")->fixed);
  EXPECT_EQ(refusal(s, flags("chair", true, false)), "task edit set_flags: object: unknown object 'chair' (the scene has: table, block)");
  EXPECT_NE(refusal(s, flags("tool", true, false)).find("object: 'tool' is the station's tool"), std::string::npos);
  EXPECT_NE(refusal(s, flags("block", false, false), {"block"}).find("movable: 'block' rides on the hand"), std::string::npos);
}

TEST(TaskDialogue, PairsNeedTwoKnownObjectsAndAreAddedOnceAndRemovedWhenListed) {
  world::Scene s = scene();
  EXPECT_EQ(refusal(s, pair(TaskEdit::Kind::kAddUnwanted, "tool", "table")), "");
  // The first pair of a scene without lists starts from the defaults' pairs for the tool (but
  // the one the operator puts elsewhere).
  EXPECT_EQ(s.wanted, (std::vector<world::NamePair>{{"tool", "block"}}));
  EXPECT_EQ(s.unwanted, (std::vector<world::NamePair>{{"tool", "table"}}));
  EXPECT_NE(refusal(s, pair(TaskEdit::Kind::kAddWanted, "tool", "table")).find("is in the unwanted list (remove it there first)"), std::string::npos);
  EXPECT_NE(refusal(s, pair(TaskEdit::Kind::kAddUnwanted, "table", "tool")).find("in the unwanted list already"), std::string::npos);
  EXPECT_EQ(refusal(s, pair(TaskEdit::Kind::kAddWanted, "block", "block")), "task edit add_wanted: pair: a pair needs two different objects");
  EXPECT_NE(refusal(s, pair(TaskEdit::Kind::kAddWanted, "block", "lamp")).find("pair[1]: unknown object 'lamp'"), std::string::npos);
  EXPECT_NE(refusal(s, pair(TaskEdit::Kind::kRemoveWanted, "table", "block")).find("is not in the wanted list"), std::string::npos);
  EXPECT_EQ(refusal(s, pair(TaskEdit::Kind::kRemoveUnwanted, "table", "tool")), "");  // order free
  EXPECT_TRUE(s.unwanted.empty());
}

TEST(TaskDialogue, ARefusedEditLeavesTheSceneAsItWas) {
  world::Scene s = scene();
  const std::size_t wanted = s.wanted.size();
  EXPECT_NE(refusal(s, pair(TaskEdit::Kind::kAddWanted, "tool", "lamp")), "");
  EXPECT_EQ(s.wanted.size(), wanted);
}

TEST(TaskDialogue, KindsAreNamedAsInTheProtocol) {
  EXPECT_EQ(task_edit_kind("remove_unwanted"), TaskEdit::Kind::kRemoveUnwanted);
  EXPECT_STREQ(to_string(TaskEdit::Kind::kAddWanted), "add_wanted");
  EXPECT_THROW(task_edit_kind("paint"), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::session
