#pragma once
// Convex polyhedral geometry of the slave (seed §5.1: polyhedral B-rep world model): each PUMA
// link as a few convex prisms/boxes in its own DH link frame, and a parallel-jaw gripper in the
// flange frame. Plain structs (vertex lists + faces); distance/collision code builds on them.
// Sizes are approximations derived from the DH values (not a CAD model of the real arm).

#include "common/robot/robot_model.h"

#include <string>
#include <vector>

namespace teleprog::robot {

/// A convex polyhedron: the convex hull of `vertices` (metres, in the owning frame). faces index
/// into vertices, counter-clockwise seen from outside (outward normal by the right-hand rule).
struct ConvexPolyhedron {
  std::string name;
  std::vector<geometry::Vector3> vertices;
  std::vector<std::vector<int>> faces;
};

/// Geometry of one link. link 0 is the pedestal in the base frame B; link i = 1..6 is in Li.
struct LinkGeometry {
  int link = 0;
  std::string name;
  std::vector<ConvexPolyhedron> parts;  ///< the link is the union of its convex parts
};

/// A box of half extents h centred at X_FC (box frame C in frame F).
ConvexPolyhedron make_box(const std::string& name, const geometry::Vector3& half_extents_m,
                          const geometry::Pose& X_FC = geometry::Pose::Identity());

/// A right prism over a convex polygon given counter-clockwise in the xy-plane of frame P (points
/// (x, y) [m]), from z = z_min to z = z_max along P's z, placed by X_FP.
/// @throws std::invalid_argument if fewer than 3 points, z_min >= z_max, or not convex CCW.
ConvexPolyhedron make_prism(const std::string& name, const std::vector<Eigen::Vector2d>& polygon,
                            double z_min_m, double z_max_m,
                            const geometry::Pose& X_FP = geometry::Pose::Identity());

/// Convex hull (counter-clockwise, collinear points dropped) of 2-D points.
std::vector<Eigen::Vector2d> convex_hull_2d(std::vector<Eigen::Vector2d> points);

/// Regular n-gon of circumradius r centred at c, counter-clockwise.
std::vector<Eigen::Vector2d> regular_polygon(const Eigen::Vector2d& centre, double radius_m,
                                             int sides);

/// The polyhedron with every vertex mapped by X_GF (geometry expressed in F re-expressed in G).
ConvexPolyhedron transformed(const ConvexPolyhedron& polyhedron, const geometry::Pose& X_GF);

/// True when p lies inside (or within tolerance of) every face plane.
bool contains(const ConvexPolyhedron& polyhedron, const geometry::Vector3& p,
              double tolerance_m = 1e-12);

/// Geometry of the pedestal (link 0) and links 1..6 of a PUMA-structured model, 7 entries in
/// link order. Precondition: check_ik_structure(model) is "" (the layout follows that structure).
std::vector<LinkGeometry> puma_link_geometry(const RobotModel& model);

/// Dimensions of the parallel-jaw gripper, in the flange frame 6 (fingers close along y6,
/// approach along z6).
struct GripperParams {
  /// Frame 6 origin to the palm's back face. The default is the PUMA 560 wrist-centre-to-flange
  /// distance, right for the shipped model whose frame 6 sits at the wrist centre (d6 = 0).
  double palm_offset_m = 0.05625;
  double palm_thickness_m = 0.025;
  double palm_width_x_m = 0.06;
  double finger_length_m = 0.07;     ///< along z6, from the palm's front face
  double finger_thickness_m = 0.012; ///< along y6
  double finger_width_m = 0.02;      ///< along x6
  double max_opening_m = 0.08;       ///< the widest the fingers open (finger pads' gap)
  double start_opening_m = 0.06;     ///< the gap at the start and after a release (both sites)
};

struct GripperGeometry {
  double opening_m = 0.0;  ///< gap between the finger pads (inner faces)
  ConvexPolyhedron palm;
  ConvexPolyhedron finger_left;   ///< on +y6
  ConvexPolyhedron finger_right;  ///< on -y6
  /// Grasp frame G in the flange frame: between the pads at mid finger length, axes of frame 6.
  /// A natural tool transform X_6T for grasping.
  geometry::Pose X_6G = geometry::Pose::Identity();
  /// Fingertip frame: between the finger tips (z at the tips), axes of frame 6.
  geometry::Pose X_6Tip = geometry::Pose::Identity();
};

/// The gripper opened to `opening_m`, in the flange frame.
/// @throws std::invalid_argument naming the value when opening_m is outside [0, max_opening_m].
GripperGeometry parallel_jaw_gripper(double opening_m, const GripperParams& params = {});

}  // namespace teleprog::robot
