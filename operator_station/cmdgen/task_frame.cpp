#include "operator_station/cmdgen/task_frame.h"

#include "common/geometry/displacement.h"
#include "operator_station/cmdgen/detail/rounding.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace teleprog::cmdgen {
namespace {

// A projected direction shorter than this (of a unit vector) is too close to the normal to
// define an in-plane axis (about 30 degrees from the normal).
constexpr double kMinInPlane = 0.5;

std::optional<Vector3> in_plane(const Vector3& v, const Vector3& n_unit) {
  const Vector3 proj = v - v.dot(n_unit) * n_unit;
  const double len = proj.norm();
  if (!(v.norm() > 0) || len < kMinInPlane * v.norm()) return std::nullopt;
  return Vector3(proj / len);
}

int order_sum(const Contact& c) {
  return world::order(c.f1.type) + world::order(c.f2.type);
}

using detail::round_to;

}  // namespace

Pose TaskFrame::X_BT() const { return geometry::make_pose(R_BT, p_BoTo_B); }

ContactClass contact_class(world::ContactType type) {
  using T = world::ContactType;
  switch (type) {
    case T::face_face: return ContactClass::kPlane;
    case T::edge_face:
    case T::face_edge:
    case T::edge_edge_parallel: return ContactClass::kLine;
    default: return ContactClass::kPoint;
  }
}

ContactKey key_of(const Contact& c) {
  return {c.f1.object, static_cast<int>(c.f1.type), c.f1.index,
          c.f2.object, static_cast<int>(c.f2.type), c.f2.index};
}

int primary_contact(const std::vector<Contact>& contacts, bool pivoting, const Matrix3& R_BW,
                    const std::optional<ContactKey>& preferred) {
  const Vector3 up_B = R_BW.col(2);  // z_W, against gravity
  int best = -1;
  auto better = [&](const Contact& c, const Contact& b) {
    const int oc = order_sum(c), ob = order_sum(b);
    if (oc != ob) return pivoting ? oc < ob : oc > ob;
    if (preferred) {
      const bool pc = key_of(c) == *preferred, pb = key_of(b) == *preferred;
      if (pc != pb) return pc;
    }
    const double uc = c.n_B.normalized().dot(up_B), ub = b.n_B.normalized().dot(up_B);
    if (std::abs(uc - ub) > 1e-9) return uc > ub;
    return key_of(c) < key_of(b);
  };
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (best < 0 || better(contacts[i], contacts[static_cast<std::size_t>(best)]))
      best = static_cast<int>(i);
  }
  return best;
}

std::optional<Vector3> contact_edge(const Contact& c) {
  if (!(c.n_B.norm() > 0)) return std::nullopt;
  return in_plane(c.e_B, c.n_B.normalized());
}

TaskFrame contact_task_frame(const Contact& c, const Matrix3& R_BW,
                             const std::optional<Vector3>& hint_B) {
  if (!(c.n_B.norm() > 0) || !c.n_B.allFinite()) {
    std::ostringstream os;
    os << "contact_task_frame: contact " << world::describe(c.f1, c.f2)
       << " has no constraint normal (n_B = " << c.n_B.transpose() << ")";
    throw std::invalid_argument(os.str());
  }
  const Vector3 z = c.n_B.normalized();
  std::optional<Vector3> y = contact_edge(c);
  if (!y && hint_B) y = in_plane(*hint_B, z);
  if (!y) y = in_plane(R_BW.col(1), z);  // W's y, then W's z
  if (!y) y = in_plane(R_BW.col(2), z);
  TaskFrame f;
  f.p_BoTo_B = c.p_B;
  f.R_BT = geometry::frame_from_y_z(*y, z);  // {y x z, y, z}, App. A.2
  return f;
}

TaskFrame task_frame(const std::vector<Contact>& contacts, bool pivoting, const Matrix3& R_BW,
                     const std::optional<Vector3>& hint_B,
                     const std::optional<ContactKey>& preferred) {
  const int p = primary_contact(contacts, pivoting, R_BW, preferred);
  if (p < 0) throw std::invalid_argument("task_frame: the contact set is empty");
  const Contact& primary = contacts[static_cast<std::size_t>(p)];
  if (contact_edge(primary) || hint_B || contacts.size() == 1 || pivoting)
    return contact_task_frame(primary, R_BW, hint_B);
  // No edge on the primary: align n_y with the crease of the primary and a secondary contact.
  const Vector3 n_p = primary.n_B.normalized();
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (static_cast<int>(i) == p || !(contacts[i].n_B.norm() > 0)) continue;
    const Vector3 crease = contacts[i].n_B.normalized().cross(n_p);
    if (crease.norm() >= kMinInPlane) return contact_task_frame(primary, R_BW, Vector3(crease));
  }
  return contact_task_frame(primary, R_BW);
}

TaskFrame pushing_frame(const Vector3& p_pushing_B, const Vector3& n_p_B, const Vector3& n_s_B) {
  const Vector3 ns = n_s_B.normalized();
  const Vector3 y = n_p_B.cross(ns);
  if (!(y.norm() > 1e-6) || !y.allFinite()) {
    std::ostringstream os;
    os << "pushing_frame: pushing normal " << n_p_B.transpose() << " and sliding normal "
       << n_s_B.transpose() << " are parallel (Eq. 26 needs non-parallel normals; Eq. 27 the angle alpha > 0)";
    throw std::invalid_argument(os.str());
  }
  TaskFrame f;
  f.p_BoTo_B = p_pushing_B;
  f.R_BT = geometry::frame_from_y_z(y, ns);  // n_x = y x z = ((n_p x n_s) x n_s)*
  return f;
}

Compliance compliance(const std::vector<Contact>& contacts, int primary,
                      const TaskFrame& frame, bool pivoting, double secondary_min) {
  Compliance c;
  c.contact_axis.assign(contacts.size(), -1);
  if (primary < 0 || static_cast<std::size_t>(primary) >= contacts.size()) return c;
  c.force[2] = true;
  c.preload_coef[2] = -1.0;
  c.contact_axis[static_cast<std::size_t>(primary)] = 2;
  switch (contact_class(contacts[static_cast<std::size_t>(primary)].type)) {
    case ContactClass::kPoint: break;
    case ContactClass::kLine: c.force[3] = true; break;
    case ContactClass::kPlane: c.force[3] = c.force[4] = true; break;
  }
  if (pivoting) return c;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    if (static_cast<int>(i) == primary) continue;
    const Vector3 n_T = frame.R_BT.transpose() * contacts[i].n_B.normalized();
    const int axis = std::abs(n_T.x()) >= std::abs(n_T.y()) ? 0 : 1;
    if (std::abs(n_T(axis)) < secondary_min) {
      // Parallel to the primary (e.g. a second face/face on the same plane): z keeps it.
      if (std::abs(n_T.z()) > 1.0 - 1e-6) c.contact_axis[i] = 2;
      continue;
    }
    c.force[static_cast<std::size_t>(axis)] = true;
    c.preload_coef[static_cast<std::size_t>(axis)] = round_to(-n_T(axis), 1e3);
    c.contact_axis[i] = axis;
  }
  return c;
}

}  // namespace teleprog::cmdgen
