#pragma once
// A scripted slide-and-pivot task as the station's world would record it at the master's
// Cartesian rate (seed §10.1: 30 Hz): a held block approaches the table with one vertex down
// (vertex/face contact), is slid 0.1 m along the table, pivoted 0.3 rad about the vertex until
// its edge (l = 0.04 m) lands (vertex/face -> edge/face, §8.4.2) and lifted off.
// Operator noise (seeded) is added on the DOF the §6 filters leave free.

#include "operator_station/cmdgen/command_generator.h"

#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <vector>

namespace teleprog::cmdgen::testing {

struct ScriptedTask {
  std::vector<Sample> samples;
  double duration_s = 0.0;
  double edge_length_m = 0.04;
  double pivot_rad = 0.3;
  double slide_m = 0.1;
};

/// Minimum-jerk profile s(u), u in [0, 1].
inline double min_jerk(double u) { return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u); }

inline Matrix3 rot_x(double a) { return Eigen::AngleAxisd(a, Vector3::UnitX()).toRotationMatrix(); }

inline Contact vertex_face(const Vector3& p_B) {
  Contact c;
  c.f1 = {1, world::FeatureType::vertex, 0, world::Convexity::convex};
  c.f2 = {0, world::FeatureType::face, 4, world::Convexity::convex};
  c.type = world::ContactType::vertex_face;
  c.p_B = p_B;
  c.n_B = Vector3::UnitZ();
  c.e_B = Vector3::Zero();
  return c;
}

inline Contact edge_face(const Vector3& mid_B, const Vector3& e_B) {
  Contact c;
  c.f1 = {1, world::FeatureType::edge, 0, world::Convexity::convex};
  c.f2 = {0, world::FeatureType::face, 4, world::Convexity::convex};
  c.type = world::ContactType::edge_face;
  c.p_B = mid_B;
  c.n_B = Vector3::UnitZ();
  c.e_B = e_B;
  return c;
}

/// The scripted history (t from 0, `rate_hz` samples per second).
inline ScriptedTask slide_and_pivot_history(unsigned seed = 7, double rate_hz = 30.0,
                                            double noise_m = 3e-4, double noise_rad = 2e-3) {
  ScriptedTask task;
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double l = task.edge_length_m;
  const double theta = task.pivot_rad;
  // Wrist relative to the contact vertex V with the edge flat along +y (the landed state).
  const Vector3 p_VE_flat(0.0, l / 2, 0.12);
  const Matrix3 R_tilt = rot_x(theta);  // the edge V -> V2 rises by theta about x
  const double dt = 1.0 / rate_hz;
  double t = 0.0;
  auto pose = [](const Matrix3& R, const Vector3& p) { return geometry::make_pose(R, p); };
  auto add = [&](const Pose& X, MotionMode mode, std::vector<Contact> contacts) {
    Sample s;
    s.t_s = t;
    s.X_BE = X;
    s.mode = mode;
    s.contacts = std::move(contacts);
    task.samples.push_back(std::move(s));
    t += dt;
  };
  auto steps = [&](double seconds) { return static_cast<int>(std::lround(seconds * rate_hz)); };
  auto noisy_rotation = [&](double sigma) {
    const Vector3 w(sigma * n01(rng), sigma * n01(rng), sigma * n01(rng));
    return Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? Vector3(w.normalized()) : Vector3::UnitX())
        .toRotationMatrix();
  };

  // 1. Approach in free space (3 s): V from above and aside down onto the table (z = 0).
  const Vector3 V_start(0.25, -0.05, 0.15), V_contact(0.30, 0.0, 0.0);
  const int n_approach = steps(3.0);
  for (int i = 0; i <= n_approach; ++i) {
    const double s = min_jerk(static_cast<double>(i) / n_approach);
    const bool last = i == n_approach;
    Vector3 V = V_start + s * (V_contact - V_start);
    Matrix3 R = R_tilt;
    if (!last && i > 0) {
      V += noise_m * Vector3(n01(rng), n01(rng), n01(rng));
      V.z() = std::max(V.z(), 1e-4);
      R = noisy_rotation(noise_rad) * R;
    }
    // The contact appears at the last step; the mode controller enters freeze (§6.3.5).
    add(pose(R, V + R * p_VE_flat), last ? MotionMode::kFreeze : MotionMode::kFree,
        last ? std::vector<Contact>{vertex_face(V)} : std::vector<Contact>{});
  }
  // 2. Freeze for 0.5 s.
  for (int i = 0; i < steps(0.5); ++i)
    add(pose(R_tilt, V_contact + R_tilt * p_VE_flat), MotionMode::kFreeze, {vertex_face(V_contact)});
  // 3. Slide 0.1 m along +x in 4 s (noise only in the contact plane: §6.3.6 removes the rest).
  const int n_slide = steps(4.0);
  Vector3 V = V_contact;
  for (int i = 1; i <= n_slide; ++i) {
    const double s = min_jerk(static_cast<double>(i) / n_slide);
    V = V_contact + Vector3(task.slide_m * s, 0.0, 0.0);
    if (i < n_slide) V.y() += noise_m * n01(rng);
    add(pose(R_tilt, V + R_tilt * p_VE_flat), MotionMode::kSlide, {vertex_face(V)});
  }
  // 4. Pivot about V through theta in 3 s until the edge lands (edge/face at the last step).
  const Vector3 V_pivot = V;
  const int n_pivot = steps(3.0);
  for (int i = 1; i <= n_pivot; ++i) {
    const double phi = theta * min_jerk(static_cast<double>(i) / n_pivot);
    const Matrix3 R = rot_x(-phi) * R_tilt;
    const bool last = i == n_pivot;
    add(pose(R, V_pivot + R * p_VE_flat), last ? MotionMode::kFreeze : MotionMode::kPivot,
        last ? std::vector<Contact>{edge_face(V_pivot + Vector3(0, l / 2, 0), Vector3::UnitY())}
             : std::vector<Contact>{vertex_face(V_pivot)});
  }
  const Matrix3 R_flat = rot_x(-theta) * R_tilt;
  for (int i = 0; i < steps(0.5); ++i)
    add(pose(R_flat, V_pivot + R_flat * p_VE_flat), MotionMode::kFreeze,
        {edge_face(V_pivot + Vector3(0, l / 2, 0), Vector3::UnitY())});
  // 5. Leave: lift 0.1 m and back 0.03 m in 2 s.
  const int n_leave = steps(2.0);
  const Vector3 E_flat = V_pivot + R_flat * p_VE_flat;
  for (int i = 1; i <= n_leave; ++i) {
    const double s = min_jerk(static_cast<double>(i) / n_leave);
    Vector3 p = E_flat + s * Vector3(0.0, -0.03, 0.1);
    Matrix3 R = R_flat;
    if (i < n_leave) {
      p += noise_m * Vector3(n01(rng), n01(rng), n01(rng));
      R = noisy_rotation(noise_rad) * R;
    }
    add(pose(R, p), MotionMode::kFree, {});
  }
  task.duration_s = task.samples.back().t_s - task.samples.front().t_s;
  return task;
}

}  // namespace teleprog::cmdgen::testing
