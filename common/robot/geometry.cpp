#include "common/robot/geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teleprog::robot {
namespace {

using geometry::Matrix3;
using geometry::Pose;
using geometry::Vector3;
using Vector2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSides = 12;  // facets of the round parts
// Distance from the PUMA 560 wrist centre to its tool mounting flange [m] (the DH model puts
// frame 6 at the wrist centre, d6 = 0).
constexpr double kWristCentreToFlange = 0.05625;

double cross2(const Vector2& a, const Vector2& b) { return a.x() * b.y() - a.y() * b.x(); }

// A frame P in F whose axes are the given columns (right-handed).
Pose axes(const Vector3& x_P, const Vector3& y_P, const Vector3& z_P,
          const Vector3& origin = Vector3::Zero()) {
  Matrix3 R;
  R.col(0) = x_P;
  R.col(1) = y_P;
  R.col(2) = z_P;
  return geometry::make_pose(R, origin);
}

Pose translation(double x, double y, double z) {
  return geometry::make_pose(Matrix3::Identity(), Vector3(x, y, z));
}

}  // namespace

std::vector<Vector2> convex_hull_2d(std::vector<Vector2> points) {
  std::sort(points.begin(), points.end(), [](const Vector2& a, const Vector2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (points.size() < 3) return points;
  std::vector<Vector2> hull(2 * points.size());
  std::size_t k = 0;
  for (const auto& p : points) {  // lower hull
    while (k >= 2 && cross2(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0) --k;
    hull[k++] = p;
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = points.size() - 1; i-- > 0;) {  // upper hull
    const auto& p = points[i];
    while (k >= lower && cross2(hull[k - 1] - hull[k - 2], p - hull[k - 2]) <= 0) --k;
    hull[k++] = p;
  }
  hull.resize(k - 1);
  return hull;
}

std::vector<Vector2> regular_polygon(const Vector2& centre, double radius_m, int sides) {
  std::vector<Vector2> polygon;
  for (int i = 0; i < sides; ++i) {
    const double angle = 2.0 * kPi * i / sides;
    polygon.emplace_back(centre + radius_m * Vector2(std::cos(angle), std::sin(angle)));
  }
  return polygon;
}

ConvexPolyhedron make_prism(const std::string& name, const std::vector<Vector2>& polygon,
                            double z_min_m, double z_max_m, const Pose& X_FP) {
  const std::size_t n = polygon.size();
  if (n < 3) throw std::invalid_argument("make_prism '" + name + "': fewer than 3 points");
  if (!(z_min_m < z_max_m)) {
    throw std::invalid_argument("make_prism '" + name + "': z_min " + std::to_string(z_min_m) +
                                " is not below z_max " + std::to_string(z_max_m));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[(i + 1) % n];
    const Vector2& c = polygon[(i + 2) % n];
    if (cross2(b - a, c - b) <= 0) {
      throw std::invalid_argument("make_prism '" + name +
                                  "': polygon is not strictly convex counter-clockwise at point " +
                                  std::to_string((i + 1) % n));
    }
  }
  ConvexPolyhedron prism;
  prism.name = name;
  for (double z : {z_min_m, z_max_m}) {
    for (const auto& p : polygon) prism.vertices.push_back(X_FP * Vector3(p.x(), p.y(), z));
  }
  const int m = static_cast<int>(n);
  std::vector<int> bottom, top;
  for (int i = m - 1; i >= 0; --i) bottom.push_back(i);
  for (int i = 0; i < m; ++i) top.push_back(m + i);
  prism.faces.push_back(bottom);
  prism.faces.push_back(top);
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % m;
    prism.faces.push_back({i, j, m + j, m + i});
  }
  return prism;
}

ConvexPolyhedron make_box(const std::string& name, const Vector3& half_extents_m,
                          const Pose& X_FC) {
  const double hx = half_extents_m.x(), hy = half_extents_m.y();
  const std::vector<Vector2> rectangle = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  return make_prism(name, rectangle, -half_extents_m.z(), half_extents_m.z(), X_FC);
}

ConvexPolyhedron transformed(const ConvexPolyhedron& polyhedron, const Pose& X_GF) {
  ConvexPolyhedron result = polyhedron;
  for (auto& v : result.vertices) v = X_GF * v;
  return result;
}

bool contains(const ConvexPolyhedron& polyhedron, const Vector3& p, double tolerance_m) {
  for (const auto& face : polyhedron.faces) {
    // Newell normal of the face (outward for counter-clockwise faces).
    Vector3 normal = Vector3::Zero();
    for (std::size_t i = 0; i < face.size(); ++i) {
      const Vector3& a = polyhedron.vertices[static_cast<std::size_t>(face[i])];
      const Vector3& b = polyhedron.vertices[static_cast<std::size_t>(face[(i + 1) % face.size()])];
      normal += a.cross(b);
    }
    normal.normalize();
    const Vector3& origin = polyhedron.vertices[static_cast<std::size_t>(face[0])];
    if (normal.dot(p - origin) > tolerance_m) return false;
  }
  return true;
}

std::vector<LinkGeometry> puma_link_geometry(const RobotModel& model) {
  const auto& dh = model.dh;
  const double d1 = dh[0].d_m;
  const double a2 = dh[1].a_m;
  const double shoulder_offset = dh[1].d_m + dh[2].d_m;
  const double d3 = dh[2].d_m;
  const double a3 = dh[2].a_m;
  const double d4 = dh[3].d_m;
  const double flange_face = std::max(0.0, kWristCentreToFlange - dh[5].d_m);
  const Vector2 origin2(0.0, 0.0);
  // Upper arm beside the forearm, on the far side of the shoulder offset (as the link 2 centre of
  // mass z = 0.2275 m in the PUMA data suggests).
  const double upper_arm_z_min = d3 + 0.065, upper_arm_z_max = d3 + 0.145;

  std::vector<LinkGeometry> links(7);
  for (int i = 0; i < 7; ++i) links[static_cast<std::size_t>(i)].link = i;

  // Link 0, pedestal, in B: column up to 0.25 m below the shoulder. The column (pedestal and
  // trunk) is slim enough that the forearm, hanging beside it at the shoulder offset d3, clears
  // it: column radius + forearm radius (and elbow hub half-length) < d3, as on the real arm.
  const double trunk_drop = std::min(0.25, d1);
  const double column_radius = std::clamp(d3 - 0.065, 0.03, 0.12);
  links[0].name = "pedestal";
  if (d1 - trunk_drop > 0.01) {
    links[0].parts.push_back(
        make_prism("pedestal", regular_polygon(origin2, column_radius, kSides), 0.0, d1 - trunk_drop));
  }

  // Link 1 in L1 (x1 forward, y1 = z0 up, z1 = joint 2 axis): trunk column about y1 and the
  // shoulder hub about z1 reaching out to the upper arm.
  links[1].name = "trunk";
  const Pose X_1trunk = axes(Vector3::UnitZ(), Vector3::UnitX(), Vector3::UnitY());
  links[1].parts.push_back(
      make_prism("trunk", regular_polygon(origin2, column_radius, kSides), -trunk_drop, 0.10, X_1trunk));
  links[1].parts.push_back(make_prism("shoulder_hub", regular_polygon(origin2, 0.10, kSides),
                                      -0.12, shoulder_offset + 0.06));

  // Link 2 in L2 (origin on the joint 3 axis, x2 from shoulder to elbow): tapered upper arm.
  links[2].name = "upper_arm";
  std::vector<Vector2> upper_arm = regular_polygon(Vector2(-a2, 0.0), 0.09, kSides);
  for (const auto& p : regular_polygon(origin2, 0.075, kSides)) upper_arm.push_back(p);
  links[2].parts.push_back(make_prism("upper_arm", convex_hull_2d(upper_arm), upper_arm_z_min,
                                      upper_arm_z_max));

  // Link 3 in L3 (z3 along the forearm to the wrist, joint 3 axis = -y3 through (-a3, 0, 0)):
  // elbow hub about y3 and the forearm along z3, ending short of the wrist.
  links[3].name = "forearm";
  const Pose X_3hub = axes(Vector3::UnitZ(), Vector3::UnitX(), Vector3::UnitY());
  links[3].parts.push_back(make_prism("elbow_hub", regular_polygon(Vector2(0.0, -a3), 0.08, kSides),
                                      -0.055, 0.055, X_3hub));
  links[3].parts.push_back(
      make_prism("forearm", regular_polygon(origin2, 0.06, kSides), -0.06, d4 - 0.10));

  // Link 4 in L4 (origin at the wrist centre, y4 = forearm axis, z4 = joint 5 axis): wrist
  // housing on the forearm axis and the fork carrying joint 5.
  links[4].name = "wrist_housing";
  const Pose X_4housing = axes(Vector3::UnitZ(), Vector3::UnitX(), Vector3::UnitY());
  links[4].parts.push_back(make_prism("wrist_housing", regular_polygon(origin2, 0.055, kSides),
                                      -0.10, -0.035, X_4housing));
  links[4].parts.push_back(
      make_box("fork_plus_z", Vector3(0.03, 0.035, 0.0075), translation(0.0, -0.005, 0.0525)));
  links[4].parts.push_back(
      make_box("fork_minus_z", Vector3(0.03, 0.035, 0.0075), translation(0.0, -0.005, -0.0525)));

  // Link 5 in L5 (origin at the wrist centre, joint 5 axis = -y5, z5 = joint 6 axis): hub on
  // the joint 5 axis and the nose carrying the flange bearing.
  links[5].name = "wrist_hub";
  const Pose X_5hub = axes(Vector3::UnitZ(), Vector3::UnitX(), Vector3::UnitY());
  links[5].parts.push_back(make_prism("wrist_hub", regular_polygon(origin2, 0.04, kSides), -0.045,
                                      0.045, X_5hub));
  if (flange_face - 0.012 > 0.0) {
    links[5].parts.push_back(
        make_prism("nose", regular_polygon(origin2, 0.035, kSides), 0.0, flange_face - 0.012));
  }

  // Link 6 in L6: the rotating flange disc.
  links[6].name = "flange";
  links[6].parts.push_back(make_prism("flange", regular_polygon(origin2, 0.04, kSides),
                                      flange_face - 0.012, flange_face));
  return links;
}

GripperGeometry parallel_jaw_gripper(double opening_m, const GripperParams& params) {
  if (!(opening_m >= 0.0 && opening_m <= params.max_opening_m)) {
    throw std::invalid_argument("gripper opening " + std::to_string(opening_m) +
                                " m outside [0, " + std::to_string(params.max_opening_m) + "] m");
  }
  GripperGeometry gripper;
  gripper.opening_m = opening_m;
  const double palm_back = params.palm_offset_m;
  const double palm_front = palm_back + params.palm_thickness_m;
  const double palm_half_y = params.max_opening_m / 2.0 + params.finger_thickness_m;
  gripper.palm = make_box(
      "palm", Vector3(params.palm_width_x_m / 2.0, palm_half_y, params.palm_thickness_m / 2.0),
      translation(0.0, 0.0, (palm_back + palm_front) / 2.0));
  const Vector3 finger_half(params.finger_width_m / 2.0, params.finger_thickness_m / 2.0,
                            params.finger_length_m / 2.0);
  const double finger_y = opening_m / 2.0 + params.finger_thickness_m / 2.0;
  const double finger_z = palm_front + params.finger_length_m / 2.0;
  gripper.finger_left = make_box("finger_left", finger_half, translation(0.0, finger_y, finger_z));
  gripper.finger_right =
      make_box("finger_right", finger_half, translation(0.0, -finger_y, finger_z));
  gripper.X_6G = translation(0.0, 0.0, finger_z);
  gripper.X_6Tip = translation(0.0, 0.0, palm_front + params.finger_length_m);
  return gripper;
}

}  // namespace teleprog::robot
