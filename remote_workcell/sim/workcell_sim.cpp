#include "remote_workcell/sim/workcell_sim.h"

#include "common/robot/kinematics.h"
#include "common/robot/limits.h"

#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

namespace teleprog::sim {
namespace {

using geometry::Matrix3;

constexpr int kGroupRobot = 1;
constexpr int kGroupTool = 2;
constexpr int kGroupObject = 4;
constexpr int kGroupStatic = 8;

btVector3 bt(const Vector3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vector3 eig(const btVector3& v) { return Vector3(v.x(), v.y(), v.z()); }
btMatrix3x3 bt(const Matrix3& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}
Matrix3 eig(const btMatrix3x3& R) {
  Matrix3 M;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = R[r][c];
  }
  return M;
}
btTransform bt(const Pose& X) { return btTransform(bt(Matrix3(X.linear())), bt(Vector3(X.translation()))); }
Pose eig(const btTransform& T) { return geometry::make_pose(eig(T.getBasis()), eig(T.getOrigin())); }
btQuaternion bt_quat(const Matrix3& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

// Contacts use the smaller friction of the two bodies (Bullet's default is the product).
bool min_friction_callback(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) {
  cp.m_combinedFriction = std::min(a->getCollisionObject()->getFriction(),
                                   b->getCollisionObject()->getFriction());
  cp.m_combinedRestitution = 0.0;
  return true;
}

}  // namespace

SimObject sim_object(const scenario::Object& object, double default_mass_kg) {
  SimObject s;
  s.name = object.name;
  s.X_WO = object.X_WO;
  s.fixed = object.fixed;
  s.mass_kg = object.mass_kg.value_or(default_mass_kg);
  s.friction = object.friction;
  const auto parts = object.convex_parts();
  if (parts.size() == 1 && parts[0].type == scenario::ShapeType::kBox &&
      parts[0].X_OS.isApprox(Pose::Identity())) {
    s.box_size_m = parts[0].size_m;
  }
  for (const auto& p : parts) s.parts_O.push_back(p.vertices_in_object());
  return s;
}

SimOptions sim_options(const scenario::WorkcellParams& params) {
  SimOptions o;
  o.physics_hz = params.rates.physics_hz;
  o.wrist = params.wrist;
  o.sensor = params.sensor;
  o.gripper = params.gripper;
  o.gripper_geometry.max_opening_m = params.gripper.max_opening_m;
  o.initial_opening_m = std::min(o.initial_opening_m, params.gripper.max_opening_m);
  return o;
}

struct WorkcellSim::Impl {
  robot::RobotModel model;
  SimOptions options;
  control::DynamicModel dyn;
  double dt = 0.001;
  double time = 0.0;
  long steps = 0;

  // Bullet world.
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> arm;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> mb_constraints;
  std::vector<Pose> X_LC;  // Bullet link frame C_i (COM, principal axes) in DH frame L_i, i = 1..6

  // Tool.
  // The tool is ONE rigid body P (palm + both fingers as children of a compound shape, body frame
  // at the tool's centre of mass with the flange's axes); the fingers move by updating their
  // child transforms, so every contact on them reaches the wrist spring and the F/T reading.
  std::unique_ptr<btRigidBody> palm;
  btCompoundShape* tool_shape = nullptr;
  std::unique_ptr<btTypedConstraint> weld;
  std::string welded;
  Pose X_EP0 = Pose::Identity();   // tool COM frame in the flange at zero deflection
  Pose X_PS = Pose::Identity();    // tool-side spring frame in the tool body
  double palm_dz = 0.0;            // palm centre relative to the tool COM (along z)
  double finger_dz = 0.0;          // finger centres relative to the tool COM (along z)
  double opening_cmd = 0.0;
  double opening = 0.0;            // current finger opening
  bool closing = false;
  double squeeze_l = 0.0, squeeze_r = 0.0;
  std::string touched_l, touched_r;

  // Objects.
  struct Body {
    std::string name;
    std::unique_ptr<btRigidBody> body;
    Pose X_CO = Pose::Identity();  // object frame in the body (COM) frame
    bool fixed = true;
  };
  std::vector<Body> bodies;
  std::map<const btCollisionObject*, std::string> names;

  Joints tau_cmd = Joints::Zero();
  Vector6 wrench_true = Vector6::Zero();
  Vector6 deflection = Vector6::Zero();
  mutable std::mt19937_64 rng;

  btCollisionShape* keep(btCollisionShape* s) {
    s->setMargin(options.collision_margin_m);
    shapes.emplace_back(s);
    return s;
  }

  btCollisionShape* hull_compound(const std::vector<robot::ConvexPolyhedron>& parts, const Pose& X_CF) {
    auto* compound = new btCompoundShape();
    keep(compound);
    for (const auto& part : parts) {
      auto* hull = new btConvexHullShape();
      for (const auto& v : part.vertices) hull->addPoint(bt(Vector3(X_CF * v)), false);
      hull->recalcLocalAabb();
      keep(hull);
      compound->addChildShape(btTransform::getIdentity(), hull);
    }
    return compound;
  }

  void flag(btCollisionObject* o, const std::string& name, double friction) {
    o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
    o->setFriction(friction);
    o->setRestitution(0.0);
    names[o] = name;
  }

  void build_arm(const Joints& q0) {
    arm = std::make_unique<btMultiBody>(6, 0.0, btVector3(0, 0, 0), true, false);
    arm->setBaseWorldTransform(bt(model.X_WB));
    // Zero-configuration frames in B.
    std::array<Pose, 7> X_BL0;
    X_BL0[0] = Pose::Identity();
    for (int i = 0; i < 6; ++i) X_BL0[i + 1] = X_BL0[i] * robot::link_transform(model.dh[i], 0.0);
    X_LC.assign(7, Pose::Identity());
    for (int i = 1; i <= 6; ++i) {
      const control::LinkDynamics& L = dyn.links[i - 1];
      Eigen::SelfAdjointEigenSolver<Matrix3> eigen(L.I_Cm_L);
      Matrix3 P = eigen.eigenvectors();
      if (P.determinant() < 0) P.col(0) = -P.col(0);
      // Keep the link axes when the tensor is already diagonal (the usual case).
      if ((L.I_Cm_L - Matrix3(L.I_Cm_L.diagonal().asDiagonal())).cwiseAbs().maxCoeff() < 1e-15) {
        P = Matrix3::Identity();
      }
      X_LC[i] = geometry::make_pose(P, L.p_LoCm_L);
    }
    auto X_BC0 = [&](int i) { return i == 0 ? Pose::Identity() : Pose(X_BL0[i] * X_LC[i]); };
    for (int i = 1; i <= 6; ++i) {
      const control::LinkDynamics& L = dyn.links[i - 1];
      const Matrix3 Ic = X_LC[i].linear().transpose() * L.I_Cm_L * X_LC[i].linear();
      const Vector3 inertia = Ic.diagonal();
      const Pose Xp = X_BC0(i - 1), Xc = X_BC0(i);
      const Matrix3 R_pc = Xp.linear().transpose() * Xc.linear();  // R_{C(i-1) C(i)}
      const Vector3 pivot_B = X_BL0[i - 1].translation();
      const Vector3 axis_C = Xc.linear().transpose() * X_BL0[i - 1].linear().col(2);
      const Vector3 parent_to_pivot = Xp.inverse() * pivot_B;
      const Vector3 pivot_to_com = -(Xc.inverse() * pivot_B);
      arm->setupRevolute(i - 1, L.mass_kg, bt(inertia), i - 2, bt_quat(R_pc.transpose()), bt(axis_C),
                         bt(parent_to_pivot), bt(pivot_to_com), true);
    }
    arm->finalizeMultiDof();
    arm->setLinearDamping(0.0);
    arm->setAngularDamping(0.0);
    arm->setUseGyroTerm(true);
    arm->setMaxCoordinateVelocity(100.0);
    arm->setCanSleep(false);
    arm->setHasSelfCollision(false);
    world->addMultiBody(arm.get());
    for (int i = 0; i < 6; ++i) {
      arm->setJointPos(i, q0(i));
      arm->setJointVel(i, 0.0);
    }
    // Colliders: pedestal on the base, each link's convex parts in its C frame.
    const auto geometry = robot::puma_link_geometry(model);
    for (const auto& link : geometry) {
      const int i = link.link;
      auto collider = std::make_unique<btMultiBodyLinkCollider>(arm.get(), i - 1);
      const Pose X_CL = i == 0 ? Pose::Identity() : Pose(X_LC[i].inverse());
      collider->setCollisionShape(hull_compound(link.parts, X_CL));
      flag(collider.get(), i == 0 ? "pedestal" : "link" + std::to_string(i), options.robot_friction);
      collider->setActivationState(DISABLE_DEACTIVATION);
      world->addCollisionObject(collider.get(), kGroupRobot,
                                i == 0 ? kGroupObject : (kGroupObject | kGroupStatic));
      if (i == 0) {
        arm->setBaseCollider(collider.get());
      } else {
        arm->getLink(i - 1).m_collider = collider.get();
      }
      colliders.push_back(std::move(collider));
    }
    if (options.joint_limits) {
      for (int i = 0; i < 6; ++i) {
        auto c = std::make_unique<btMultiBodyJointLimitConstraint>(arm.get(), i, model.limits[i].lower_rad,
                                                                   model.limits[i].upper_rad);
        world->addMultiBodyConstraint(c.get());
        mb_constraints.push_back(std::move(c));
      }
    }
    update_arm_transforms();
  }

  void update_arm_transforms() {
    btAlignedObjectArray<btQuaternion> w2l;
    btAlignedObjectArray<btVector3> origin;
    arm->forwardKinematics(w2l, origin);
    arm->updateCollisionObjectWorldTransforms(w2l, origin);
  }

  Joints q() const {
    Joints v;
    for (int i = 0; i < 6; ++i) v(i) = arm->getJointPos(i);
    return v;
  }
  Joints qd() const {
    Joints v;
    for (int i = 0; i < 6; ++i) v(i) = arm->getJointVel(i);
    return v;
  }
  Pose X_WE() const { return model.X_WB * robot::flange_pose(model, q()); }

  double tool_mass() const { return palm->getMass(); }

  std::unique_ptr<btRigidBody> make_body(double mass, btCollisionShape* shape, const Pose& X_W) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform = bt(X_W);
    auto body = std::make_unique<btRigidBody>(info);
    body->setDamping(0.0, 0.0);
    return body;
  }

  void build_tool() {
    const auto& g = options.gripper_geometry;
    const double palm_z = g.palm_offset_m + g.palm_thickness_m / 2.0;
    const double finger_z = g.palm_offset_m + g.palm_thickness_m + g.finger_length_m / 2.0;
    const double mp = options.gripper.palm_mass_kg, mf = options.gripper.finger_mass_kg;
    const double com_z = (mp * palm_z + 2 * mf * finger_z) / (mp + 2 * mf);
    X_EP0 = geometry::make_pose(Matrix3::Identity(), Vector3(0, 0, com_z));
    X_PS = X_EP0.inverse() * options.wrist.X_ES;
    palm_dz = palm_z - com_z;
    finger_dz = finger_z - com_z;
    const Vector3 ph(g.palm_width_x_m / 2, g.max_opening_m / 2 + g.finger_thickness_m, g.palm_thickness_m / 2);
    const Vector3 fh(g.finger_width_m / 2, g.finger_thickness_m / 2, g.finger_length_m / 2);
    tool_shape = new btCompoundShape();
    keep(tool_shape);
    tool_shape->addChildShape(bt(geometry::make_pose(Matrix3::Identity(), Vector3(0, 0, palm_dz))),
                              keep(new btBoxShape(bt(ph))));
    tool_shape->addChildShape(bt(finger_offset(+1, opening)), keep(new btBoxShape(bt(fh))));
    tool_shape->addChildShape(bt(finger_offset(-1, opening)), keep(new btBoxShape(bt(fh))));
    // Inertia about the COM: boxes plus parallel-axis terms (fingers at the initial opening).
    auto box_inertia = [](double m, const Vector3& h) {
      return Vector3(m * (h.y() * h.y() + h.z() * h.z()) / 3, m * (h.x() * h.x() + h.z() * h.z()) / 3,
                     m * (h.x() * h.x() + h.y() * h.y()) / 3);
    };
    const double fy = opening / 2 + g.finger_thickness_m / 2;
    Vector3 I = box_inertia(mp, ph) + 2 * box_inertia(mf, fh);
    I += Vector3(mp * palm_dz * palm_dz, mp * palm_dz * palm_dz, 0);
    I += 2 * mf * Vector3(fy * fy + finger_dz * finger_dz, finger_dz * finger_dz, fy * fy);
    btRigidBody::btRigidBodyConstructionInfo info(mp + 2 * mf, nullptr, tool_shape, bt(I));
    info.m_startWorldTransform = bt(Pose(X_WE() * X_EP0));
    palm = std::make_unique<btRigidBody>(info);
    palm->setDamping(0.0, 0.0);
    flag(palm.get(), "tool", options.robot_friction);
    palm->setActivationState(DISABLE_DEACTIVATION);
    world->addRigidBody(palm.get(), kGroupTool, kGroupObject | kGroupStatic);
    // Explicit spring-damper stability (semi-implicit Euler): k dt^2 / I and c dt / I well below 2.
    const Vector3 lever = X_PS.translation();
    const double Imin = I.minCoeff();
    const double kr = options.wrist.stiffness_Nm_per_rad.maxCoeff() +
                      options.wrist.stiffness_N_per_m.maxCoeff() * lever.squaredNorm();
    const double cr = options.wrist.damping_Nms_per_rad.maxCoeff() +
                      options.wrist.damping_Ns_per_m.maxCoeff() * lever.squaredNorm();
    const double m = mp + 2 * mf;
    const double worst = std::max({kr * dt * dt / Imin, cr * dt / Imin,
                                   options.wrist.stiffness_N_per_m.maxCoeff() * dt * dt / m,
                                   options.wrist.damping_Ns_per_m.maxCoeff() * dt / m});
    if (worst > 1.0) {
      throw std::invalid_argument("WorkcellSim: the wrist spring-damper is too stiff for the physics rate (" +
                                  std::to_string(worst) + " > 1 in k dt^2 / I or c dt / I): raise physics_hz, "
                                  "lower the stiffness or damping, or move the sensor frame nearer the tool");
    }
  }

  Pose finger_offset(int side, double width) const {
    const double y = side * (width / 2 + options.gripper_geometry.finger_thickness_m / 2);
    return geometry::make_pose(Matrix3::Identity(), Vector3(0, y, finger_dz));
  }

  void set_opening(double target) {
    closing = target < opening - 1e-9;
    opening_cmd = target;
    if (!welded.empty() && target > opening + 1e-9) release();
  }

  double current_opening() const { return opening; }

  // Moves the fingers towards the command at finger speed; a closing finger stops on contact.
  void move_fingers() {
    if (std::abs(opening_cmd - opening) < 1e-12) return;
    if (closing && !welded.empty()) return;  // holding a welded object
    if (closing && !touched_l.empty() && !touched_r.empty()) return;
    const double step = options.gripper.finger_speed_m_per_s * dt;
    opening += std::clamp(opening_cmd - opening, -step, step);
    tool_shape->updateChildTransform(1, bt(finger_offset(+1, opening)), false);
    tool_shape->updateChildTransform(2, bt(finger_offset(-1, opening)), true);
  }

  // Places palm and fingers at the static deflection of the wrist under the gripper's weight.
  void place_tool_at_equilibrium() {
    const Vector3 g_W = options.dynamics.gravity_W;
    const Pose X_WSf = X_WE() * options.wrist.X_ES;
    Pose X_WSt = X_WSf;
    for (int iter = 0; iter < 3; ++iter) {
      const Pose X_WP = X_WSt * X_PS.inverse();
      const Vector3 p_S = X_WSt.translation();
      const Vector3 f_needed = -tool_mass() * g_W;  // the spring must hold the weight up
      const Vector3 tau_needed = -(X_WP.translation() - p_S).cross(tool_mass() * g_W);
      // The spring's wrench on the tool is (-K dp, -K_r dth): holding the weight needs
      // dp = -K^-1 f_needed and dth = -K_r^-1 tau_needed (both in S axes).
      const Matrix3 R = X_WSf.linear();
      Pose D = Pose::Identity();
      D.translation() = -(R.transpose() * f_needed).cwiseQuotient(options.wrist.stiffness_N_per_m);
      const Vector3 th = -(R.transpose() * tau_needed).cwiseQuotient(options.wrist.stiffness_Nm_per_rad);
      if (th.norm() > 0) D.linear() = Eigen::AngleAxisd(th.norm(), th / th.norm()).toRotationMatrix();
      X_WSt = X_WSf * D;
    }
    const Pose X_WP = X_WSt * X_PS.inverse();
    set_body_pose(*palm, X_WP);
    // Moving with the flange: zero relative velocity.
    const Vector6 twist = flange_twist_W();
    for (btRigidBody* b : {palm.get()}) {
      const Vector3 r = eig(b->getWorldTransform().getOrigin()) - X_WE().translation();
      b->setLinearVelocity(bt(Vector3(twist.head<3>() + twist.tail<3>().cross(r))));
      b->setAngularVelocity(bt(Vector3(twist.tail<3>())));
    }
  }

  static void set_body_pose(btRigidBody& b, const Pose& X) {
    b.setWorldTransform(bt(X));
    b.setInterpolationWorldTransform(bt(X));
    b.setLinearVelocity(btVector3(0, 0, 0));
    b.setAngularVelocity(btVector3(0, 0, 0));
    b.clearForces();
  }

  // (v of the flange origin, w of link 6) in W.
  Vector6 flange_twist_W() const {
    const geometry::Matrix6 J = robot::jacobian(model, q(), robot::JacobianPoint::kFlange);
    const Vector6 t_B = J * qd();
    Vector6 t;
    t.head<3>() = model.X_WB.linear() * t_B.head<3>();
    t.tail<3>() = model.X_WB.linear() * t_B.tail<3>();
    return t;
  }

  void build_objects(const std::vector<SimObject>& objects) {
    std::set<std::string> seen;
    for (const auto& o : objects) {
      if (o.name.empty() || !seen.insert(o.name).second) {
        throw std::invalid_argument("sim object name '" + o.name + "' is empty or duplicated");
      }
      if (o.parts_O.empty()) throw std::invalid_argument("sim object '" + o.name + "' has no parts");
      Body b;
      b.name = o.name;
      b.fixed = o.fixed;
      btCollisionShape* shape = nullptr;
      if (o.box_size_m) {
        shape = keep(new btBoxShape(bt(Vector3(0.5 * *o.box_size_m))));
      } else {
        // Compound of hulls in O; the body frame is the compound's principal frame.
        auto* compound = new btCompoundShape();
        keep(compound);
        std::vector<btScalar> masses;
        for (const auto& part : o.parts_O) {
          if (part.size() < 4) throw std::invalid_argument("sim object '" + o.name + "' has a part with < 4 vertices");
          auto* hull = new btConvexHullShape();
          for (const auto& v : part) hull->addPoint(bt(v), false);
          hull->recalcLocalAabb();
          hull->optimizeConvexHull();
          keep(hull);
          compound->addChildShape(btTransform::getIdentity(), hull);
          btVector3 lo, hi;
          hull->getAabb(btTransform::getIdentity(), lo, hi);
          const btVector3 d = hi - lo;
          masses.push_back(d.x() * d.y() * d.z());
        }
        if (!o.fixed) {
          btTransform principal;
          btVector3 inertia_unused;
          double total = 0;
          for (auto m : masses) total += m;
          for (auto& m : masses) m = m / total * o.mass_kg;
          compound->calculatePrincipalAxisTransform(masses.data(), principal, inertia_unused);
          for (int k = 0; k < compound->getNumChildShapes(); ++k) {
            compound->updateChildTransform(k, principal.inverse() * compound->getChildTransform(k), false);
          }
          compound->recalculateLocalAabb();
          b.X_CO = eig(principal.inverse());
        }
        shape = compound;
      }
      const Pose X_WC = o.X_WO * b.X_CO.inverse();
      b.body = make_body(o.fixed ? 0.0 : o.mass_kg, shape, X_WC);
      flag(b.body.get(), o.name, o.friction);
      if (!options.allow_sleeping) b.body->setActivationState(DISABLE_DEACTIVATION);
      if (o.fixed) {
        world->addRigidBody(b.body.get(), kGroupStatic, kGroupRobot | kGroupTool | kGroupObject);
      } else {
        world->addRigidBody(b.body.get(), kGroupObject, kGroupRobot | kGroupTool | kGroupObject | kGroupStatic);
      }
      bodies.push_back(std::move(b));
    }
  }

  Body* find(const std::string& name) {
    for (auto& b : bodies) {
      if (b.name == name) return &b;
    }
    return nullptr;
  }

  bool weld_to_palm(const std::string& name) {
    Body* b = find(name);
    if (!b || b->fixed) return false;
    release();
    const btTransform X_PO = palm->getWorldTransform().inverse() * b->body->getWorldTransform();
    auto* c = new btFixedConstraint(*palm, *b->body, X_PO, btTransform::getIdentity());
    world->addConstraint(c, true);
    // Drop the existing tool-object contact manifolds (the weld only stops new ones).
    world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(b->body->getBroadphaseHandle(),
                                                                           world->getDispatcher());
    weld.reset(c);
    welded = name;
    b->body->activate(true);
    b->body->setActivationState(DISABLE_DEACTIVATION);
    return true;
  }

  void release() {
    if (!weld) return;
    world->removeConstraint(weld.get());
    weld.reset();
    if (Body* b = find(welded)) b->body->forceActivationState(ACTIVE_TAG);
    welded.clear();
  }

  void apply_wrist_spring() {
    const Pose X_WSf = X_WE() * options.wrist.X_ES;
    const Pose X_WP = eig(palm->getWorldTransform());
    const Pose X_WSt = X_WP * X_PS;
    const Matrix3 R = X_WSf.linear();
    const Vector3 p_Sf = X_WSf.translation(), p_St = X_WSt.translation();
    const Vector3 dp = R.transpose() * (p_St - p_Sf);
    const Vector3 dth = geometry::rotation_vector(R.transpose() * X_WSt.linear());
    const Vector6 twist = flange_twist_W();
    const Vector3 w6 = twist.tail<3>();
    const Vector3 v_Sf = twist.head<3>() + w6.cross(p_Sf - X_WE().translation());
    const Vector3 wP = eig(palm->getAngularVelocity());
    const Vector3 v_St = eig(palm->getLinearVelocity()) + wP.cross(p_St - X_WP.translation());
    const Vector3 dv = R.transpose() * (v_St - v_Sf);
    const Vector3 dw = R.transpose() * (wP - w6);
    const auto& w = options.wrist;
    const Vector3 f_S = -(w.stiffness_N_per_m.cwiseProduct(dp) + w.damping_Ns_per_m.cwiseProduct(dv));
    const Vector3 t_S = -(w.stiffness_Nm_per_rad.cwiseProduct(dth) + w.damping_Nms_per_rad.cwiseProduct(dw));
    const Vector3 f_W = R * f_S, t_W = R * t_S;
    palm->applyCentralForce(bt(f_W));
    palm->applyTorque(bt(Vector3(t_W + (p_St - X_WP.translation()).cross(f_W))));
    const Vector3 c6 = eig(arm->getLink(5).m_collider->getWorldTransform().getOrigin());
    arm->addLinkForce(5, bt(Vector3(-f_W)));
    arm->addLinkTorque(5, bt(Vector3(-t_W - (p_St - c6).cross(f_W))));
    // Reading: the spring's wrench on the tool plus the tool's weight, about S_t, in S axes.
    const Vector3 g = options.dynamics.gravity_W;
    Vector3 f_read = f_W, t_read = t_W;
    f_read += palm->getMass() * g;
    t_read += (X_WP.translation() - p_St).cross(palm->getMass() * g);
    wrench_true.head<3>() = R.transpose() * f_read;
    wrench_true.tail<3>() = R.transpose() * t_read;
    deflection.head<3>() = dp;
    deflection.tail<3>() = dth;
  }

  // Child index of the tool compound touched by a manifold point (0 palm, 1 left, 2 right).
  int tool_child(const btPersistentManifold* man, const btManifoldPoint& p) const {
    if (man->getBody0() == palm.get()) return p.m_index0;
    if (man->getBody1() == palm.get()) return p.m_index1;
    return -1;
  }

  void measure_fingers() {
    std::map<std::string, double> left, right;
    btDispatcher* d = world->getDispatcher();
    for (int m = 0; m < d->getNumManifolds(); ++m) {
      const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
      const btCollisionObject* other =
          man->getBody0() == palm.get() ? man->getBody1() : (man->getBody1() == palm.get() ? man->getBody0() : nullptr);
      if (!other) continue;
      const auto it = names.find(other);
      if (it == names.end()) continue;
      for (int k = 0; k < man->getNumContacts(); ++k) {
        const btManifoldPoint& p = man->getContactPoint(k);
        if (p.getDistance() > 5e-4) continue;
        const int child = tool_child(man, p);
        if (child == 1) left[it->second] += p.getAppliedImpulse() / dt;
        if (child == 2) right[it->second] += p.getAppliedImpulse() / dt;
      }
    }
    squeeze_l = squeeze_r = 0;
    touched_l.clear();
    touched_r.clear();
    for (const auto& [name, f] : left) {
      if (touched_l.empty() || f > squeeze_l) {
        squeeze_l = f;
        touched_l = name;
      }
    }
    for (const auto& [name, f] : right) {
      if (touched_r.empty() || f > squeeze_r) {
        squeeze_r = f;
        touched_r = name;
      }
    }
    if (!welded.empty()) {
      // A firm grasp squeezes with the motor force (the weld carries the load).
      squeeze_l = squeeze_r = options.gripper.squeeze_force_N;
    } else if (closing && !touched_l.empty() && touched_l == touched_r) {
      const Body* b = find_const(touched_l);
      if (b && !b->fixed) weld_to_palm(touched_l);
    }
  }

  const Body* find_const(const std::string& name) const {
    for (const auto& b : bodies) {
      if (b.name == name) return &b;
    }
    return nullptr;
  }

  void step_once() {
    const Joints v = qd();
    for (int i = 0; i < 6; ++i) {
      double tau = tau_cmd(i);
      if (options.joint_viscous_friction) {
        const auto& L = model.links[i];
        tau -= L.viscous_friction_Nms_per_rad * L.gear_ratio * L.gear_ratio * v(i);
      }
      arm->addJointTorque(i, tau);
    }
    move_fingers();
    apply_wrist_spring();
    world->stepSimulation(dt, 0, dt);
    time = static_cast<double>(++steps) * dt;
    measure_fingers();
  }
};

WorkcellSim::WorkcellSim(const robot::RobotModel& model, const std::vector<SimObject>& objects,
                         const SimOptions& options, const Joints& q0)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const std::string structure = robot::check_ik_structure(model);
  if (!structure.empty()) throw std::invalid_argument("WorkcellSim: " + structure);
  if (!(options.physics_hz > 0) || !std::isfinite(options.physics_hz)) {
    throw std::invalid_argument("WorkcellSim: physics_hz must be positive, found " +
                                std::to_string(options.physics_hz));
  }
  if (const auto v = options.joint_limits ? robot::check_joint_limits(model, q0, 1e-9)
                                          : std::optional<robot::LimitViolation>()) {
    throw std::invalid_argument("WorkcellSim: initial configuration: " + v->message);
  }
  if (!(options.initial_opening_m >= 0 && options.initial_opening_m <= options.gripper_geometry.max_opening_m)) {
    throw std::invalid_argument("WorkcellSim: initial opening " + std::to_string(options.initial_opening_m) +
                                " m outside [0, max_opening]");
  }
  m.model = model;
  m.options = options;
  m.dt = 1.0 / options.physics_hz;
  m.rng.seed(options.sensor.seed);
  m.opening_cmd = options.initial_opening_m;
  m.opening = options.initial_opening_m;
  gContactAddedCallback = min_friction_callback;

  // The gripper (palm + fingers at the initial opening) is the controller's payload on link 6.
  const auto& g = options.gripper_geometry;
  const double palm_z = g.palm_offset_m + g.palm_thickness_m / 2.0;
  const double finger_z = g.palm_offset_m + g.palm_thickness_m + g.finger_length_m / 2.0;
  const double mp = options.gripper.palm_mass_kg, mf = options.gripper.finger_mass_kg;
  control::DynamicOptions dopt = options.dynamics;
  dopt.payload.mass_kg = mp + 2 * mf;
  dopt.payload.p_6oCm_6 = Vector3(0, 0, (mp * palm_z + 2 * mf * finger_z) / (mp + 2 * mf));
  dopt.payload.I_Cm_6 = Matrix3::Zero();  // inertia: only its mass matters for gravity
  m.dyn = control::make_dynamic_model(model, dopt);
  // The arm itself is built WITHOUT the payload: the tool is a separate body on the spring.
  control::DynamicOptions arm_opt = options.dynamics;
  arm_opt.payload = {};
  const control::DynamicModel arm_dyn = control::make_dynamic_model(model, arm_opt);

  m.config = std::make_unique<btDefaultCollisionConfiguration>();
  m.dispatcher = std::make_unique<btCollisionDispatcher>(m.config.get());
  m.broadphase = std::make_unique<btDbvtBroadphase>();
  m.solver = std::make_unique<btMultiBodyConstraintSolver>();
  m.world = std::make_unique<btMultiBodyDynamicsWorld>(m.dispatcher.get(), m.broadphase.get(), m.solver.get(),
                                                       m.config.get());
  m.world->setGravity(bt(options.dynamics.gravity_W));
  m.world->getSolverInfo().m_numIterations = options.solver_iterations;

  const control::DynamicModel keep_dyn = m.dyn;
  m.dyn = arm_dyn;
  m.build_arm(q0);
  m.dyn = keep_dyn;
  m.build_tool();
  m.place_tool_at_equilibrium();
  m.build_objects(objects);
}

WorkcellSim::~WorkcellSim() {
  Impl& m = *impl_;
  if (!m.world) return;
  m.release();
  for (auto& c : m.mb_constraints) m.world->removeMultiBodyConstraint(c.get());
  for (auto& b : m.bodies) m.world->removeRigidBody(b.body.get());
  m.world->removeRigidBody(m.palm.get());
  for (auto& c : m.colliders) m.world->removeCollisionObject(c.get());
  m.world->removeMultiBody(m.arm.get());
}

void WorkcellSim::set_joint_torques(const Joints& tau) { impl_->tau_cmd = tau; }
void WorkcellSim::step() { impl_->step_once(); }
void WorkcellSim::step(double dt_s) {
  const long n = std::max(1L, std::lround(dt_s / impl_->dt));
  for (long i = 0; i < n; ++i) impl_->step_once();
}
void WorkcellSim::skip_steps(long steps) {
  Impl& m = *impl_;
  m.steps += std::max(0L, steps);
  m.time = static_cast<double>(m.steps) * m.dt;  // as step_once counts it
}
double WorkcellSim::dt_s() const { return impl_->dt; }
double WorkcellSim::time_s() const { return impl_->time; }
Joints WorkcellSim::q() const { return impl_->q(); }
Joints WorkcellSim::qd() const { return impl_->qd(); }

void WorkcellSim::set_joint_state(const Joints& q, const Joints& qd) {
  Impl& m = *impl_;
  Pose X_PO = Pose::Identity();
  Impl::Body* held = m.find(m.welded);
  if (held) X_PO = eig(m.palm->getWorldTransform().inverse() * held->body->getWorldTransform());
  for (int i = 0; i < 6; ++i) {
    m.arm->setJointPos(i, q(i));
    m.arm->setJointVel(i, qd(i));
  }
  m.update_arm_transforms();
  m.place_tool_at_equilibrium();
  if (held) Impl::set_body_pose(*held->body, eig(m.palm->getWorldTransform()) * X_PO);
}

Pose WorkcellSim::X_WE() const { return impl_->X_WE(); }
Pose WorkcellSim::X_WL_bullet(int link) const {
  if (link < 1 || link > 6) throw std::out_of_range("X_WL_bullet: link " + std::to_string(link) + " not in 1..6");
  const Pose X_WC = eig(impl_->arm->getLink(link - 1).m_collider->getWorldTransform());
  return X_WC * impl_->X_LC[link].inverse();
}

Pose WorkcellSim::X_WS() const { return impl_->X_WE() * impl_->options.wrist.X_ES; }
Pose WorkcellSim::X_WP() const { return eig(impl_->palm->getWorldTransform()); }
Pose WorkcellSim::X_WS_tool() const { return X_WP() * impl_->X_PS; }

Vector6 WorkcellSim::wrench_S_true() const { return impl_->wrench_true; }
Vector6 WorkcellSim::wrench_S() const {
  Vector6 w = impl_->wrench_true;
  std::normal_distribution<double> nf(0.0, impl_->options.sensor.force_noise_std_N);
  std::normal_distribution<double> nt(0.0, impl_->options.sensor.torque_noise_std_Nm);
  for (int i = 0; i < 3; ++i) {
    if (impl_->options.sensor.force_noise_std_N > 0) w(i) += nf(impl_->rng);
    if (impl_->options.sensor.torque_noise_std_Nm > 0) w(i + 3) += nt(impl_->rng);
  }
  return w;
}
Vector6 WorkcellSim::wrist_deflection() const { return impl_->deflection; }

void WorkcellSim::set_gripper_opening(double opening_m) {
  const double max = impl_->options.gripper_geometry.max_opening_m;
  impl_->set_opening(std::clamp(opening_m, 0.0, max));
}

GripperState WorkcellSim::gripper() const {
  GripperState s;
  s.opening_m = impl_->current_opening();
  s.command_m = impl_->opening_cmd;
  s.grasped = impl_->welded;
  s.squeeze_left_N = impl_->squeeze_l;
  s.squeeze_right_N = impl_->squeeze_r;
  return s;
}

bool WorkcellSim::attach(const std::string& object) { return impl_->weld_to_palm(object); }
void WorkcellSim::detach() { impl_->release(); }

std::vector<ObjectState> WorkcellSim::objects() const {
  std::vector<ObjectState> result;
  for (const auto& b : impl_->bodies) {
    ObjectState s;
    s.name = b.name;
    s.fixed = b.fixed;
    const Pose X_WC = eig(b.body->getWorldTransform());
    s.X_WO = X_WC * b.X_CO;
    const Vector3 w = eig(b.body->getAngularVelocity());
    s.w_W = w;
    s.v_W = eig(b.body->getLinearVelocity()) + w.cross(s.X_WO.translation() - X_WC.translation());
    s.sleeping = b.body->getActivationState() == ISLAND_SLEEPING;
    result.push_back(s);
  }
  return result;
}

std::optional<ObjectState> WorkcellSim::object(const std::string& name) const {
  for (const auto& s : objects()) {
    if (s.name == name) return s;
  }
  return std::nullopt;
}

void WorkcellSim::set_object_pose(const std::string& name, const Pose& X_WO) {
  Impl::Body* b = impl_->find(name);
  if (!b) throw std::invalid_argument("set_object_pose: no object named '" + name + "'");
  Impl::set_body_pose(*b->body, X_WO * b->X_CO.inverse());
  b->body->activate(true);
}

std::vector<ContactPair> WorkcellSim::contacts() const {
  std::vector<ContactPair> result;
  btDispatcher* d = impl_->world->getDispatcher();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* man = d->getManifoldByIndexInternal(m);
    const auto a = impl_->names.find(man->getBody0());
    const auto b = impl_->names.find(man->getBody1());
    if (a == impl_->names.end() || b == impl_->names.end()) continue;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      const btManifoldPoint& p = man->getContactPoint(k);
      if (p.getDistance() > 5e-4) continue;
      ContactPair c;
      static const char* kTool[3] = {"palm", "finger_left", "finger_right"};
      c.a = a->second;
      c.b = b->second;
      if (man->getBody0() == impl_->palm.get() && p.m_index0 >= 0 && p.m_index0 < 3) c.a = kTool[p.m_index0];
      if (man->getBody1() == impl_->palm.get() && p.m_index1 >= 0 && p.m_index1 < 3) c.b = kTool[p.m_index1];
      c.p_W = eig(p.getPositionWorldOnB());
      c.n_W = eig(p.m_normalWorldOnB);
      c.normal_force_N = p.getAppliedImpulse() / impl_->dt;
      c.distance_m = p.getDistance();
      result.push_back(c);
    }
  }
  return result;
}

const control::DynamicModel& WorkcellSim::dynamic_model() const { return impl_->dyn; }
const robot::RobotModel& WorkcellSim::model() const { return impl_->model; }
const SimOptions& WorkcellSim::options() const { return impl_->options; }

}  // namespace teleprog::sim
