#pragma once
// The motion modes of seed §6 as plain functions over plain data.
//
// Frames: every vector here is in the reference frame B of the seed. In this project B is the
// world frame W, with the origin moved to the slave wrist centre (origin of E): a displacement
// dW = (t_W, r_W) translates the wrist by t_W [m] and rotates it about its own centre by the RPY
// parameters r_W [rad] expressed in W's axes (X_WE' = [RPYtoM(r_W) R_WE, p_WoEo_W + t_W]).
// filter.h converts to and from the end-effector frame E in which the operator's Δd arrives.
// Constraint vectors (p_EoC_W, n_W, e_W) are as the world gives them (contact.h, Eq. 10).

#include "common/geometry/displacement.h"
#include "operator_station/world/contact.h"

#include <cstdint>

namespace teleprog::filter {

using geometry::Displacement;
using geometry::Matrix3;
using geometry::Pose;
using geometry::Vector3;
using world::Constraint;
using world::ConstraintSet;

/// Figure 6 classes of contact as far as pivoting is concerned (§6.3.8 (a)-(c)).
enum class ContactClass : std::uint8_t { point, line, plane };
ContactClass contact_class(world::ContactType type);
const char* to_string(ContactClass c);

/// Tunable constants of the filters. Lengths are per Cartesian step (the filters see increments).
struct FilterParams {
  /// ε of Eq. 13 and Eq. 14 [m]: the "surface tension". A translation away from a constraint
  /// smaller than this is dropped, so breaking a contact needs a decisive pull.
  double surface_tension_m = 2e-4;
  /// ξ of Eq. 21 [rad]: rotations that would lower the contact order and are smaller than this
  /// are dropped in pivot mode.
  double pivot_threshold_rad = 3e-3;
  /// Footnote 15: Eq. 16 replaces arcs by chords; |Δθ| is clamped to this [rad] per step.
  double max_pivot_step_rad = 0.5235987755982988;  // pi/6
  /// Angle [rad] under which two directions count as parallel (two-contact pivot condition on the
  /// primary edge and n_s, degenerate frames).
  double parallel_tolerance_rad = 2e-2;
  /// Pushing: minimum angle α between the pushing and sliding normals (Eq. 27) [rad]; a negative
  /// value means α_min = φ = atan(μ) as the seed suggests.
  double alpha_min_rad = -1.0;
  /// A push into a pushable object's face deeper than this per step [m] is "decisive" (enter
  /// pushing, §6.4.1).
  double push_enter_m = 1e-3;
  /// A pull away from the pushing contact larger than this per step [m] leaves pushing mode.
  double push_exit_m = 1e-3;
  /// Components of unit vectors below this count as zero (the ñ_x = 0 test of Eq. 14).
  double zero_tolerance = 1e-9;
};

/// Result codes of one filter call (never thrown: the loops are real time).
enum class FilterStatus : std::uint8_t {
  ok,               ///< filtered motion computed (it may be zero by the filter's rules)
  frozen,           ///< freeze mode: Δd' = 0 by definition
  no_constraint,    ///< a contact mode was asked for with no constraint: Δd' = 0
  conditions_unmet, ///< the mode's geometric conditions (§6.3.9, §6.4.1) fail: Δd' = 0
  invalid_input,    ///< non-finite input: Δd' = 0
};
const char* to_string(FilterStatus s);

// ---- §6.2 free space ----
/// General motion (t, r), freeze position (0, r), freeze orientation (t, 0).
Displacement free_general(const Displacement& d);
Displacement free_freeze_position(const Displacement& d);
Displacement free_freeze_orientation(const Displacement& d);

// ---- §6.3.6 slide, one contact ----
/// Eq. 12-13: t' = t - (t.n) n if t.n < ε, else t; r' = 0. `breaking` (may be null) is set when
/// the motion leaves the constraint (t.n >= ε).
Displacement slide_single(const Displacement& d_W, const Vector3& n_W, double epsilon_m,
                          bool* breaking = nullptr);

// ---- §6.3.7 slide, several contacts ----
/// Eq. 14: the Λ operator on component `axis` (0, 1, 2) of t_F given the constrained direction
/// ñ_F (both in the filtering frame F).
double lambda(const Vector3& t_F, const Vector3& n_tilde_F, int axis, double epsilon_m,
              double zero_tolerance);

/// Step 3 of Procedure 1: R_BF of the filtering frame {((ñp x ñj) x ñp)*, (ñp x ñj)*, ñp}. j is
/// the constraint whose ñ is least parallel to ñp; when all are parallel any orthogonal axis is
/// used. `primary` receives p.
Matrix3 sliding_filter_frame(const Vector3& t_W, const ConstraintSet& c, double zero_tolerance,
                             int* primary);

/// Procedure 1 (multi-constraint sliding). Works for one constraint too (it then differs from
/// Eq. 13 only in filtering per axis). Returns (t', 0). For every constraint i the result
/// satisfies t'.n_i >= 0 (never into a constraint): each component kept in F moves away, by at
/// least ε, from every constraint with a non-zero component on that axis. `breaking` (may be
/// null) receives one flag per constraint: the motion leaves it (t'.n_i > 0).
Displacement slide_multi(const Displacement& d_W, const ConstraintSet& c, double epsilon_m,
                         double zero_tolerance, std::vector<char>* breaking = nullptr);

// ---- §6.3.8 pivot, one contact ----
/// Eq. 15: R_BT (= R_BC) of the tangential/contact frame {((p x n) x p)*, (-p x n)*, (-p)*}
/// (footnote 13 when n || p). Precondition: |p| > 0.
Matrix3 tangential_frame(const Vector3& p_W, const Vector3& n_W);

/// Eq. 16-18: RPY rotation r' of the contact frame (in C coordinates) caused by the wrist motion
/// d_W: (-T t_y/|p|, T t_x/|p|, T r_z); the translation contributes only when t.p >= 0 (Eq. 17).
/// Angles are clamped to ±max_step_rad.
Vector3 contact_rotation(const Displacement& d_W, const Vector3& p_W, const Matrix3& R_BT,
                         double max_step_rad);

/// Eq. 21: Υ(x) = 0 if |x| < ξ else x.
inline double upsilon(double x, double xi) { return (x < xi && x > -xi) ? 0.0 : x; }

/// The point (from the wrist centre, in W) about which a plane contact tilts by the rotation
/// r_W (in W): the midpoint of the contact patch's corners on the side that stays down (the
/// patch's support in -(n x r)). The centroid p when the contact has no patch or r is about n.
Vector3 tilt_pivot(const Constraint& c, const Vector3& r_W);

/// Eq. 19 (line) and Eq. 22 (plane) filtering frames R_BF; identity for point contacts.
Matrix3 pivot_filter_frame(const Constraint& c, ContactClass cls);

/// §6.3.8 post-processing (App. A.3-A.4): the wrist displacement (in B at the wrist) that rotates
/// MO by the RPY rotation r_F (in F) about the contact point p_W (from the wrist).
Displacement wrist_motion_from_contact_rotation(const Matrix3& R_BF, const Vector3& r_F,
                                                const Vector3& p_W);

/// Single-contact pivot: Eq. 15-23 plus post-processing. Returns the wrist displacement in B.
/// Precondition: |c.p_EoC_W| > 0 (else the result is zero and `ok` false).
Displacement pivot_single(const Displacement& d_W, const Constraint& c, const FilterParams& p,
                          bool* ok = nullptr);

// ---- §6.3.9 pivot, two contacts ----
/// Index of the primary (non face/face) contact when the §6.3.9 conditions hold: exactly two
/// constraints, one face/face (secondary), the other of lower order, a line primary's edge
/// parallel to n_s. -1 otherwise; `why` (may be null) receives the failed condition.
int two_contact_primary(const ConstraintSet& c, double parallel_tolerance_rad,
                        const char** why = nullptr);
/// Eq. 24: R_BF {((np x ns) x ns)*, (np x ns)*, ns}; also Eq. 26 (the pushing frame F_P).
/// Precondition: np and ns not parallel.
Matrix3 normal_pair_frame(const Vector3& n_p_W, const Vector3& n_s_W);
/// Eq. 24-25 plus post-processing. Zero (ok false) when the conditions fail.
Displacement pivot_two(const Displacement& d_W, const ConstraintSet& c, const FilterParams& p,
                       bool* ok = nullptr, const char** why = nullptr);

// ---- §6.4 pushing ----
struct PushGeometry {
  Vector3 n_p_W = Vector3::UnitX();  ///< pushing contact normal (from the pushed object to MO)
  Vector3 n_s_W = Vector3::UnitZ();  ///< sliding (support) contact normal (towards the pushed object)
  double mu = 0.5;                   ///< Coulomb coefficient of the sliding contact
};
/// θ of Eq. 29 for translation t_W in the pushing frame: atan2(P t_x, -P t_z).
double push_angle(const Vector3& t_W, const Matrix3& R_BP);
/// Eq. 26-29: t' = (P t_x) d_s when φ < θ < π/2 and α > α_min, else 0. r' = 0.
/// `ok` false when α <= α_min (Eq. 27) or the normals are parallel.
Displacement push_single(const Displacement& d_W, const PushGeometry& g, const FilterParams& p,
                         bool* ok = nullptr);
/// §6.4.2 sliding push along further constraints `others` (the pushed object against walls):
/// Eq. 29 first, then the result is kept only along directions that do not enter any other
/// constraint: unchanged if it leaves them all by at least ε, projected onto the line
/// n_s x n_j when one other constraint blocks, zero when more block.
Displacement push_multi(const Displacement& d_W, const PushGeometry& g, const ConstraintSet& others,
                        const FilterParams& p, bool* ok = nullptr);

}  // namespace teleprog::filter
