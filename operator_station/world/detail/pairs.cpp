#include "operator_station/world/detail/pairs.h"

#include <stdexcept>
#include <utility>

namespace teleprog::world::detail {

namespace {

void add_pair(const WorldModel& model, const std::vector<BodyPlacement>& placement, int a, int b,
              bool wanted, std::vector<MonitoredPair>& out) {
  const FrameId fa = placement[static_cast<std::size_t>(a)].frame;
  const FrameId fb = placement[static_cast<std::size_t>(b)].frame;
  const bool am = fa != kEnvironment, bm = fb != kEnvironment;
  if (!am && !bm) return;                           // two environment bodies: nothing moves them
  if (am && bm && (wanted || fa == fb)) return;     // see World::set_monitoring
  if (!am) std::swap(a, b);
  for (const auto& u : out) {
    if ((u.moving_body == a && u.env_body == b) || (u.moving_body == b && u.env_body == a)) return;
  }
  for (int pa : model.body(a).pieces) {
    for (int pb : model.body(b).pieces) {
      MonitoredPair u;
      u.moving_body = a;
      u.env_body = b;
      u.moving_shape = pa;
      u.env_shape = pb;
      u.wanted = wanted;
      out.push_back(u);
    }
  }
}

void add_listed(const WorldModel& model, const std::vector<BodyPlacement>& placement,
                const std::vector<NamePair>& list, bool wanted, std::vector<MonitoredPair>& out) {
  for (const auto& p : list) {
    const int a = model.find_body(p.first), b = model.find_body(p.second);
    if (a < 0 || b < 0) {
      throw std::invalid_argument("unknown object '" + (a < 0 ? p.first : p.second) + "' in the " +
                                  (wanted ? "wanted" : "unwanted") + " collision list");
    }
    add_pair(model, placement, a, b, wanted, out);
  }
}

}  // namespace

void build_pairs(const WorldModel& model, const std::vector<BodyPlacement>& placement,
                 const Monitoring& lists, int held_body, std::vector<MonitoredPair>& out) {
  out.clear();
  if (lists.explicit_lists) {
    add_listed(model, placement, lists.unwanted, false, out);
    add_listed(model, placement, lists.wanted, true, out);
    return;
  }
  const int n = static_cast<int>(placement.size());
  for (int m = 0; m < n; ++m) {
    if (placement[static_cast<std::size_t>(m)].frame == kEnvironment) continue;
    for (int e = 0; e < n; ++e) {
      if (placement[static_cast<std::size_t>(e)].frame != kEnvironment) continue;
      add_pair(model, placement, m, e, m == held_body, out);
    }
  }
}

}  // namespace teleprog::world::detail
