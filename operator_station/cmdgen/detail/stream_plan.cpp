#include "operator_station/cmdgen/detail/stream_plan.h"

#include "operator_station/cmdgen/commands.h"

#include <algorithm>
#include <stdexcept>

namespace teleprog::cmdgen::detail {
namespace {

bool contains(const std::vector<ContactKey>& sorted, const ContactKey& k) {
  return std::binary_search(sorted.begin(), sorted.end(), k);
}

bool same_pair(const Contact& a, const Contact& b) {
  return a.f1.object == b.f1.object && a.f2.object == b.f2.object;
}

bool has_key(const std::vector<Contact>& contacts, const Contact& c) {
  return std::any_of(contacts.begin(), contacts.end(),
                     [&](const Contact& o) { return key_of(o) == key_of(c); });
}

// The stream tilts a face/face contact onto an edge or vertex of the same pair (the face is
// no longer in contact at the end).
bool is_tilt_off(const std::vector<Contact>& start, const Contact& landing,
                 const std::vector<Contact>& end) {
  if (landing.type == world::ContactType::face_face) return false;
  const auto face_of_pair = [&](const Contact& c) {
    return same_pair(c, landing) && c.type == world::ContactType::face_face;
  };
  return std::any_of(start.begin(), start.end(), face_of_pair) &&
         std::none_of(end.begin(), end.end(), face_of_pair);
}

// First contact of `contacts` whose key is not in `old_keys` (by key order: deterministic).
const Contact* first_added(const std::vector<Contact>& contacts,
                           const std::vector<ContactKey>& old_keys) {
  const Contact* best = nullptr;
  for (const auto& c : contacts) {
    if (contains(old_keys, key_of(c))) continue;
    if (!best || key_of(c) < key_of(*best)) best = &c;
  }
  return best;
}

// Tilting out of a face/face contact onto one of its edges or corners (§5.7, Figure 5-d/e):
// the new contact lies in the old face, so the stream is the start of a pivot about it. Its
// frame, compliance and carried rotation are the new contact's (about the old face's centroid
// the remote would press half the face into the surface), and nothing lands: no guard.
void resolve_tilt_off(StreamPlan& p, const std::vector<Contact>& end_contacts) {
  if (p.kind != MotionKind::kPivot || !p.landing ||
      !is_tilt_off(p.contacts, *p.landing, end_contacts))
    return;
  // The pair's face contact becomes the new edge (or vertex) contact; other contacts stay.
  std::vector<Contact> tilted;
  for (const Contact& c : p.contacts) {
    if (!(same_pair(c, *p.landing) && c.type == world::ContactType::face_face)) tilted.push_back(c);
  }
  tilted.push_back(*p.landing);
  p.contacts = std::move(tilted);
  p.landing = nullptr;
  p.transition = Transition::kNone;
}

// §8.4.2 / App. C: the lever from the pivot point to where the reaction of the landing contact
// jumps. Type change (vertex/face -> edge/face, edge/face -> face/face): the landing feature
// contains the pivot point and its far end is twice as far as its centroid (the torque jumps by
// f * l). A separate new contact: its own contact point.
Vector3 pivot_lever(const StreamPlan& p, const std::vector<Contact>& end_contacts) {
  const Contact* prim = p.primary_contact();
  if (p.kind != MotionKind::kPivot || !p.landing || !prim) return Vector3::Zero();
  const Vector3 n = p.landing->n_B.normalized();
  const Vector3 d = p.landing->p_B - prim->p_B;
  return has_key(end_contacts, *prim) ? d : Vector3(2.0 * (d - d.dot(n) * n));
}

// The task frame, selection and preload of the stream (computed on the state sample, as the
// remote will build it).
void set_up_task(StreamPlan& p, const Sample& state, const std::optional<ContactKey>& last_primary,
                 const Matrix3& R_BW, const GeneratorConfig& config) {
  const bool pivoting = p.kind == MotionKind::kPivot;
  if (p.kind == MotionKind::kSlide || pivoting || p.kind == MotionKind::kContactMove) {
    std::optional<Vector3> hint;
    if (pivoting && p.lever_B.norm() > 1e-9) hint = p.lever_B;  // n_y along the lever (§8.4.2)
    p.frame = task_frame(p.contacts, pivoting, R_BW, hint, last_primary);
    if (p.kind == MotionKind::kContactMove) return;
    p.compliance = compliance(p.contacts, p.primary, p.frame, pivoting, config.secondary_min);
    for (std::size_t i = 0; i < 6; ++i) {
      const double coef = p.compliance.preload_coef[i];
      if (coef != 0.0) p.preload[i] = build::scalar(coef, pivoting ? kFStick : kFSlide);
    }
  } else if (p.kind == MotionKind::kPush) {
    try {
      p.frame = pushing_frame(state.push->p_B, state.push->n_p_B, p.primary_contact()->n_B);
    } catch (const std::invalid_argument&) {
      p.frame = contact_task_frame(*p.primary_contact(), R_BW);  // degenerate: the support's
    }
    p.preload[0] = build::scalar(1.0, kFPush);  // B.2: preload on a P axis pushes
  }
}

}  // namespace

std::vector<ContactKey> keys_of(const std::vector<Contact>& contacts) {
  std::vector<ContactKey> keys;
  keys.reserve(contacts.size());
  for (const auto& c : contacts) keys.push_back(key_of(c));
  std::sort(keys.begin(), keys.end());
  return keys;
}

StreamPlan plan_stream(const std::vector<Sample>& samples, std::size_t state,
                       const std::vector<ContactKey>& open_keys, Transition transition,
                       const std::optional<ContactKey>& last_primary, const Matrix3& R_BW,
                       const GeneratorConfig& config) {
  const Sample& st = samples[state];
  const Sample& last = samples.back();
  // The contact geometry at the start of the stream: the shared first sample when it is in the
  // same contact state (the frame is where the motion starts), else the state sample.
  const std::vector<Contact>& start_contacts =
      keys_of(samples.front().contacts) == open_keys ? samples.front().contacts : st.contacts;
  StreamPlan p;
  p.mode = st.mode;
  p.kind = motion_kind(st.mode, !start_contacts.empty());
  if (p.kind == MotionKind::kNone) return p;
  p.transition = transition;
  p.contacts = start_contacts;
  if (transition == Transition::kInto) {
    p.landing = first_added(last.contacts, open_keys);
    if (!p.landing) throw std::logic_error("cmdgen: a stream into a contact adds no contact");
  }
  resolve_tilt_off(p, last.contacts);
  p.primary = primary_contact(p.contacts, p.kind == MotionKind::kPivot, R_BW, last_primary);
  p.lever_B = pivot_lever(p, last.contacts);
  set_up_task(p, st, last_primary, R_BW, config);
  p.guard = end_guard(p.kind, p.transition);
  p.dof = filtered_dof(p.kind, p.mode, p.force());
  return p;
}

std::vector<std::size_t> kept_samples(const std::vector<Sample>& samples, const StreamPlan& plan,
                                      const GeneratorConfig& config) {
  if (std::none_of(plan.dof.begin(), plan.dof.end(), [](bool b) { return b; })) return {};
  trajectory::TunnelParams tunnel;
  tunnel.eps_t_m = config.tunnel_eps_t_m;
  tunnel.eps_r_rad = config.tunnel_eps_r_rad;
  tunnel.free_dof = plan.dof;
  tunnel.subdivision = config.subdivision;
  const Pose X_BT =
      plan.kind == MotionKind::kFreeMove ? samples.front().X_BE : plan.frame.X_BT();
  const Pose X_TB = X_BT.inverse();
  const Matrix3 R_TE0 = (X_TB * samples.front().X_BE).linear();
  std::vector<trajectory::GeneralizedPosition> gp(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Pose X_TE = X_TB * samples[i].X_BE;
    gp[i].t = X_TE.translation();
    gp[i].r = trajectory::rotation_vector(X_TE.linear() * R_TE0.transpose());
  }
  return trajectory::filter(gp, tunnel);
}

}  // namespace teleprog::cmdgen::detail
