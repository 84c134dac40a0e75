#pragma once
// The operator station's kinematic virtual slave (seed §5.1, §5.2, §5.6): the virtual World of the
// workcell model with the PUMA 560 and its parallel-jaw gripper in it. One step takes a commanded
// end-effector pose, moves the arm there by inverse kinematics on the current branch (refusing
// joint-limit and workspace violations, naming the joint or limit), places every link frame by
// forward kinematics and lets the World move the slave only as far as the monitored pairs allow
// (wanted contacts stop at d = epsilon, unwanted collisions refuse the motion and raise an alert
// naming both objects). The joint vector always corresponds to the achieved pose.
//
// Frames (house notation X_AB = pose of B in A):
//   W  world (the scene's frame)           B  robot base (DH frame 0), X_WB
//   Li DH link frame i = 1..6 (L6 = "6": the PUMA's DH frame 6 sits at the wrist centre, d6 = 0;
//      the mechanical flange face is 56.25 mm out along z6)
//   E  the commanded end-effector frame: the seed's T6_s / WST, the point where the operator's
//      motions are applied and from which the constraint vectors p of Eq. 10 start. E is the
//      tool frame, rigidly fixed to L6 by X_6E. By default E is the gripper's grasp frame G
//      (between the finger pads at mid finger length, axes of frame 6; 116.25 mm along z6 from
//      the wrist centre), so that rotations commanded about E turn a held object about its grasp
//      point instead of swinging it about the wrist (seed §6: keep rotations and translations of
//      the manipulated object decoupled). X_W6 = X_WE * X_6E^-1.
//   Fl, Fr the two finger frames: L6 shifted by +-opening/2 along y6 (the fingers close along y6).
//
// World bodies (names used in alerts and collision lists; "puma" is SlaveParams::name_prefix):
//   puma.link0 (pedestal, in B) ... puma.link6 (flange disc, in L6) — robot/geometry.h shapes;
//   puma.palm (in L6), puma.finger_left, puma.finger_right (in Fl, Fr).
//
// Plain step functions: no threads, clocks or printing.

#include "common/robot/geometry.h"
#include "common/robot/kinematics.h"
#include "common/robot/robot_model.h"
#include "common/robot/slave.h"
#include "operator_station/world/world.h"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::slave {

using geometry::Pose;
using geometry::Vector3;
using robot::Joints;

enum class SlaveStatus {
  ok,                          ///< the whole commanded motion was applied
  stopped_at_contact,          ///< a wanted pair reached d = epsilon: fraction t < 1 applied
  refused_joint_limit,         ///< the IK solution on the current branch leaves a joint limit
  refused_workspace,           ///< the target lies outside the workspace (no IK solution)
  refused_joint_step,          ///< a joint would move more than SlaveOptions::max_joint_step_rad
  refused_unwanted_collision,  ///< an unwanted pair would collide (see alert)
  refused_invalid,             ///< non-finite command, or IK of the achieved pose failed
  refused_grasp,               ///< grasp: unknown/fixed object, or nothing between the fingers
};
const char* to_string(SlaveStatus s);
/// True for every refused_* status: no motion happened and the master must be frozen (§5.6).
bool is_refusal(SlaveStatus s);

/// §5.6 alert for an unwanted collision: the moving robot part and the environment object.
struct CollisionAlert {
  std::string object_1;  ///< robot body (e.g. "puma.link3", "puma.finger_left")
  std::string object_2;  ///< environment object (e.g. "table")
  int link = -1;         ///< robot link number 0..6 of object_1, -1 for the gripper parts
  std::string message;   ///< "unwanted collision: link 3 (puma.link3) would hit 'table'"
};

struct SlaveResult {
  SlaveStatus status = SlaveStatus::ok;
  std::string message;  ///< "" when ok/stopped; names the joint, limit, or both objects otherwise
  std::optional<robot::LimitViolation> violation;  ///< for refused_joint_limit
  std::optional<CollisionAlert> alert;             ///< for refused_unwanted_collision
  double fraction = 1.0;          ///< contact coefficient t applied (0 when refused)
  Pose X_WE = Pose::Identity();   ///< achieved end-effector pose (after §5.5 realignment)
  Joints q = Joints::Zero();      ///< joint vector of the achieved pose: FK(q) * X_6E == X_WE
  std::string branch;             ///< IK branch of q (kinematics.h codes)
  std::vector<world::Contact> contacts;  ///< wanted contacts after the step (body indices: world())
  world::ConstraintSet constraints;      ///< Eq. 11, p from E's origin
  std::string blocking_1, blocking_2;    ///< the pair that limited t (or refused the motion)
  double min_distance_m = 0;  ///< smallest certified distance over the evaluated monitored pairs
  bool penetration = false;   ///< a monitored pair below its envelope (never expected)
  bool realigned = false;     ///< §5.5 realignment adjusted the pose
  int distance_queries = 0;   ///< narrow-phase calls (world step + consistency evaluation)
  bool frozen() const { return is_refusal(status); }
};

struct SlaveParams {
  world::WorldParams world;
  /// IK step options (kinematics of the commanded step). max_joint_step_rad guards against a
  /// branch flip in one step; the World checks the frames' screw interpolation between the old
  /// and new link poses, which matches the joint-space path to first order in the step.
  robot::SlaveOptions ik = [] {
    robot::SlaveOptions o;
    o.max_joint_step_rad = 0.5;
    return o;
  }();
  robot::GripperParams gripper;
  double initial_opening_m = robot::GripperParams{}.start_opening_m;  ///< finger gap at start and after release
  /// E in L6; empty: the gripper grasp frame X_6G.
  std::optional<Pose> X_6E;
  std::string name_prefix = "puma";
};

/// One robot body as placed in the World (for inspection, tests and drawing).
struct RobotBody {
  std::string name;   ///< world body name
  int link = -1;      ///< 0..6 for links, -1 for gripper parts
  int frame = -1;     ///< World frame id it rides on
  std::vector<world::Polyhedron> pieces;  ///< convex pieces in the body frame (== frame)
  int body = -1;      ///< World body index
};

/// Distance of one robot body to its nearest environment object (exact polytope distance).
struct Clearance {
  std::string robot_body, object;
  double distance_m = 0;
  bool overlapping = false;
};

class VirtualSlave {
 public:
  /// Builds the World from `scene`, adds the robot geometry at configuration q0 and the gripper
  /// opened to params.initial_opening_m, and sets the default monitoring (see
  /// default_monitoring). X_WB is model.X_WB.
  /// @throws std::invalid_argument when the model lacks the PUMA structure, q0 is not finite or
  /// outside the joint limits (naming the joint), q0 puts a self-collision pair into contact
  /// (naming both links), the opening is out of range, or a robot body name clashes with a
  /// scene object.
  VirtualSlave(world::Scene scene, robot::RobotModel model, const Joints& q0,
               const SlaveParams& params = {});

  // ---- stepping ----
  /// Moves E towards X_WE_cmd (world frame): IK on the current branch, FK of every link frame,
  /// World::step. See SlaveResult. The result stays valid until the next call.
  const SlaveResult& step(const Pose& X_WE_cmd);
  /// Same with an incremental displacement of E given in E (seed Eq. 2).
  const SlaveResult& step(const geometry::Displacement& delta_E);
  /// Contacts and clearances at the current configuration without moving.
  const SlaveResult& evaluate();
  /// Teleports the arm to q (no sweep check) and evaluates there (initialisation, resync).
  /// @throws std::invalid_argument when q is outside the limits (naming the joint) or in
  /// self-collision (naming both links); the arm then stays where it was.
  const SlaveResult& set_joints(const Joints& q);

  // ---- gripper ----
  /// Moves the fingers to `opening_m` (collision-checked like any motion; stops at a wanted
  /// contact, refuses unwanted ones). @throws std::invalid_argument outside [0, max_opening].
  const SlaveResult& set_opening(double opening_m);
  /// Closes the fingers on scene object `name` until a finger touches it (d = epsilon) and then
  /// attaches it rigidly to E (it becomes the moving object MO). Refused (refused_grasp, fingers
  /// back where they were) when the object is unknown or fixed, when a finger reaches nothing or
  /// touches another object first; refused_unwanted_collision when closing would hit something.
  const SlaveResult& grasp(const std::string& name);
  /// Attaches `name` rigidly to E where it is, without moving the fingers (scripted starts).
  /// @throws std::invalid_argument when unknown or fixed.
  void attach(const std::string& name);
  /// Detaches the held object where it is and opens the fingers to params.initial_opening_m
  /// (as far as allowed).
  const SlaveResult& release();
  const std::string& held() const { return world_.held(); }
  double opening_m() const { return opening_m_; }

  // ---- monitoring (§4.7, §5.6) ----
  /// The default wanted/unwanted lists: held object vs environment wanted (the scene's own lists
  /// when it gives any, else every non-fixed object vs every other object); gripper parts vs
  /// non-fixed objects wanted (the fingers may touch the object they are about to grasp, the
  /// palm may touch a pushable object) and vs fixed objects unwanted; every arm link vs every
  /// scene object unwanted, which includes the held object (it moves with E, the links with
  /// their own frames: the World checks such a pair with both moving); the self-collision pairs
  /// (self_collision_pairs) unwanted. Scene pairs that name robot bodies replace the default for
  /// that pair.
  void use_default_monitoring();
  /// Replaces both lists (names of scene objects and robot bodies).
  /// @throws std::invalid_argument naming an unknown body.
  void set_monitoring(const std::vector<world::NamePair>& wanted,
                      const std::vector<world::NamePair>& unwanted);
  /// The arm's self-collision pairs: pedestal, trunk and upper arm (links 0-2) against the
  /// forearm, wrist, flange and gripper (links 3-6, palm, fingers; not the adjacent upper arm /
  /// forearm), and the forearm against the flange and gripper. The wrist's own parts (links 4-6
  /// and the gripper) are not paired: their boxes approximate a wrist whose joint limits, not
  /// its housings, bound its motion (a joint 5 bend beyond ~80 degrees would otherwise touch
  /// the modelled housing).
  std::vector<world::NamePair> self_collision_pairs() const;
  const std::vector<world::NamePair>& wanted() const { return wanted_; }
  const std::vector<world::NamePair>& unwanted() const { return unwanted_; }

  // ---- inspection ----
  const robot::RobotModel& model() const { return model_; }
  const Joints& q() const { return q_; }
  const Pose& X_WB() const { return model_.X_WB; }
  const Pose& X_6E() const { return X_6E_; }
  const Pose& X_WE() const { return world_.X_WE(); }
  /// E's pose by forward kinematics of q.
  Pose fk_X_WE(const Joints& q) const;
  /// The within-limits IK solution for E at X_WE on `branch` (any branch when empty), or nothing.
  std::optional<Joints> ik(const Pose& X_WE, const std::string& branch = "") const;
  const world::World& world() const { return world_; }
  const std::vector<RobotBody>& robot_bodies() const { return bodies_; }
  const SlaveResult& last() const { return result_; }
  /// Nearest environment object of every robot body (exact distances; a diagnostic, not for
  /// the hot path).
  std::vector<Clearance> clearances() const;
  const SlaveParams& params() const { return params_; }
  /// Narrow-phase pairs (with poses) of the last step, World step and consistency evaluation
  /// together: for benchmarks that time the same FCL calls bare. Off by default.
  void record_queries(bool on);
  const std::vector<world::PairPose>& last_queries() const { return queries_; }

 private:
  void log_queries(bool clear);
  void frame_targets(const Joints& q, double opening_m, std::vector<Pose>& out) const;
  Pose finger_offset(double opening_m, bool left) const;
  void place(const Joints& q);
  const SlaveResult& from_world(const world::StepResult& r, SlaveStatus ok_status);
  const SlaveResult& refuse(SlaveStatus status, std::string message);
  const SlaveResult& consistent_after_world(const world::StepResult& r, const Joints& q_cmd,
                                            const Joints& q_before, const Pose& X_WE_before);
  std::string link_label(const std::string& body_name, int* link) const;
  bool is_robot_body(const std::string& name) const;
  /// The first self-collision pair closer than the unwanted envelope at the current frames.
  std::optional<world::NamePair> self_collision() const;
  std::string describe_self_collision(const world::NamePair& p) const;

  robot::RobotModel model_;
  SlaveParams params_;
  Pose X_6E_ = Pose::Identity();
  world::World world_;
  Joints q_ = Joints::Zero();
  double opening_m_ = 0;
  std::vector<RobotBody> bodies_;
  std::vector<int> link_frames_;  // frame of link i (0..6; -1 when the link has no geometry)
  int finger_frame_left_ = -1, finger_frame_right_ = -1;
  std::vector<world::NamePair> wanted_, unwanted_;
  std::vector<world::NamePair> scene_wanted_, scene_unwanted_;
  std::vector<Pose> frame_cmd_;  // scratch: poses of frames 1..n
  std::unique_ptr<world::QueryRecorder> recorder_;  // on the heap: the World points to it
  std::vector<world::PairPose> queries_;
  SlaveResult result_;
};

}  // namespace teleprog::slave
