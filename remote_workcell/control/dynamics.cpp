#include "remote_workcell/control/dynamics.h"

#include "common/robot/kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleprog::control {
namespace {

using geometry::Matrix3;
using geometry::Vector3;

struct Chain {
  std::array<Vector3, 7> o;      // o[i]: origin of frame L_i in B (o[0] base origin)
  std::array<Vector3, 7> z;      // z[i]: z axis of frame L_i in B
  std::array<Matrix3, 7> R;      // R[i]: R_B_Li
};

Chain chain(const DynamicModel& m, const Joints& q) {
  Chain c;
  c.o[0] = Vector3::Zero();
  c.z[0] = Vector3::UnitZ();
  c.R[0] = Matrix3::Identity();
  geometry::Pose X = geometry::Pose::Identity();
  for (int i = 0; i < 6; ++i) {
    X = X * robot::link_transform(m.kinematics.dh[i], q(i));
    c.o[i + 1] = X.translation();
    c.R[i + 1] = X.linear();
    c.z[i + 1] = X.linear().col(2);
  }
  return c;
}

Joints rne(const DynamicModel& m, const Joints& q, const Joints& qd, const Joints& qdd,
           const Vector3& gravity_B, const Vector3& f_ext, const Vector3& tau_ext) {
  const Chain c = chain(m, q);
  std::array<Vector3, 7> w, dw, a;  // angular vel/acc of link i, linear acc of o[i]
  w[0] = dw[0] = Vector3::Zero();
  a[0] = -gravity_B;
  std::array<Vector3, 6> F, N, cm;
  for (int i = 1; i <= 6; ++i) {
    const Vector3& zi = c.z[i - 1];
    w[i] = w[i - 1] + zi * qd(i - 1);
    dw[i] = dw[i - 1] + zi * qdd(i - 1) + w[i - 1].cross(zi * qd(i - 1));
    const Vector3 r = c.o[i] - c.o[i - 1];
    a[i] = a[i - 1] + dw[i].cross(r) + w[i].cross(w[i].cross(r));
    const LinkDynamics& L = m.links[i - 1];
    const Vector3 rc = c.R[i] * L.p_LoCm_L;  // from o[i] to the COM
    cm[i - 1] = c.o[i] + rc;
    const Vector3 ac = a[i] + dw[i].cross(rc) + w[i].cross(w[i].cross(rc));
    const Matrix3 I = c.R[i] * L.I_Cm_L * c.R[i].transpose();
    F[i - 1] = L.mass_kg * ac;
    N[i - 1] = I * dw[i] + w[i].cross(I * w[i]);
  }
  Joints tau;
  // Wrench exerted on link i by link i-1 (force f, moment n about o[i-1]); beyond link 6 the
  // environment pushes with (f_ext, tau_ext) at o[6], so the arm must supply its negative.
  Vector3 f = -f_ext;
  Vector3 n = -tau_ext;
  Vector3 o_next = c.o[6];
  for (int i = 6; i >= 1; --i) {
    const Vector3& o_prev = c.o[i - 1];
    n = n + (o_next - o_prev).cross(f) + N[i - 1] + (cm[i - 1] - o_prev).cross(F[i - 1]);
    f = f + F[i - 1];
    tau(i - 1) = n.dot(c.z[i - 1]);
    o_next = o_prev;
  }
  return tau;
}

}  // namespace

DynamicModel make_dynamic_model(const robot::RobotModel& model, const DynamicOptions& options) {
  DynamicModel m;
  m.kinematics = model;
  m.gravity_B = model.X_WB.linear().transpose() * options.gravity_W;
  for (int i = 0; i < 6; ++i) {
    const robot::LinkInertia& in = model.links[i];
    const std::string who = "link " + std::to_string(i + 1);
    if (!std::isfinite(in.mass_kg) || in.mass_kg < 0) {
      throw std::invalid_argument(who + ": mass " + std::to_string(in.mass_kg) + " kg is invalid");
    }
    if (!in.I_Cm_L.allFinite() || (in.I_Cm_L - in.I_Cm_L.transpose()).cwiseAbs().maxCoeff() > 1e-12) {
      throw std::invalid_argument(who + ": inertia is not a finite symmetric matrix");
    }
    LinkDynamics L;
    L.mass_kg = std::max(in.mass_kg, options.min_link_mass_kg);
    L.p_LoCm_L = in.p_LoCm_L;
    L.I_Cm_L = in.I_Cm_L;
    for (int k = 0; k < 3; ++k) L.I_Cm_L(k, k) = std::max(L.I_Cm_L(k, k), options.min_inertia_kgm2);
    m.armature_kgm2[i] = in.motor_inertia_kgm2 * in.gear_ratio * in.gear_ratio;
    if (options.add_armature) {
      const double alpha = model.dh[i].alpha_rad;
      const Vector3 u(0.0, std::sin(alpha), std::cos(alpha));
      L.I_Cm_L += m.armature_kgm2[i] * u * u.transpose();
    }
    m.links[i] = L;
  }
  const Payload& p = options.payload;
  if (p.mass_kg > 0) {
    // Lump the payload into link 6 (frame L6 = flange 6): combined COM and parallel-axis inertia.
    LinkDynamics& L = m.links[5];
    const double M = L.mass_kg + p.mass_kg;
    const Vector3 c = (L.mass_kg * L.p_LoCm_L + p.mass_kg * p.p_6oCm_6) / M;
    auto shift = [](double mass, const Vector3& d) {
      return Matrix3(mass * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose()));
    };
    L.I_Cm_L = L.I_Cm_L + shift(L.mass_kg, L.p_LoCm_L - c) + p.I_Cm_6 + shift(p.mass_kg, p.p_6oCm_6 - c);
    L.p_LoCm_L = c;
    L.mass_kg = M;
  }
  return m;
}

Joints inverse_dynamics(const DynamicModel& model, const Joints& q, const Joints& qd,
                        const Joints& qdd, const Vector3& f_ext_B, const Vector3& tau_ext_B) {
  return rne(model, q, qd, qdd, model.gravity_B, f_ext_B, tau_ext_B);
}

Joints gravity_torque(const DynamicModel& model, const Joints& q) {
  return rne(model, q, Joints::Zero(), Joints::Zero(), model.gravity_B, Vector3::Zero(),
             Vector3::Zero());
}

geometry::Matrix6 mass_matrix(const DynamicModel& model, const Joints& q) {
  geometry::Matrix6 M;
  for (int i = 0; i < 6; ++i) {
    M.col(i) = rne(model, q, Joints::Zero(), Joints::Unit(i), Vector3::Zero(), Vector3::Zero(),
                   Vector3::Zero());
  }
  return 0.5 * (M + M.transpose());
}

double potential_energy(const DynamicModel& model, const Joints& q) {
  const Chain c = chain(model, q);
  double V = 0.0;
  for (int i = 1; i <= 6; ++i) {
    const LinkDynamics& L = model.links[i - 1];
    V -= L.mass_kg * model.gravity_B.dot(c.o[i] + c.R[i] * L.p_LoCm_L);
  }
  return V;
}

}  // namespace teleprog::control
