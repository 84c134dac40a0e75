#pragma once
// Contact type determination (seed §5.5) and constraint information (§5.6, Eq. 10-11) with the
// constraint-normal conventions of §6.3.2, for every contact type of the seed's Figure 6 including
// the concave vertex and edge cases.
//
// Conventions: object 1 is the movable object MO (rigidly attached to the slave), object 2 the
// environment. Vectors are in the world frame W. The constraint normal points away from the
// environment feature towards MO (the direction MO cannot move against).

#include "operator_station/world/polyhedron.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace teleprog::world {

enum class FeatureType : std::uint8_t { vertex = 0, edge = 1, face = 2 };
const char* to_string(FeatureType t);

/// A feature of an object's boundary representation: `index` into its vertices, edges or faces.
struct Feature {
  int object = -1;  ///< body index in the World (or caller-defined in the free functions)
  FeatureType type = FeatureType::vertex;
  int index = -1;
  Convexity convexity = Convexity::convex;  ///< of the vertex or edge (faces: convex)
  bool operator==(const Feature& o) const {
    return object == o.object && type == o.type && index == o.index;
  }
};

/// Figure 6 contact types, named MO-feature/environment-feature. Edge/edge splits into the
/// crossing point contact and the parallel line contact.
enum class ContactType : std::uint8_t {
  vertex_face,
  face_vertex,
  edge_face,
  face_edge,
  face_face,
  edge_edge_crossing,
  edge_edge_parallel,
  vertex_edge,
  edge_vertex,
  vertex_vertex,
};
const char* to_string(ContactType t);
/// "vertex/concave-edge", "edge/face", ... from the two features.
std::string describe(const Feature& f1, const Feature& f2);
/// Remaining translational+rotational degrees of freedom are fewer for higher-order contacts;
/// this is the order used by §6.3.2 to let the higher-order feature dominate: vertex 0, edge 1,
/// face 2.
inline int order(FeatureType t) { return static_cast<int>(t); }

/// The polygon of a face/face contact (the overlap of the two faces, on the environment face's
/// plane), at most kMaxPatch corners; a larger overlap keeps the corners that support it in
/// kMaxPatch evenly spread in-plane directions. Empty for other contact types.
constexpr int kMaxPatch = 8;
struct ContactPatch {
  ContactPatch() { corners.fill(Vector3::Zero()); }  // Eigen leaves its vectors uninitialised
  std::array<Vector3, kMaxPatch> corners;
  int size = 0;
};

struct Contact {
  Feature f1;  ///< MO feature
  Feature f2;  ///< environment feature
  ContactType type = ContactType::vertex_face;
  Vector3 p_W = Vector3::Zero();   ///< contact point: centroid of the contact feature (see .cpp)
  Vector3 c1_W = Vector3::Zero();  ///< MO feature centroid
  Vector3 c2_W = Vector3::Zero();  ///< environment feature centroid
  Vector3 n_W = Vector3::UnitZ();  ///< constraint normal (§6.3.2), unit, towards MO
  Vector3 e_W = Vector3::Zero();   ///< edge direction (unit) when an edge is involved, else 0
  double distance_m = 0.0;         ///< gap at classification (about epsilon)
  double misalignment_rad = 0.0;   ///< angular error removed (or to remove) by realignment
  Vector3 pivot_W = Vector3::Zero();  ///< nearest point on MO: the realignment pivot
  ContactPatch patch_W;               ///< face/face: the contact polygon in W
};

/// Eq. 10: c_i = {f1, f2, p, n, e}, vectors in the global frame (here W). p runs from the slave
/// wrist centre (origin of E) to the contact point.
struct Constraint {
  FeatureType f1 = FeatureType::vertex;
  FeatureType f2 = FeatureType::vertex;
  Vector3 p_EoC_W = Vector3::Zero();
  Vector3 n_W = Vector3::UnitZ();
  Vector3 e_W = Vector3::Zero();
  ContactType type = ContactType::vertex_face;
  int object1 = -1, object2 = -1;  ///< bodies of f1 and f2
  /// Face/face: the contact polygon's corners, from the wrist centre like p (a pivot out of a
  /// plane contact turns about the polygon's edge on the side that lifts). Empty otherwise.
  ContactPatch patch_EoP_W;
};
/// Eq. 11: the list of active constraints.
using ConstraintSet = std::vector<Constraint>;

Constraint make_constraint(const Contact& contact, const Vector3& p_WoEo_W);

struct ContactTolerances {
  /// Tolerance bound on relative orientation: a feature within this angle of alignment is
  /// upgraded to the higher-order contact (vertex -> edge -> face).
  double angle_rad = 1e-2;
  /// Distance tolerance for locating a nearest point on a feature of a non-convex B-rep.
  double locate_m = 1e-7;
};

/// The contact feature of a convex polyhedron P (pose X_WP) whose other object lies in direction
/// u_W (unit, from P towards the other object): the face, edge or vertex supporting u_W, upgraded
/// within the angle tolerance. `misalignment_rad` receives the angle by which the chosen feature
/// misses exact alignment with u_W (0 for vertices). `start_vertex` (may be null): the vertex the
/// support search climbs from (the last answer for the same pair, updated), instead of scanning
/// every vertex; the supporting vertex is the same either way but for exact ties, which all lie
/// on the feature chosen.
Feature support_feature(const Polyhedron& P, const Pose& X_WP, const Vector3& u_W,
                        const ContactTolerances& tol, double* misalignment_rad,
                        int* start_vertex = nullptr);

/// The contact feature of any (also non-convex) B-rep at surface point p_W: the vertex, edge or
/// face containing it (within tol.locate_m), upgraded to an incident higher-order feature aligned
/// with u_W within tol.angle_rad.
Feature located_feature(const Polyhedron& P, const Pose& X_WP, const Vector3& p_W,
                        const Vector3& u_W, const ContactTolerances& tol, double* misalignment_rad);

/// Builds the contact from the two features: type, normal (§6.3.2), edge direction, feature
/// centroids and contact point. u_W: unit direction from the environment towards MO (sets the
/// sign of normals whose axis only is fixed by the convention). pivot_W: MO's nearest point.
Contact make_contact(const Polyhedron& M, const Pose& X_WM, const Feature& f1, const Polyhedron& O,
                     const Pose& X_WO, const Feature& f2, const Vector3& u_W, double distance_m,
                     const Vector3& pivot_W, const ContactTolerances& tol);

/// Replaces groups of contacts that share one MO feature and touch the faces around a concave
/// edge (two faces) or concave vertex (three or more faces) of the environment by one contact
/// with that concave feature (vertex/concave-edge, edge/concave-edge, vertex/concave-vertex),
/// and symmetrically for concave features of MO. Removes duplicates.
void merge_concave_contacts(const Polyhedron& M, const Pose& X_WM, const Polyhedron& O,
                            const Pose& X_WO, const ContactTolerances& tol,
                            std::vector<Contact>& contacts);

/// The rigid correction (a rotation about contact.pivot_W, as a world-frame transform to
/// left-multiply MO's pose with) that removes the misalignment of face/face, edge/face,
/// face/edge and edge/edge-parallel contacts. Identity for the other types.
Pose realignment(const Polyhedron& M, const Pose& X_WM, const Polyhedron& O, const Pose& X_WO,
                 const Contact& contact);

}  // namespace teleprog::world
