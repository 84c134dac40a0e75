#pragma once
// Task frames of seed §8.2 and the hybrid-control set-up of §8.3 for the contact state of the
// virtual world (contact.h, §5.5-5.6, constraint normals of §6.3.2).
//
// For one elementary contact the task frame F_T = {p; n_x, n_y, n_z} is
//  - origin p: the centroid of the contact feature (Contact::p_B);
//  - n_z: the constraint normal n (away from the environment feature, towards MO);
//  - n_y: along the edge when the contact involves one (Contact::e_B, made orthogonal to
//    n_z); otherwise a direction in the contact plane: the projection of a `hint` when one is
//    given (e.g. the edge that a pivot will bring down, §8.4.2), else of W's y axis (W's z axis
//    when n is close to W's y);
//  - n_x = n_y x n_z (right-handed).
// Several contacts (the seed leaves the choice open, "more work needs to be done"): the frame is
// built on one primary contact: in pivot mode the lowest-order contact (the pivot point, §6.3.9),
// otherwise the highest-order one (plane > line > point); ties: see primary_contact().
// When the primary has no edge, n_y is taken along the crease n_s x n_p of the primary and the
// first secondary contact whose normal is not parallel (so motion along n_y keeps both contacts
// and n_x points into the secondary feature). docs/command_generation.md discusses the choice.
//
// All vectors are in the robot base B (the language's KB, the seed's reference frame B;
// contact.h). The rules that prefer a direction of the world (W's y and z above, the tie-break
// towards the supporting surface in primary_contact()) take W's axes in B from R_BW, so the
// frame does not depend on how the robot is mounted.

#include "operator_station/cmdgen/contact.h"

#include <array>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace teleprog::cmdgen {

/// F_T in B: origin p_BoTo_B [m] and rotation R_BT (columns n_x, n_y, n_z).
struct TaskFrame {
  Vector3 p_BoTo_B = Vector3::Zero();
  Matrix3 R_BT = Matrix3::Identity();
  Pose X_BT() const;
  Vector3 n_x() const { return R_BT.col(0); }
  Vector3 n_y() const { return R_BT.col(1); }
  Vector3 n_z() const { return R_BT.col(2); }
};

/// Figure 6 classes (§6.3.8 (a)-(c), §8.3): point, line or plane contact.
enum class ContactClass : std::uint8_t { kPoint, kLine, kPlane };
ContactClass contact_class(world::ContactType type);

/// Identity of an elementary contact: the two features (object, type, index each). A contact is
/// "added" or "removed" (§8) when its key appears or disappears between two world steps.
using ContactKey = std::tuple<int, int, int, int, int, int>;
ContactKey key_of(const Contact& contact);

/// The contact the frame is built on; -1 for an empty set. The highest-order contact (plane >
/// line > point), or with `pivoting` the lowest-order one; ties go to `preferred` when present
/// (the previous primary, so the frame stays put when a contact is added), then to the normal
/// most opposed to gravity (largest n . z_W, z_W = R_BW's z column: the supporting surface),
/// then to the smaller key.
int primary_contact(const std::vector<Contact>& contacts, bool pivoting, const Matrix3& R_BW,
                    const std::optional<ContactKey>& preferred = std::nullopt);

/// The edge direction of the contact made orthogonal to its normal, unit; nullopt when the
/// contact has no edge (e_B zero or parallel to n_B).
std::optional<Vector3> contact_edge(const Contact& contact);

/// §8.2 frame of a single contact; R_BW gives W's axes in B for the default n_y. `hint_B`, when
/// set and not parallel to the normal, gives n_y for contacts without an edge. Precondition:
/// contact.n_B is non-zero (throws std::invalid_argument naming the contact otherwise).
TaskFrame contact_task_frame(const Contact& contact, const Matrix3& R_BW,
                             const std::optional<Vector3>& hint_B = std::nullopt);

/// Frame of a contact set (primary contact + crease rule above). Throws std::invalid_argument
/// for an empty set.
TaskFrame task_frame(const std::vector<Contact>& contacts, bool pivoting, const Matrix3& R_BW,
                     const std::optional<Vector3>& hint_B = std::nullopt,
                     const std::optional<ContactKey>& preferred = std::nullopt);

/// The pushing frame of §6.4.1, Eq. 26: origin at the pushing contact point, n_x =
/// ((n_p x n_s) x n_s)* (the sliding direction d_s), n_y = (n_p x n_s)*, n_z = n_s, with n_p the
/// pushing contact normal (from the pushed object towards MO) and n_s the normal of the
/// supporting face/face contact. Throws std::invalid_argument when n_p and n_s are parallel.
TaskFrame pushing_frame(const Vector3& p_pushing_B, const Vector3& n_p_B, const Vector3& n_s_B);

/// §8.3 hybrid set-up of a compliant motion in the task frame of `primary`.
struct Compliance {
  /// Selection, axes x, y, z, rx, ry, rz of T; true = force controlled (F).
  std::array<bool, 6> force{};
  /// Compliance force (tool on environment) per axis as a multiple of the motion's symbolic
  /// force (F_slide or F_stick): -1 on z keeps the primary contact.
  std::array<double, 6> preload_coef{};
  /// For each contact of the set, the force-controlled translational axis that keeps it (0..2),
  /// or -1 when none does (used for the acceleration guard of §8.4.1).
  std::vector<int> contact_axis;
};

/// Selection and preload for sliding (pivoting = false) or pivoting in the contact set:
/// z is force controlled (preload -1) in every contact; rotations: point contact all P, line
/// contact rx F (zero torque about the in-plane axis perpendicular to the edge), plane contact
/// rx and ry F (§8.3). In slide mode each secondary contact whose normal has a component of at
/// least `secondary_min` along x or y of T also gets that axis force controlled, preload
/// -n_s component (rounded to 1e-3). Coefficients are rounded so the text stays short.
Compliance compliance(const std::vector<Contact>& contacts, int primary,
                      const TaskFrame& frame, bool pivoting, double secondary_min = 0.5);

}  // namespace teleprog::cmdgen
