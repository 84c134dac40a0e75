#include "operator_station/filter/filter.h"

#include "common/geometry/rpy.h"

#include <algorithm>
#include <cmath>

namespace teleprog::filter {

const char* to_string(Mode m) {
  switch (m) {
    case Mode::free_general: return "free_general";
    case Mode::free_freeze_position: return "free_freeze_position";
    case Mode::free_freeze_orientation: return "free_freeze_orientation";
    case Mode::freeze: return "freeze";
    case Mode::slide: return "slide";
    case Mode::pivot: return "pivot";
    case Mode::push: return "push";
    case Mode::push_align: return "push_align";
  }
  return "?";
}

bool is_free(Mode m) {
  return m == Mode::free_general || m == Mode::free_freeze_position ||
         m == Mode::free_freeze_orientation;
}

const char* to_string(FilterEventKind k) {
  switch (k) {
    case FilterEventKind::contact_break_intended: return "contact_break_intended";
    case FilterEventKind::push_enter_request: return "push_enter_request";
    case FilterEventKind::push_exit_request: return "push_exit_request";
  }
  return "?";
}

Displacement to_world(const Displacement& delta_E, const Matrix3& R_WE) {
  // t_W = R_WE t_E; the rotation RPYtoM(r_E) acts in E, i.e. R_WE RPYtoM(r_E) R_WE^T in W.
  // A zero rotation stays exactly zero (MtoRPY of R^T R would leave rounding noise).
  return {R_WE * delta_E.t,
          delta_E.r.isZero(0.0) ? Vector3::Zero() : geometry::map_rpy(R_WE.transpose(), delta_E.r)};
}

Displacement to_end_effector(const Displacement& delta_W, const Matrix3& R_WE) {
  return {R_WE.transpose() * delta_W.t,
          delta_W.r.isZero(0.0) ? Vector3::Zero() : geometry::map_rpy(R_WE, delta_W.r)};
}

int support_constraint(const ConstraintSet& c, const Vector3& n_p_W) {
  int best = -1;
  double best_dot = 2.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i].type != world::ContactType::face_face) continue;
    const double d = c[i].n_W.normalized().dot(n_p_W.normalized());
    if (d < best_dot) best_dot = d, best = static_cast<int>(i);
  }
  return best;
}

namespace {

bool pushable(const FilterInput& in, int object) {
  return std::find(in.pushable_objects.begin(), in.pushable_objects.end(), object) !=
         in.pushable_objects.end();
}

// §6.4.1: a decisive push against a pushable object's face (a planar pushing contact).
void detect_push_request(const FilterInput& in, const Displacement& d_W, FilterOutput& out) {
  for (std::size_t i = 0; i < in.constraints.size(); ++i) {
    const Constraint& c = in.constraints[i];
    if (c.type != world::ContactType::face_face || !pushable(in, c.object2)) continue;
    if (-d_W.t.dot(c.n_W.normalized()) >= in.params.push_enter_m) {
      out.events.push_back({FilterEventKind::push_enter_request, static_cast<int>(i)});
    }
  }
}

}  // namespace

void filter_step(const FilterInput& in, FilterOutput& out) {
  out.events.clear();
  out.reason = "";
  out.status = FilterStatus::ok;
  out.filtered = Displacement{};
  out.filtered_W = Displacement{};
  const Matrix3 R_WE = in.X_WE.linear();
  if (!in.delta_E.t.allFinite() || !in.delta_E.r.allFinite() || !R_WE.allFinite()) {
    out.status = FilterStatus::invalid_input;
    return;
  }
  const Displacement d_W = to_world(in.delta_E, R_WE);
  const FilterParams& p = in.params;
  const ConstraintSet& c = in.constraints;
  Displacement f_W;
  switch (in.mode) {
    case Mode::free_general: f_W = free_general(d_W); break;
    case Mode::free_freeze_position: f_W = free_freeze_position(d_W); break;
    case Mode::free_freeze_orientation: f_W = free_freeze_orientation(d_W); break;
    case Mode::freeze:
      out.status = FilterStatus::frozen;
      detect_push_request(in, d_W, out);
      break;
    case Mode::slide:
      if (c.empty()) {
        out.status = FilterStatus::no_constraint;
        break;
      }
      if (c.size() == 1) {
        bool breaking = false;
        f_W = slide_single(d_W, c[0].n_W, p.surface_tension_m, &breaking);
        if (breaking) out.events.push_back({FilterEventKind::contact_break_intended, 0});
      } else {
        thread_local std::vector<char> breaking;
        f_W = slide_multi(d_W, c, p.surface_tension_m, p.zero_tolerance, &breaking);
        for (std::size_t i = 0; i < breaking.size(); ++i) {
          if (breaking[i]) {
            out.events.push_back({FilterEventKind::contact_break_intended, static_cast<int>(i)});
          }
        }
      }
      detect_push_request(in, d_W, out);
      break;
    case Mode::pivot: {
      bool ok = false;
      if (c.empty()) {
        out.status = FilterStatus::no_constraint;
      } else if (c.size() == 1) {
        f_W = pivot_single(d_W, c[0], p, &ok);
        if (!ok) out.status = FilterStatus::conditions_unmet, out.reason = "contact point at the wrist";
      } else {
        const char* why = "";
        f_W = pivot_two(d_W, c, p, &ok, &why);
        if (!ok) out.status = FilterStatus::conditions_unmet, out.reason = why;
      }
      break;
    }
    case Mode::push:
    case Mode::push_align: {
      if (!in.push.active) {
        out.status = FilterStatus::conditions_unmet;
        out.reason = "pushing has not been entered (decisive push against a pushable object)";
        break;
      }
      // A decisive pull away from the pushing contact ends pushing.
      if (d_W.t.dot(in.push.n_p_W.normalized()) >= p.push_exit_m) {
        out.events.push_back({FilterEventKind::push_exit_request, -1});
        out.status = FilterStatus::frozen;
        break;
      }
      const int s = support_constraint(c, in.push.n_p_W);
      if (s < 0) {
        out.status = FilterStatus::conditions_unmet;
        out.reason = "the pushed object has no face/face support contact";
        break;
      }
      bool ok = false;
      if (in.mode == Mode::push_align) {
        const char* why = "";
        f_W = pivot_two(d_W, c, p, &ok, &why);
        if (!ok) out.status = FilterStatus::conditions_unmet, out.reason = why;
        break;
      }
      const PushGeometry g{in.push.n_p_W, c[s].n_W, in.push.mu};
      if (c.size() == 1) {
        f_W = push_single(d_W, g, p, &ok);
      } else {
        thread_local ConstraintSet others;
        others.clear();
        for (std::size_t i = 0; i < c.size(); ++i) {
          if (static_cast<int>(i) != s) others.push_back(c[i]);
        }
        f_W = push_multi(d_W, g, others, p, &ok);
      }
      if (!ok) {
        out.status = FilterStatus::conditions_unmet;
        out.reason = "pushing and sliding normals too close (Eq. 27: alpha <= alpha_min)";
      }
      break;
    }
  }
  if (!f_W.t.allFinite() || !f_W.r.allFinite()) {
    out.status = FilterStatus::invalid_input;
    f_W = Displacement{};
  }
  out.filtered_W = f_W;
  out.filtered = to_end_effector(f_W, R_WE);
}

FilterOutput filter_step(const FilterInput& in) {
  FilterOutput out;
  filter_step(in, out);
  return out;
}

}  // namespace teleprog::filter
