#include "operator_station/trajectory/trajectory_filter.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace teleprog::trajectory {
namespace {

using geometry::Vector3;

// Closest point to q on the segment [a, b] restricted to the masked components; returns the
// squared masked distance.
double masked_segment_distance_sq(const Vector3& a, const Vector3& b, const Vector3& q,
                                  const bool* mask) {
  Vector3 m(mask[0] ? 1.0 : 0.0, mask[1] ? 1.0 : 0.0, mask[2] ? 1.0 : 0.0);
  const Vector3 ab = (b - a).cwiseProduct(m);
  const Vector3 aq = (q - a).cwiseProduct(m);
  const double len_sq = ab.squaredNorm();
  const double s = len_sq > 0 ? std::clamp(aq.dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  return (aq - s * ab).squaredNorm();
}

bool is_finite(const GeneralizedPosition& p) { return p.t.allFinite() && p.r.allFinite(); }

}  // namespace

void validate(const TunnelParams& params) {
  if (!std::isfinite(params.eps_t_m) || params.eps_t_m <= 0) {
    throw std::invalid_argument("trajectory filter: eps_t_m must be > 0, got " +
                                std::to_string(params.eps_t_m));
  }
  if (!std::isfinite(params.eps_r_rad) || params.eps_r_rad <= 0) {
    throw std::invalid_argument("trajectory filter: eps_r_rad must be > 0, got " +
                                std::to_string(params.eps_r_rad));
  }
}

double closeness(const GeneralizedPosition& a, const GeneralizedPosition& b,
                 const GeneralizedPosition& q, const TunnelParams& params) {
  const double dt = std::sqrt(masked_segment_distance_sq(a.t, b.t, q.t, &params.free_dof[0]));
  const double dr = std::sqrt(masked_segment_distance_sq(a.r, b.r, q.r, &params.free_dof[3]));
  return std::max(dt / params.eps_t_m, dr / params.eps_r_rad);
}

std::vector<std::size_t> filter(const std::vector<GeneralizedPosition>& samples,
                                const TunnelParams& params) {
  validate(params);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!is_finite(samples[i])) {
      throw std::invalid_argument("trajectory filter: sample " + std::to_string(i) + " is not finite");
    }
  }
  if (samples.size() <= 2) {
    std::vector<std::size_t> all(samples.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    return all;
  }
  std::vector<std::size_t> kept{0};
  // Depth-first over segments, left part first, so `kept` grows in increasing order.
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, samples.size() - 1}};
  while (!todo.empty()) {
    const auto [i1, i2] = todo.back();
    todo.pop_back();
    std::size_t cut = 0;
    if (params.subdivision == Subdivision::kBinary) {
      for (std::size_t i = i1 + 1; i < i2; ++i) {
        if (closeness(samples[i1], samples[i2], samples[i], params) >= 1.0) {
          cut = std::max((i1 + i2) / 2, i);
          break;
        }
      }
    } else {
      double worst = 1.0;
      for (std::size_t i = i1 + 1; i < i2; ++i) {
        const double c = closeness(samples[i1], samples[i2], samples[i], params);
        if (c >= worst) {
          worst = c;
          cut = i;
        }
      }
    }
    if (cut == 0) {
      kept.push_back(i2);
    } else {
      todo.emplace_back(cut, i2);  // right part handled after the left one
      todo.emplace_back(i1, cut);
    }
  }
  return kept;
}

std::vector<GeneralizedPosition> to_generalized(const std::vector<geometry::Pose>& X_RE) {
  std::vector<GeneralizedPosition> out;
  out.reserve(X_RE.size());
  if (X_RE.empty()) return out;
  const geometry::Matrix3 R_R0 = X_RE.front().linear();
  for (const auto& X : X_RE) {
    out.push_back({X.translation(), rotation_vector(R_R0.transpose() * X.linear())});
  }
  return out;
}

}  // namespace teleprog::trajectory
