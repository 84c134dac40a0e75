// The monitored pairs built from the collision lists (seed §5.6) and the bodies' placements.
#include "operator_station/world/detail/pairs.h"
#include "../test_shapes.h"

#include <gtest/gtest.h>

namespace teleprog::world::detail {
namespace {

using test::make;

// table, wall (fixed), block (movable, two pieces), a link on frame 1, a palm on E.
struct Fixture {
  WorldModel model;
  std::vector<BodyPlacement> placement;
  Fixture() : model(scene(), WorldParams{}) {
    const FrameId f = model.add_frame("link_frame");
    model.add_moving_body("link", f, Pose::Identity(), {Polyhedron::box({0.1, 0.1, 0.2})});
    model.add_moving_body("palm", kEndEffector, Pose::Identity(), {Polyhedron::box({0.1, 0.1, 0.02})});
    for (const auto& b : model.bodies()) placement.push_back(b.placement);
  }
  static Scene scene() {
    Scene s;
    s.objects.push_back(test::object("table", Polyhedron::box({1, 1, 0.1}), make({0, 0, -0.05})));
    s.objects.push_back(test::object("wall", Polyhedron::box({0.1, 1, 1}), make({0.5, 0, 0.5})));
    Object block = test::object("block", Polyhedron::box({0.1, 0.1, 0.1}), make({0, 0, 0.05}), false);
    block.pieces = {Polyhedron::box({0.05, 0.1, 0.1}), Polyhedron::box({0.05, 0.1, 0.1})};
    s.objects.push_back(block);
    return s;
  }
  int body(const char* name) const { return model.find_body(name); }
  void carry_block() { placement[static_cast<std::size_t>(body("block"))].frame = kEndEffector; }
  std::vector<MonitoredPair> pairs(const Monitoring& lists, int held = -1) const {
    std::vector<MonitoredPair> out;
    build_pairs(model, placement, lists, held, out);
    return out;
  }
};

TEST(MonitoredPairs, EveryPiecePairIsMonitoredWithTheMovingBodyFirst) {
  Fixture f;
  f.carry_block();
  const auto pairs = f.pairs({{{"table", "block"}}, {}, true});
  ASSERT_EQ(pairs.size(), 2u);  // two pieces of the block, one of the table
  for (const auto& p : pairs) {
    EXPECT_EQ(p.moving_body, f.body("block"));
    EXPECT_EQ(p.env_body, f.body("table"));
    EXPECT_TRUE(p.wanted);
  }
  EXPECT_NE(pairs[0].moving_shape, pairs[1].moving_shape);
}

TEST(MonitoredPairs, APairListedAsWantedAndUnwantedIsUnwantedAndCountsOnce) {
  Fixture f;
  f.carry_block();
  const auto pairs = f.pairs({{{"block", "wall"}, {"block", "wall"}}, {{"wall", "block"}}, true});
  ASSERT_EQ(pairs.size(), 2u);
  for (const auto& p : pairs) EXPECT_FALSE(p.wanted);
}

TEST(MonitoredPairs, PairsThatCannotMoveRelativeToEachOtherAreLeftOut) {
  Fixture f;
  f.carry_block();
  // table/wall: both fixed; palm/block: both on E; link/block wanted: two moving bodies.
  EXPECT_TRUE(f.pairs({{{"table", "wall"}, {"link", "block"}}, {{"palm", "block"}}, true}).empty());
  // Unwanted, the link and the block (on different frames) are checked with both moving.
  EXPECT_EQ(f.pairs({{}, {{"link", "block"}}, true}).size(), 2u);
}

TEST(MonitoredPairs, TheDefaultListsMakeTheMoWantedAndTheOtherMovingBodiesUnwanted) {
  Fixture f;
  f.carry_block();
  int wanted = 0, unwanted = 0;
  for (const auto& p : f.pairs({}, f.body("block"))) {
    EXPECT_NE(f.placement[static_cast<std::size_t>(p.moving_body)].frame, kEnvironment);
    EXPECT_EQ(f.placement[static_cast<std::size_t>(p.env_body)].frame, kEnvironment);
    (p.wanted ? wanted : unwanted) += 1;
    EXPECT_EQ(p.wanted, p.moving_body == f.body("block"));
  }
  EXPECT_EQ(wanted, 4);    // block pieces x {table, wall}
  EXPECT_EQ(unwanted, 4);  // {link, palm} x {table, wall}
}

TEST(MonitoredPairs, AnUnknownNameIsRejectedNamingItsList) {
  Fixture f;
  try {
    f.pairs({{}, {{"link", "tabel"}}, true});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object 'tabel' in the unwanted collision list"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleprog::world::detail
