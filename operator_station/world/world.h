#pragma once
// The operator station's virtual world (seed §5): a kinematic simulation in which only the slave's
// moving bodies move (§5.2): the held object (MO) and the gripper/arm pieces attached to moving
// frames. One step applies a commanded motion only as far as it is allowed (§5.4, §5.7): the
// smallest contact coefficient t over all monitored pairs wins, wanted collisions stop exactly at
// d = epsilon and yield contacts and constraints (§5.5, §5.6), unwanted collisions refuse the
// motion and name both objects.
//
// The World is a facade over a model and its data (Pinocchio style): WorldModel (model.h), built
// once from the Scene (the bodies' B-reps, convex pieces and the distance engine's shapes), and
// WorldData (data.h), what steps change (poses, what rides on which frame, monitored pairs, broad
// phase, warm starts, scratch). The algorithms are plain functions over the two (detail/). A step
// is a plain function of the state: no threads, clocks or printing; after the first steps it does
// not allocate unless the number of contacts grows.
//
// Grasp, release, push and environment updates change the configuration in place, without
// rebuilding the World (the B-reps and FCL shapes stay):
//
//   World w(scene_with_tool, params, X_WE);  // the gripper stand-in "tool" is a scene object
//   w.grasp("tool");                         // MO while nothing is held
//   w.separate(max_m);
//   ...                                      // a block is grasped:
//   w.attach("tool");                        //   the tool rides on E, no longer MO
//   w.grasp("block");                        //   the block becomes MO at its pose relative to E
//   w.separate(max_m);
//   ...                                      // released:
//   w.release();                             //   the block stays where it is, in the environment
//   w.grasp("tool");                         //   the tool, still on E, is MO again
//   w.move_object("table", X_WT_sensed);     // an environment update
//   w.set_monitoring(wanted, unwanted);      // e.g. a held object pushing another one
//   w.use_default_monitoring();              //   and back
//
// Each change leaves the World exactly as a new World built in that configuration (same scene
// order, the objects where they now are, the same riders, MO and lists) would be: the next step
// rebuilds the monitored pairs and evaluates every one afresh (parked bounds and heap keys belong
// to the old configuration; one full evaluation costs what a new World's first step costs), and
// every step result is then the same bit for bit (tests/operator_station/world/world_configuration_test.cpp).

#include "common/geometry/displacement.h"
#include "operator_station/world/data.h"
#include "operator_station/world/model.h"
#include "operator_station/world/query_recorder.h"

#include <string>
#include <utility>
#include <vector>

namespace teleprog::world {

class World {
 public:
  using FrameId = world::FrameId;
  static constexpr FrameId kEndEffector = world::kEndEffector;
  static constexpr FrameId kEnvironment = world::kEnvironment;

  /// The scene's objects become the environment; X_WE is the initial end-effector pose.
  /// @throws std::invalid_argument on a non-finite pose.
  World(Scene scene, const WorldParams& params, const Pose& X_WE = Pose::Identity());

  const WorldParams& params() const { return model_.params(); }
  /// Switches the §5.5 realignment of the held object on or off for the following steps (the
  /// virtual slave redoes a step without it when turning E alone would push the arm into an
  /// envelope). Initially params().realign.
  void set_realign(bool on) { data_.realign = on; }
  bool realign() const { return data_.realign; }
  /// The Scene the World was built from, poses as built: body_pose(find_body(name)) is where an
  /// object is now.
  const Scene& scene() const { return model_.scene(); }
  const WorldModel& model() const { return model_; }
  const WorldData& data() const { return data_; }

  // ---- moving frames and bodies ----
  /// Adds a frame moved by the caller (e.g. a PUMA link frame); returns its id.
  /// @throws std::invalid_argument on a non-finite pose.
  FrameId add_frame(const std::string& name, const Pose& X_WF);
  const Pose& frame_pose(FrameId f) const { return data_.X_WF.at(static_cast<std::size_t>(f)); }
  /// Frames including E (frame 0).
  std::size_t frame_count() const { return data_.X_WF.size(); }
  const Pose& X_WE() const { return data_.X_WF[kEndEffector]; }
  /// Moves frames without any collision check (initialisation, teleport).
  /// @throws std::invalid_argument on a non-finite pose, std::out_of_range on an unknown frame.
  void set_frame_pose(FrameId f, const Pose& X_WF);
  /// Adds a moving body made of convex pieces (in the body frame B) attached to frame f at X_FB
  /// (a robot link, the gripper). @throws std::invalid_argument on a duplicate name or a
  /// non-convex piece.
  void add_moving_body(const std::string& name, FrameId f, const Pose& X_FB,
                       const std::vector<Polyhedron>& pieces);

  // ---- what rides on E (scene objects only) ----
  /// Makes scene object `name` the MO, the object whose contacts are wanted (default lists):
  /// attached rigidly to E at its current relative pose when it is in the environment, at the
  /// pose it has on E when it already rides there (attach). The previous MO, if another,
  /// goes back to the environment where it is (release); attach it first to keep it on E.
  /// @throws std::invalid_argument when unknown or fixed.
  void grasp(const std::string& name);
  /// The MO goes back to the environment where it is (nothing when none).
  void release();
  /// The MO's name, "" when none.
  const std::string& held() const { return data_.held_name; }
  /// Makes scene object `name` ride on E at its current relative pose X_EO = X_WE^-1 X_WO, as a
  /// moving body that is not MO (e.g. the gripper stand-in while it holds or pushes another
  /// object: under the default lists its pairs with the environment are then unwanted). An object
  /// already riding keeps its pose on E; the MO stops being MO (none until the next grasp).
  /// @throws std::invalid_argument when unknown or fixed.
  void attach(const std::string& name);
  /// The same at the given pose X_EO of the object in E (an object already riding moves to it).
  /// @throws std::invalid_argument as attach(name), or on a non-finite pose.
  void attach(const std::string& name, const Pose& X_EO);
  /// A riding object (or the MO) goes back to the environment where it is now; nothing for an
  /// object in the environment. @throws std::invalid_argument when not a scene object.
  void detach(const std::string& name);
  /// Moves an environment object to X_WO (a sensed pose; fixed objects too).
  /// @throws std::invalid_argument when not a scene object, when it rides on E (detach it
  /// first) or on a non-finite pose.
  void move_object(const std::string& name, const Pose& X_WO);

  /// Changes scene object `name`'s task information (fixed, movable, pushable; §4.7) in place:
  /// grasp and attach check `fixed` from then on; a loop built afterwards reads `pushable`.
  /// @throws std::invalid_argument when not a scene object, or when it is made fixed while it
  /// rides on E.
  void set_task_flags(const std::string& name, bool fixed, bool movable, bool pushable);

  // ---- monitored pairs (§5.6) ----
  /// Replaces the wanted and unwanted collision lists (pairs of body names; order free). A pair
  /// of two environment bodies is inactive (nothing moves it). A pair of two moving bodies on
  /// different frames (a held object against an arm link, link against link) is checked when it
  /// is unwanted, with both bodies moving along their frames' motions; listed as wanted it is
  /// inactive (contacts and constraints are between a moving body and the environment; a wanted
  /// pair of moving bodies is e.g. the fingers and the object they hold). Two bodies on the same
  /// frame never move relative to each other: inactive. The rules apply to the configuration at
  /// each step (after attach, detach or grasp the same lists may activate other pairs).
  /// @throws std::invalid_argument naming an unknown body.
  void set_monitoring(const std::vector<NamePair>& wanted, const std::vector<NamePair>& unwanted);
  /// Default lists: held object vs every environment object is wanted, every other moving body
  /// vs every environment object is unwanted. Used when neither the scene nor set_monitoring
  /// gave lists.
  void use_default_monitoring();

  // ---- stepping ----
  /// Moves E towards X_WE_commanded (and the extra frames towards X_WF_commanded[i] for frames
  /// 1..n, when given) as far as allowed. The result stays valid until the next call.
  const StepResult& step(const Pose& X_WE_commanded, const std::vector<Pose>& X_WF_commanded = {});
  /// Same with an incremental displacement of E given in E (seed Eq. 2).
  const StepResult& step(const geometry::Displacement& delta_E);
  /// Contacts at the current pose without moving (e.g. initial contacts).
  const StepResult& evaluate();
  /// Moves E to X_WE and frames 1..n to X_WF[0..n-1] without a collision check (a teleport, as
  /// set_frame_pose) and evaluates there as evaluate() does, except that pairs far from contact
  /// keep their certified lower bounds, shrunk by the displacement's motion bound, instead of
  /// being evaluated again: for the small corrections made every step (the virtual slave
  /// placing its links at the kinematics of the achieved pose).
  /// @throws std::invalid_argument on a non-finite pose or when X_WF does not hold one pose per
  /// added frame.
  const StepResult& relocate(const Pose& X_WE, const std::vector<Pose>& X_WF);
  /// When monitored pairs are in penetration at the current pose (closer than epsilon: a pose
  /// placed from sensed data, e.g. a rollback, or an object attached where it touches), moves E
  /// out pair by pair, each along the face normal (of either piece) needing the shortest
  /// translation, to epsilon (plus the penetration tolerance), so that those pairs are then in
  /// contact. Steps that start overlapped cannot stop a pair from going deeper, hence this.
  /// Returns the distance moved [m]
  /// (0 when nothing penetrated), or a negative value when more than max_m would be needed or a
  /// pair does not clear (E is then left where it was).
  double separate(double max_m);

  // ---- inspection ----
  std::size_t body_count() const { return model_.body_count(); }
  const std::string& body_name(int body) const { return model_.body(body).name; }
  /// Pose of a body in W now.
  Pose body_pose(int body) const;
  /// The frame a body rides on now (kEnvironment: fixed in W).
  FrameId body_frame(int body) const { return data_.placement.at(static_cast<std::size_t>(body)).frame; }
  /// Its pose in that frame now: X_FB, or X_WB in the environment.
  const Pose& body_placement(int body) const { return data_.placement.at(static_cast<std::size_t>(body)).X_FB; }
  /// The B-rep whose feature indices contacts refer to.
  const Polyhedron& body_shape(int body) const { return model_.body(body).shape; }
  int find_body(const std::string& name) const { return model_.find_body(name); }
  const DistanceEngine& distance_engine() const { return model_.engine(); }
  /// Active monitored piece pairs (after the last step's rebuild of the lists).
  std::size_t monitored_piece_pairs() const { return data_.pairs.size(); }
  /// Entries in the broad phase's waiting heaps, stale ones included (diagnostics: stays within
  /// a small multiple of the parked pairs).
  std::size_t parked_entries() const { return data_.broad_phase.parked_entries(); }

  /// Records the narrow-phase queries of every following step, evaluate and relocate into
  /// `recorder` (not owned, must outlive its use; nullptr: off, the default). For benchmarks.
  void set_query_recorder(QueryRecorder* recorder) { data_.recorder = recorder; }

 private:
  // The scene object `name`'s body; @throws std::invalid_argument (prefixed by `what`) when
  // there is none, or (fixed_ok false) when it is fixed.
  int scene_body(const char* what, const std::string& name, bool fixed_ok) const;
  void to_environment(int body);      // where it is now
  void ride_on_E(int body, const Pose& X_EB);
  void configuration_changed() { data_.pairs_dirty = true; }

  WorldModel model_;
  WorldData data_;
};

}  // namespace teleprog::world
