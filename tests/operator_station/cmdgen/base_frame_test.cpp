// The station -> generator boundary in frames: the station's world is in W, the commands are in
// the robot base B (the language's KB). These tests mount the robot with a base translated AND
// rotated in W (X_WB != I), hand the generator each world step in B as the live session does
// (X_BE = X_BW * X_WE, contact_in_base, the push contact and the insertion axis turned into B),
// and check that the numbers sent are B's: the frame vectors are the W-frame ones moved by X_BW,
// everything stated in a task frame (motions, guards, the Insert axis) is unchanged, and the
// rules that prefer a direction of the world (the supporting surface is the one most opposed to
// gravity; W's y for a contact without an edge) follow W, not B's axes.

#include "operator_station/cmdgen/command_generator.h"

#include "common/lang/printer.h"
#include "tests/operator_station/cmdgen/cmdgen_test_util.h"
#include "tests/operator_station/cmdgen/scripted_history.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::cmdgen {
namespace {

using testing::expect_valid;
using testing::joined;
using testing::min_jerk;
using world::ContactType;
using world::FeatureType;

constexpr double kRate = 30.0;

// A base beside and above the table, tilted 60 degrees about W's x and turned 0.5 rad about z:
// B's z is (0.42, -0.76, 0.50) in W, so "up in B" is not up.
Pose tilted_base() {
  const Matrix3 R_WB = (Eigen::AngleAxisd(0.5, Vector3::UnitZ()) *
                        Eigen::AngleAxisd(1.05, Vector3::UnitX())).toRotationMatrix();
  return geometry::make_pose(R_WB, Vector3(0.3, -0.4, 0.25));
}

// One world step as the station's world records it: everything in W.
struct WorldStep {
  double t_s = 0.0;
  Pose X_WE = Pose::Identity();
  MotionMode mode = MotionMode::kFree;
  std::vector<world::Contact> contacts_W;
  std::optional<std::pair<Vector3, Vector3>> push_W;  // pushing contact point, normal
  std::optional<GripperEvent> gripper;
  std::optional<Vector3> insert_axis_W;
};

world::Contact contact_W(FeatureType t1, int i1, FeatureType t2, int i2, ContactType type,
                         const Vector3& p_W, const Vector3& n_W,
                         const Vector3& e_W = Vector3::Zero(), int object2 = 0) {
  world::Contact c;
  c.f1 = {1, t1, i1, world::Convexity::convex};
  c.f2 = {object2, t2, i2, world::Convexity::convex};
  c.type = type;
  c.p_W = c.c1_W = c.c2_W = p_W;
  c.n_W = n_W;
  c.e_W = e_W;
  return c;
}

// What StationSession::step hands the generator.
Sample handed_over(const WorldStep& w, const Pose& X_WB) {
  const Pose X_BW = X_WB.inverse();
  Sample s;
  s.t_s = w.t_s;
  s.X_BE = X_BW * w.X_WE;
  s.mode = w.mode;
  for (const auto& c : w.contacts_W) s.contacts.push_back(contact_in_base(c, X_BW));
  if (w.push_W) s.push = PushContact{X_BW * w.push_W->first, X_BW.linear() * w.push_W->second};
  s.gripper = w.gripper;
  if (w.insert_axis_W) {
    InsertRequest r;
    r.peg = "peg.tip";
    r.hole = "block.hole1";
    r.axis_B = X_BW.linear() * *w.insert_axis_W;
    r.depth_m = 0.03;
    r.clearance_m = 1e-4;
    s.insert = r;
  }
  return s;
}

std::vector<GeneratedStream> generate(const std::vector<WorldStep>& history, const Pose& X_WB) {
  CommandGenerator gen(GeneratorConfig{}, X_WB.linear().transpose());
  std::vector<Sample> samples;
  for (const auto& w : history) samples.push_back(handed_over(w, X_WB));
  return testing::run(gen, samples);
}

// The scripted slide-and-pivot task (its numbers are W's: it was written for a base at W's
// origin): approach with a guard, a vertex/face slide (no edge: n_y from W's y), a pivot onto
// the edge (§8.4.2), leave.
std::vector<WorldStep> scripted_task_W() {
  std::vector<WorldStep> h;
  for (const Sample& s : testing::slide_and_pivot_history(7).samples) {
    WorldStep w;
    w.t_s = s.t_s;
    w.X_WE = s.X_BE;
    w.mode = s.mode;
    for (const Contact& c : s.contacts)
      w.contacts_W.push_back(contact_W(c.f1.type, c.f1.index, c.f2.type, c.f2.index, c.type,
                                       c.p_B, c.n_B, c.e_B, c.f2.object));
    h.push_back(w);
  }
  return h;
}

// A block on the table against a wall facing -y slides 5 cm along the crease (x). Both contacts
// are face/face: the tie goes to the supporting surface, the table.
std::vector<WorldStep> corner_slide_W() {
  std::vector<WorldStep> h;
  for (int i = 0; i <= 30; ++i) {
    const Vector3 c(0.5 + 0.05 * min_jerk(i / 30.0), 0.2, 0.1);
    WorldStep w;
    w.t_s = i / kRate;
    w.X_WE = geometry::make_pose(Matrix3::Identity(), c + Vector3(0, -0.02, 0.1));
    w.mode = MotionMode::kSlide;
    w.contacts_W = {contact_W(FeatureType::face, 2, FeatureType::face, 0, ContactType::face_face,
                              c + Vector3(0, 0.02, 0.02), -Vector3::UnitY(), Vector3::Zero(), 7),
                    contact_W(FeatureType::face, 5, FeatureType::face, 0, ContactType::face_face,
                              c, Vector3::UnitZ())};
    h.push_back(w);
  }
  return h;
}

// MO pushes a block along W's +y on the table (§6.4.1), then moves up, grasps and asks for an
// Insert along W's -z.
std::vector<WorldStep> push_then_insert_W() {
  std::vector<WorldStep> h;
  for (int i = 0; i <= 30; ++i) {
    const double y = 0.04 * min_jerk(i / 30.0);
    WorldStep w;
    w.t_s = i / kRate;
    w.X_WE = geometry::make_pose(Matrix3::Identity(), Vector3(0.4, y, 0.2));
    w.mode = MotionMode::kPush;
    w.contacts_W = {contact_W(FeatureType::face, 0, FeatureType::face, 0, ContactType::face_face,
                              Vector3(0.4, y + 0.03, 0.1), Vector3::UnitZ())};
    w.push_W = {{Vector3(0.4, y, 0.12), -Vector3::UnitY()}};
    h.push_back(w);
  }
  for (int i = 1; i <= 30; ++i) {
    WorldStep w;
    w.t_s = (30 + i) / kRate;
    w.X_WE = geometry::make_pose(Matrix3::Identity(), Vector3(0.4, 0.04, 0.2 + 0.002 * i));
    h.push_back(w);
  }
  h.back().gripper = GripperEvent{GripperEvent::Kind::kGrasp, "peg.side1", "peg.side2"};
  WorldStep insert = h.back();
  insert.t_s += 1 / kRate;
  insert.gripper.reset();
  insert.insert_axis_W = -Vector3::UnitZ();
  h.push_back(insert);
  return h;
}

Vector3 vector_of(const lang::Arg& a) {
  if (a.form != lang::Arg::Form::kVector) return Vector3::Zero();  // the shorthand 0
  return Vector3(a.scalars[0].coef, a.scalars[1].coef, a.scalars[2].coef);
}

// The vector labels of a program and the frames made from them: (origin, x, y, z) in KB.
struct Frames {
  std::map<std::string, Vector3> vectors;
  std::vector<std::array<Vector3, 4>> frames;
};

Frames frames_of(const std::vector<GeneratedStream>& streams) {
  Frames f;
  for (const auto& g : streams) {
    for (const auto& c : g.commands) {
      if (c.op == lang::Op::kLabelVector) f.vectors[c.args[0].text] = vector_of(c.args[1]);
      if (c.op == lang::Op::kCreateFrame) {
        EXPECT_EQ(c.args[0].frame, "KB");
        f.frames.push_back({f.vectors.at(c.args[1].text), f.vectors.at(c.args[2].text),
                            f.vectors.at(c.args[3].text), f.vectors.at(c.args[4].text)});
      }
    }
  }
  return f;
}

// Lengths are sent to 1e-5 m and axes to 1e-6: two roundings (one per run) of a vector turned
// by X_WB stay within sqrt(3) * 1e-5 < 2e-5. Numbers in a task frame are the same up to double
// rounding, so their rounded values agree to one quantum at worst.
constexpr double kLengthTol = 2e-5;
constexpr double kAxisTol = 2e-6;

// `moved` (base at X_WB) states the same physical program as `at_origin` (base = W).
void expect_same_program_in_base(const std::vector<GeneratedStream>& at_origin,
                                 const std::vector<GeneratedStream>& moved, const Pose& X_WB) {
  ASSERT_EQ(at_origin.size(), moved.size());
  for (std::size_t s = 0; s < moved.size(); ++s) {
    ASSERT_EQ(at_origin[s].commands.size(), moved[s].commands.size())
        << "stream " << s << " at the origin:\n" << joined(at_origin[s]) << "moved:\n"
        << joined(moved[s]);
    for (std::size_t k = 0; k < moved[s].commands.size(); ++k) {
      const lang::Command& a = at_origin[s].commands[k];
      const lang::Command& b = moved[s].commands[k];
      ASSERT_EQ(a.op, b.op) << lang::print(a) << " vs " << lang::print(b);
      if (a.op == lang::Op::kLabelVector) continue;  // compared through the frames below
      ASSERT_EQ(a.args.size(), b.args.size());
      for (std::size_t i = 0; i < a.args.size(); ++i) {
        ASSERT_EQ(a.args[i].scalars.size(), b.args[i].scalars.size()) << lang::print(b);
        EXPECT_EQ(a.args[i].text, b.args[i].text) << lang::print(b);
        EXPECT_EQ(a.args[i].words, b.args[i].words) << lang::print(b);
        for (std::size_t j = 0; j < a.args[i].scalars.size(); ++j) {
          EXPECT_NEAR(a.args[i].scalars[j].coef, b.args[i].scalars[j].coef, kLengthTol)
              << lang::print(a) << " vs " << lang::print(b);
          EXPECT_EQ(a.args[i].scalars[j].symbol, b.args[i].scalars[j].symbol) << lang::print(b);
        }
      }
    }
  }
  const Frames fa = frames_of(at_origin), fb = frames_of(moved);
  ASSERT_EQ(fa.frames.size(), fb.frames.size());
  for (std::size_t i = 0; i < fa.frames.size(); ++i) {
    EXPECT_LT((X_WB * fb.frames[i][0] - fa.frames[i][0]).norm(), kLengthTol) << "frame " << i;
    for (std::size_t j = 1; j < 4; ++j)
      EXPECT_LT((X_WB.linear() * fb.frames[i][j] - fa.frames[i][j]).norm(), kAxisTol)
          << "frame " << i << " axis " << j;
  }
}

TEST(BaseFrame, TheSlideAndPivotTaskSendsTheSameProgramWhereverTheBaseIs) {
  const auto history = scripted_task_W();
  const auto at_origin = generate(history, Pose::Identity());
  const auto moved = generate(history, tilted_base());
  expect_same_program_in_base(at_origin, moved, tilted_base());
  expect_valid(moved);
}

TEST(BaseFrame, TheSupportingSurfaceIsTheOneOpposedToGravityInWNotUpInB) {
  // With this base the wall's normal has the larger component along B's z (0.76 against 0.50):
  // a tie-break on "up in B" would build the frame on the wall.
  const Pose X_WB = tilted_base();
  const auto moved = generate(corner_slide_W(), X_WB);
  expect_same_program_in_base(generate(corner_slide_W(), Pose::Identity()), moved, X_WB);
  const Frames f = frames_of(moved);
  ASSERT_EQ(f.frames.size(), 1u);
  const Vector3 z_W = X_WB.linear() * f.frames[0][3];
  EXPECT_LT((z_W - Vector3::UnitZ()).norm(), kAxisTol) << "the frame is on the table";
  expect_valid(moved);
}

TEST(BaseFrame, ThePushFrameAndTheInsertAxisAreStatedInTheRemotesFrames) {
  const Pose X_WB = tilted_base();
  const auto moved = generate(push_then_insert_W(), X_WB);
  expect_same_program_in_base(generate(push_then_insert_W(), Pose::Identity()), moved, X_WB);
  // Insert along W's -z, given in WST (the wrist, aligned with W here) whatever B is.
  EXPECT_EQ(lang::print(moved.back().commands.back()),
            "Insert (peg.tip, block.hole1; <0, 0, -1>; 0.03, 0.0001; F_push)");
  expect_valid(moved);
}

TEST(BaseFrame, FrameVectorsAreSentInTheRobotBase) {
  // An edge/face slide along W's x on a table at z = 0.1: the frame's origin and axes go out in
  // B's coordinates, the slide in the frame's.
  const Pose X_WB = tilted_base();
  const Pose X_BW = X_WB.inverse();
  const Vector3 p0_W(0.5, 0.2, 0.1);
  std::vector<WorldStep> h;
  for (int i = 0; i <= 30; ++i) {
    WorldStep w;
    w.t_s = i / kRate;
    const Vector3 p_W = p0_W + 0.05 * min_jerk(i / 30.0) * Vector3::UnitX();
    w.X_WE = geometry::make_pose(Matrix3::Identity(), p_W + Vector3(0, 0, 0.15));
    w.mode = MotionMode::kSlide;
    w.contacts_W = {contact_W(FeatureType::edge, 3, FeatureType::face, 0, ContactType::edge_face,
                              p_W, Vector3::UnitZ(), Vector3::UnitX())};
    h.push_back(w);
  }
  const auto streams = generate(h, X_WB);
  ASSERT_EQ(streams.size(), 1u);
  const Frames f = frames_of(streams);
  ASSERT_EQ(f.frames.size(), 1u);
  // Each sent number is rounded to half a quantum.
  EXPECT_LT((f.frames[0][0] - X_BW * p0_W).norm(), 0.9e-5);
  // n_x = n_y x n_z = x_W x z_W = -y_W; n_y along the edge; n_z the table's normal.
  EXPECT_LT((f.frames[0][1] - X_BW.linear() * -Vector3::UnitY()).norm(), 0.9e-6);
  EXPECT_LT((f.frames[0][2] - X_BW.linear() * Vector3::UnitX()).norm(), 0.9e-6);
  EXPECT_LT((f.frames[0][3] - X_BW.linear() * Vector3::UnitZ()).norm(), 0.9e-6);
  EXPECT_EQ(lang::print(streams[0].commands.back()), "Slide (<0, 0.05, 0>)");
  expect_valid(streams);
}

TEST(BaseFrame, AContactHandedOverIsMovedAndTurnedIntoTheBase) {
  const Pose X_WB = tilted_base();
  const world::Contact c = contact_W(FeatureType::edge, 3, FeatureType::face, 1,
                                     ContactType::edge_face, Vector3(0.5, 0.2, 0.1),
                                     Vector3::UnitZ(), Vector3::UnitX(), 4);
  const Contact b = contact_in_base(c, X_WB.inverse());
  EXPECT_LT((X_WB * b.p_B - c.p_W).norm(), 1e-12);
  EXPECT_LT((X_WB.linear() * b.n_B - c.n_W).norm(), 1e-12);
  EXPECT_LT((X_WB.linear() * b.e_B - c.e_W).norm(), 1e-12);
  EXPECT_EQ(key_of(b), std::make_tuple(1, 1, 3, 4, 2, 1));
  EXPECT_EQ(b.type, ContactType::edge_face);
}

TEST(BaseFrame, ABaseRotationThatIsNotARotationIsRejected) {
  EXPECT_THROW(CommandGenerator(GeneratorConfig{}, 2.0 * Matrix3::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::cmdgen
