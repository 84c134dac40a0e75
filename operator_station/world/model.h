#pragma once
// The virtual world's model (Pinocchio's Model; its Data is WorldData, data.h): what stays the same
// while the world steps. The parameters, every body's B-rep and convex pieces, the distance
// engine's shapes for those pieces (built once: an FCL convex per piece), the frames' names, and
// where each body is placed when the World is built. Where the bodies are afterwards (which frame
// a scene object rides on, its pose there, an environment object's pose) is state: WorldData.
//
//   WorldModel model(load_scene_file("scenarios/table_touch.yaml"), WorldParams{});
//   const World::FrameId f = model.add_frame("link3");        // before any WorldData is made
//   model.add_moving_body("link3", f, Pose::Identity(), {Polyhedron::box({0.1, 0.1, 0.2})});
//   WorldData data(model, X_WE);                                // sized for this model
//
// The World (world.h) holds one of each; its add_frame/add_moving_body extend the model and grow
// the data with it.

#include "operator_station/world/contact.h"
#include "operator_station/world/distance.h"
#include "operator_station/world/scene.h"

#include <string>
#include <vector>

namespace teleprog::world {

using FrameId = int;
/// The frame id of the end effector E, frame 0 of every world.
constexpr FrameId kEndEffector = 0;
/// "Frame" of a body fixed in W (the environment).
constexpr FrameId kEnvironment = -1;

struct WorldParams {
  double epsilon_m = 1e-4;            ///< §5.4 contact envelope: in contact when d <= epsilon
  double unwanted_epsilon_m = 1e-4;   ///< envelope for unwanted pairs (a safety margin)
  double contact_tolerance_m = 1e-7;  ///< |d - epsilon| below this counts as "at contact"
  double penetration_tolerance_m = 1e-9;  ///< d >= epsilon - this is never violated
  ContactTolerances contact;          ///< §5.5 upgrade tolerances
  bool realign = true;                ///< §5.5 remove misalignment of upgraded contacts (initially)
  int max_iterations = 60;            ///< per step (bisection steps included)
  DistanceEngine::Options distance;
};

/// Where a body is: riding on a frame at X_FB (the body frame B in the frame F), or fixed in W
/// (frame kEnvironment, X_FB is then X_WB).
struct BodyPlacement {
  FrameId frame = kEnvironment;
  Pose X_FB = Pose::Identity();
};

/// One body's geometry and initial placement.
struct BodyModel {
  std::string name;
  Polyhedron shape;         ///< B-rep in the body frame B: the features contacts refer to
  std::vector<int> pieces;  ///< DistanceEngine handles of its convex pieces (in B)
  /// Index in WorldModel::scene().objects; -1 for a moving body added with add_moving_body.
  int scene_object = -1;
  BodyPlacement placement;  ///< where it is placed when built (a scene object: at X_WO in W)
};

class WorldModel {
 public:
  /// The scene's objects become environment bodies (in scene order, at their poses); frame 0 is E.
  /// @throws std::invalid_argument on a non-finite object pose; PolyhedronError (via the
  /// distance engine) on a non-convex piece.
  WorldModel(Scene scene, const WorldParams& params);

  const WorldParams& params() const { return params_; }
  /// The scene as built: its objects' poses are the initial ones (WorldData has where they are).
  const Scene& scene() const { return scene_; }
  const DistanceEngine& engine() const { return engine_; }

  std::size_t frame_count() const { return frame_names_.size(); }
  const std::string& frame_name(FrameId f) const { return frame_names_.at(static_cast<std::size_t>(f)); }
  std::size_t body_count() const { return bodies_.size(); }
  const BodyModel& body(int b) const { return bodies_.at(static_cast<std::size_t>(b)); }
  const std::vector<BodyModel>& bodies() const { return bodies_; }
  /// Body index by name, -1 when none.
  int find_body(const std::string& name) const;
  /// The scene object of body b (nullptr for a moving body).
  const Object* object(int b) const;

  /// Task information of scene object `name` (§4.7, the on-line task dialogue): whether it is
  /// fixed, movable, pushable. The geometry stays. @throws std::invalid_argument naming an
  /// unknown object.
  void set_task_flags(const std::string& name, bool fixed, bool movable, bool pushable);

  // ---- building (every WorldData made before is then out of date) ----
  /// Adds a frame moved by the caller (e.g. a PUMA link frame); returns its id.
  FrameId add_frame(const std::string& name);
  /// Adds a moving body made of convex pieces (in the body frame B) placed on frame f at X_FB;
  /// returns its index. @throws std::invalid_argument on a duplicate name, an unknown frame, no
  /// pieces or a non-convex piece.
  int add_moving_body(const std::string& name, FrameId f, const Pose& X_FB,
                      const std::vector<Polyhedron>& pieces);

 private:
  WorldParams params_;
  Scene scene_;
  DistanceEngine engine_;
  std::vector<std::string> frame_names_;
  std::vector<BodyModel> bodies_;
};

}  // namespace teleprog::world
