#pragma once
// The operator station's virtual world (seed §5): a kinematic simulation in which only the slave's
// moving bodies move (§5.2): the held object (MO) and the gripper/arm pieces attached to moving
// frames. One step applies a commanded motion only as far as it is allowed (§5.4, §5.7): the
// smallest contact coefficient t over all monitored pairs wins, wanted collisions stop exactly at
// d = epsilon and yield contacts and constraints (§5.5, §5.6), unwanted collisions refuse the
// motion and name both objects.
//
// World::step is a plain function of the world state: no threads, clocks or printing; after the
// first steps it does not allocate unless the number of contacts grows.

#include "common/geometry/displacement.h"
#include "operator_station/world/contact.h"
#include "operator_station/world/distance.h"
#include "operator_station/world/motion.h"
#include "operator_station/world/scene.h"

#include <string>
#include <utility>
#include <vector>

namespace teleprog::world {

struct WorldParams {
  double epsilon_m = 1e-4;            ///< §5.4 contact envelope: in contact when d <= epsilon
  double unwanted_epsilon_m = 1e-4;   ///< envelope for unwanted pairs (a safety margin)
  double contact_tolerance_m = 1e-7;  ///< |d - epsilon| below this counts as "at contact"
  double penetration_tolerance_m = 1e-9;  ///< d >= epsilon - this is never violated
  ContactTolerances contact;          ///< §5.5 upgrade tolerances
  bool realign = true;                ///< §5.5 remove misalignment of upgraded contacts
  int max_iterations = 60;            ///< per step (bisection steps included)
  DistanceEngine::Options distance;
};

enum class StepStatus {
  ok,                          ///< the whole motion was applied (t = 1)
  stopped_at_contact,          ///< a wanted pair reached d = epsilon: fraction t < 1 applied
  refused_unwanted_collision,  ///< an unwanted pair would collide: no motion (t = 0)
  invalid_command,             ///< non-finite commanded pose: no motion
  /// Set by the station loop, never by the World: the arm behind E cannot follow the motion
  /// (joint limit, workspace, joint step; master::MotionGuard): no motion.
  refused_kinematics,
};
const char* to_string(StepStatus s);

struct StepResult {
  StepStatus status = StepStatus::ok;
  Pose X_WE = Pose::Identity();  ///< achieved end-effector pose (after realignment)
  double fraction = 1.0;         ///< contact coefficient t applied, in [0, 1]
  std::vector<Contact> contacts;      ///< wanted contacts after the step
  ConstraintSet constraints;          ///< Eq. 11, one per contact
  std::string blocking_1, blocking_2;  ///< the pair that limited t (moving body, environment)
  /// Smallest certified distance [m] over the monitored pairs within the step's reach (after
  /// evaluate or relocate: over the pairs evaluated exactly); infinity when there are none.
  double min_distance_m = 0;
  bool penetration = false;   ///< a monitored pair is below epsilon - tolerance (never expected)
  bool realigned = false;     ///< §5.5 realignment adjusted the pose
  int distance_queries = 0;   ///< narrow-phase distance calls in this step
};

class World {
 public:
  using FrameId = int;
  static constexpr FrameId kEndEffector = 0;

  /// The scene's objects become the environment; X_WE is the initial end-effector pose.
  /// @throws std::invalid_argument on a non-finite pose.
  World(Scene scene, const WorldParams& params, const Pose& X_WE = Pose::Identity());

  const WorldParams& params() const { return params_; }
  /// Switches the §5.5 realignment of the held object on or off for the following steps (the
  /// virtual slave redoes a step without it when turning E alone would push the arm into an
  /// envelope).
  void set_realign(bool on) { params_.realign = on; }
  const Scene& scene() const { return scene_; }

  // ---- moving frames and bodies ----
  /// Adds a frame moved by the caller (e.g. a PUMA link frame); returns its id.
  FrameId add_frame(const std::string& name, const Pose& X_WF);
  const Pose& frame_pose(FrameId f) const { return frames_.at(f).X_WF; }
  /// Frames including E (frame 0).
  std::size_t frame_count() const { return frames_.size(); }
  const Pose& X_WE() const { return frames_[kEndEffector].X_WF; }
  /// Moves frames without any collision check (initialisation, teleport).
  void set_frame_pose(FrameId f, const Pose& X_WF);
  /// Adds a moving body made of convex pieces (in the body frame B) attached to frame f at X_FB
  /// (a robot link, the gripper). @throws std::invalid_argument on a duplicate name or a
  /// non-convex piece.
  void add_moving_body(const std::string& name, FrameId f, const Pose& X_FB,
                       const std::vector<Polyhedron>& pieces);
  /// Attaches scene object `name` rigidly to E at its current relative pose: it becomes MO.
  /// @throws std::invalid_argument when unknown or fixed.
  void grasp(const std::string& name);
  /// Detaches the held object where it is.
  void release();
  const std::string& held() const { return held_name_; }

  // ---- monitored pairs (§5.6) ----
  /// Replaces the wanted and unwanted collision lists (pairs of body names; order free). A pair
  /// of two environment bodies is inactive (nothing moves it). A pair of two moving bodies on
  /// different frames (a held object against an arm link, link against link) is checked when it
  /// is unwanted, with both bodies moving along their frames' motions; listed as wanted it is
  /// inactive (contacts and constraints are between a moving body and the environment; a wanted
  /// pair of moving bodies is e.g. the fingers and the object they hold). Two bodies on the same
  /// frame never move relative to each other: inactive. @throws std::invalid_argument naming an
  /// unknown body.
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
  std::size_t body_count() const { return bodies_.size(); }
  const std::string& body_name(int body) const { return bodies_.at(body).name; }
  /// Pose of a body in W now.
  Pose body_pose(int body) const;
  /// The B-rep whose feature indices contacts refer to.
  const Polyhedron& body_shape(int body) const { return bodies_.at(body).shape; }
  int find_body(const std::string& name) const;
  const DistanceEngine& distance_engine() const { return engine_; }
  /// Active monitored piece pairs (after the last step's rebuild of the lists).
  std::size_t monitored_piece_pairs() const { return units_.size(); }
  /// Entries in the broad phase's waiting heaps, stale ones included (diagnostics: stays within
  /// a small multiple of the parked pairs).
  std::size_t parked_entries() const;

  /// Narrow-phase pairs of the last step with their poses (for benchmarks: the same FCL calls).
  struct PairPose {
    int shape_a, shape_b;
    Pose X_WA, X_WB;
  };
  const std::vector<PairPose>& last_queries() const { return last_queries_; }
  void record_queries(bool on) { record_queries_ = on; }

 private:
  struct Frame {
    std::string name;
    Pose X_WF;
  };
  struct Body {
    std::string name;
    int frame = -1;  // -1: environment (fixed in W for the step)
    Pose X_FB = Pose::Identity();  // frame -1: X_WB
    Polyhedron shape;
    std::vector<int> pieces;  // engine handles
    int scene_object = -1;
  };
  struct Unit {  // one monitored piece pair
    int moving_body = -1, env_body = -1;  // env_body may move too (unwanted pairs only)
    int moving_shape = -1, env_shape = -1;  // engine handles
    bool wanted = true;
    GjkWarmStart warm;
  };
  struct UnitState {
    bool exact = false;    // d and points valid at this configuration
    double d = 0, lb = 0;  // distance (exact) and certified lower bound
    bool overlapping = false;
    Vector3 pA = Vector3::Zero(), pB = Vector3::Zero();
  };

  void rebuild_units();
  // Broad phase: a unit is either active (processed every step) or parked: far from contact,
  // with a certified lower bound that only the steps' motion bounds can shrink. A parked pair
  // waits in its moving piece's heap, keyed by the accumulated motion bound of that piece at
  // which its bound could reach the envelope, so steps touch only the pairs that can matter.
  // A pair of two moving pieces waits in both pieces' heaps with half its slack each (it cannot
  // reach the envelope before one of them has used up its half).
  void activate_all();
  // A unit's contact envelope: epsilon_m for a wanted pair, unwanted_epsilon_m (a safety margin)
  // for an unwanted one.
  double envelope_m(const Unit& u) const;
  // How close unit i's pieces may be at the step's start and still meet within this step: the
  // envelope, the motion bound bounds_[i] and the contact tolerance (+1 nm). A certified lower
  // bound above it rules the pair out for the step.
  double reach_m(std::size_t i) const;
  void compute_piece_bounds();  // from motions_
  void add_travel(double fraction);  // of this step's piece bounds, to the pieces' travel
  const StepResult& finish_evaluation();  // contacts and finish(0) at the frames' poses
  void reset_result();  // status ok, no blocking pair, not realigned, no penetration
  void park(int unit);
  void wake_parked();
  Pose piece_pose(int body, const std::vector<Pose>& X_WF) const;
  // all: every active unit (sphere cull first), else the near ones. far_as_bound: a unit whose
  // certified lower bound rules out contact within this step (the cull's test) may come back as
  // that bound (not exact), unrefined: the step sets such units aside.
  void evaluate_units(const std::vector<Pose>& X_WF, std::vector<UnitState>& out, bool all,
                      bool far_as_bound = false);
  void collect_contacts(const std::vector<Pose>& X_WF, const std::vector<UnitState>& state);
  const StepResult& finish(double fraction);

  Scene scene_;
  WorldParams params_;
  DistanceEngine engine_;
  std::vector<Frame> frames_;
  std::vector<Body> bodies_;
  std::string held_name_;
  int held_body_ = -1;

  std::vector<NamePair> wanted_names_, unwanted_names_;
  bool explicit_monitoring_ = false;
  bool units_dirty_ = true;
  std::vector<Unit> units_;
  std::vector<UnitState> state_now_;  // at the current configuration
  bool state_now_valid_ = false;

  // scratch (kept to avoid allocation in step)
  // Per frame: log of this step's motion, computed for frame_needed_ frames (and for all when
  // the step stops short); the others still hold an earlier step's.
  std::vector<Twist> twists_;
  std::vector<ChordBound> motions_;  // per frame: this step's motion, for the motion bounds
  std::vector<Pose> X0_, X1_, Xs_;
  std::vector<UnitState> s_lo_, s_try_, s_hi_;
  std::vector<double> thresholds_, bounds_;
  std::vector<double> piece_bounds_;  // per engine shape handle: this step's motion bound
  std::vector<double> piece_travel_;  // per handle: motion bounds summed over applied steps
  // The pieces that ride on frames, with their bounding spheres in the frame: what every step
  // reads for the motion bounds and the parked heaps, in one array (the bodies and the engine's
  // polyhedra are scattered in memory, and reading them cost a cache miss per piece and step).
  struct MovingPiece {
    Vector3 c_F;  // sphere centre in the frame
    double radius_m;
    int handle, frame;
  };
  std::vector<MovingPiece> moving_pieces_;
  struct Parked {
    double key;  // piece_travel_ of the heap's piece at which the unit must be active again
    int unit;
    unsigned parking;  // the unit's park_count_ when pushed (older entries are stale)
    bool operator>(const Parked& o) const { return key > o.key; }
  };
  std::vector<std::vector<Parked>> parked_heaps_;  // per moving piece handle, min-heaps
  std::vector<double> heap_min_;  // per handle: its heap's smallest key [m of travel] (+inf when empty)
  // Size at which a heap is cleared of stale entries (those of a pair since woken through its
  // other piece's heap: a piece that never moves would otherwise keep them for ever).
  std::vector<std::size_t> heap_compact_at_;
  std::vector<std::size_t> active_;   // sorted unit indices
  std::vector<char> parked_;          // per unit
  std::vector<unsigned> park_count_;  // per unit
  std::vector<double> park_lb_, park_travel_a_, park_travel_b_;  // per unit, at parking
  std::vector<char> near_;
  std::vector<char> frame_needed_;  // per frame: a near pair rides on it (this step)
  std::vector<int> feature_start_;  // per unit: M's and O's last supporting vertex (climb starts)
  std::vector<Contact> scratch_contacts_;
  StepResult result_;
  std::vector<PairPose> last_queries_;
  bool record_queries_ = false;
  int queries_ = 0;
};

}  // namespace teleprog::world
