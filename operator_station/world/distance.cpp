#include "operator_station/world/distance.h"

#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/distance.h>

#include <stdexcept>

namespace teleprog::world {

struct DistanceEngine::Impl {
  struct Entry {
    std::shared_ptr<Polyhedron> shape;
    std::shared_ptr<fcl::Convex<double>> fcl_shape;
  };
  std::vector<Entry> entries;
  fcl::DistanceRequest<double> request;
};

namespace {

std::shared_ptr<fcl::Convex<double>> make_fcl_convex(const Polyhedron& P) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3<double>>>();
  for (const auto& v : P.vertices()) vertices->push_back(v);
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& f : P.faces()) {  // FCL 0.7 layout: [count, i0, i1, ...] per face
    faces->push_back(static_cast<int>(f.loop.size()));
    for (int i : f.loop) faces->push_back(i);
  }
  return std::make_shared<fcl::Convex<double>>(vertices, static_cast<int>(P.faces().size()), faces);
}

fcl::Transform3<double> to_fcl(const Pose& X) {
  fcl::Transform3<double> T = fcl::Transform3<double>::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

}  // namespace

DistanceEngine::DistanceEngine() : DistanceEngine(Options{}) {}

DistanceEngine::DistanceEngine(Options options)
    : impl_(std::make_unique<Impl>()), options_(options) {
  impl_->request.enable_nearest_points = true;
  impl_->request.enable_signed_distance = false;
  impl_->request.gjk_solver_type = fcl::GST_LIBCCD;
  impl_->request.distance_tolerance = options.fcl_distance_tolerance;
}

DistanceEngine::~DistanceEngine() = default;
DistanceEngine::DistanceEngine(DistanceEngine&&) noexcept = default;
DistanceEngine& DistanceEngine::operator=(DistanceEngine&&) noexcept = default;

int DistanceEngine::add_shape(const Polyhedron& piece) {
  if (!piece.is_convex()) throw std::invalid_argument("DistanceEngine: piece is not convex");
  Impl::Entry entry;
  entry.shape = std::make_shared<Polyhedron>(piece);
  entry.fcl_shape = make_fcl_convex(piece);
  entry.fcl_shape->computeLocalAABB();
  impl_->entries.push_back(std::move(entry));
  return static_cast<int>(impl_->entries.size()) - 1;
}

const Polyhedron& DistanceEngine::shape(int handle) const { return *impl_->entries.at(handle).shape; }
std::size_t DistanceEngine::shape_count() const { return impl_->entries.size(); }

double DistanceEngine::bare_fcl_distance(int a, const Pose& X_WA, int b, const Pose& X_WB,
                                         Vector3* p_A_W, Vector3* p_B_W) const {
  fcl::DistanceResult<double> result;
  fcl::distance(impl_->entries[a].fcl_shape.get(), to_fcl(X_WA), impl_->entries[b].fcl_shape.get(),
                to_fcl(X_WB), impl_->request, result);
  if (p_A_W) *p_A_W = result.nearest_points[0];
  if (p_B_W) *p_B_W = result.nearest_points[1];
  return result.min_distance;
}

PairDistance DistanceEngine::distance(int a, const Pose& X_WA, int b, const Pose& X_WB, GjkWarmStart* warm,
                                      double exact_below_m) const {
  ++stats_.calls;
  const Polyhedron& A = *impl_->entries[a].shape;
  const Polyhedron& B = *impl_->entries[b].shape;
  PairDistance out;
  if (options_.use_fcl) {
    Vector3 pa, pb;
    const double d = bare_fcl_distance(a, X_WA, b, X_WB, &pa, &pb);
    const Vector3 ab = pb - pa;
    const double ub = ab.norm();
    if (d > 0 && ub > 0 && std::isfinite(ub)) {
      int ia = warm ? warm->support_A : 0, ib = warm ? warm->support_B : 0;
      const Vector3 n = ab / ub;
      const double lb = support_lower_bound(A, X_WA, B, X_WB, n, &ia, &ib);
      if (warm) {  // also seeds our GJK (below, or at the next call) with FCL's direction
        warm->direction_W = ab;
        warm->support_A = ia;
        warm->support_B = ib;
        warm->valid = true;
      }
      const bool certified = ub - lb <= options_.certify_tolerance_m;
      // Not certified, but the caller needs no more than the certified bound: no refinement.
      if (certified || lb > exact_below_m) {
        out.distance_m = ub;
        out.lower_bound_m = lb;
        out.p_A_W = pa;
        out.p_B_W = pb;
        out.bound_only = !certified;
        if (!certified) ++stats_.bound_only;
        return out;
      }
    }
    out.refined = true;
    ++stats_.refined;
  }
  const GjkResult g = gjk_distance(A, X_WA, B, X_WB, warm, 1e-13, 1e-12);
  if (out.refined) stats_.refine_iterations += g.iterations;
  out.distance_m = g.distance_m;
  out.lower_bound_m = g.lower_bound_m;
  out.overlapping = g.overlapping;
  out.p_A_W = g.p_A_W;
  out.p_B_W = g.p_B_W;
  return out;
}

}  // namespace teleprog::world
