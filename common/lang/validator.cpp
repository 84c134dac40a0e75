#include "common/lang/validator.h"

#include "common/lang/printer.h"
#include "common/lang/signature.h"

#include <cmath>
#include <stdexcept>

namespace teleprog::lang {

namespace {

constexpr const char* kXYZ[3] = {"x", "y", "z"};

std::string where(SourcePos p) { return std::to_string(p.line) + ":" + std::to_string(p.col); }

std::string op_s(const Command& c) { return op_name(c.op); }

// Name of component i (0..5) of a two-vector construct, e.g. "tau_x" for GuardForce.
std::string component(Op op, std::size_t i) {
  const auto& g = signature(op).groups[0];
  const std::size_t half = i / 3;
  const char* base = half < g.size() ? g[half].name : (half == 0 ? "p" : "o");
  return std::string(base) + "_" + kXYZ[i % 3];
}

void fill_half(Six& six, std::size_t base, const Arg& a) {
  for (std::size_t k = 0; k < 3; ++k) {
    six.value[base + k] = Scalar{};
    six.known[base + k] = true;
  }
  if (a.form == Arg::Form::kVector) {
    for (std::size_t k = 0; k < 3 && k < a.scalars.size(); ++k) six.value[base + k] = a.scalars[k];
  } else if (a.form == Arg::Form::kLabel) {
    for (std::size_t k = 0; k < 3; ++k) six.known[base + k] = false;
  }
}

bool nonzero(const Scalar& s) { return s.coef != 0.0; }

bool all_known_zero(const Six& six) {
  for (std::size_t i = 0; i < 6; ++i) {
    if (!six.known[i] || nonzero(six.value[i])) return false;
  }
  return true;
}

double number_arg(const Command& c, std::size_t i) { return c.args[i].scalars[0].coef; }

std::string contact_how() {
  return "use Contact (<feature1>, <feature2>), a Move guarded by GuardForce, a Pivot or an "
         "Insert first";
}

}  // namespace

std::array<bool, 6> guard_axes(Op guard, const Selection& s) {
  Axis keep;
  switch (guard) {
    case Op::kGuardForce: keep = Axis::kPosition; break;
    case Op::kGuardPosition:
    case Op::kGuardAcceleration: keep = Axis::kForce; break;
    default:
      throw std::invalid_argument(std::string("guard_axes: ") + op_name(guard) +
                                  " is not a guard construct");
  }
  std::array<bool, 6> out{};
  for (std::size_t i = 0; i < 6; ++i) out[i] = s[i] == keep;
  return out;
}

Selection selection_of(const Command& c) {
  Selection s{};
  for (std::size_t i = 0; i < 6; ++i) {
    s[i] = c.args.at(0).words.at(i) == "F" ? Axis::kForce : Axis::kPosition;
  }
  return s;
}

Six six_of(const Command& c) {
  Six six;
  if (!c.args.empty()) fill_half(six, 0, c.args[0]);
  if (c.args.size() >= 2 && c.op != Op::kSlide) fill_half(six, 3, c.args[1]);
  return six;
}

Tolerances tolerances_from_uncertainty(double eps_p_m, double eps_o_rad, double factor) {
  if (!(std::isfinite(eps_p_m) && eps_p_m > 0.0) || !(std::isfinite(eps_o_rad) && eps_o_rad > 0.0) ||
      !(std::isfinite(factor) && factor >= 1.0)) {
    throw std::invalid_argument("tolerances_from_uncertainty: need eps_p_m > 0, eps_o_rad > 0 "
                                "and factor >= 1, got " + format_number(eps_p_m) + ", " +
                                format_number(eps_o_rad) + ", " + format_number(factor));
  }
  return {eps_p_m, eps_o_rad, factor * eps_p_m, factor * eps_o_rad};
}

Validator::Validator(ValidatorState initial, std::string file)
    : state_(std::move(initial)), file_(std::move(file)) {}

void Validator::error(SourcePos pos, std::string message, std::vector<Diagnostic>& out) const {
  out.push_back({file_, pos, std::move(message)});
}

void Validator::begin_stream(const Stream& s, std::vector<Diagnostic>& out) {
  state_.in_stream = true;
  state_.stream_implicit = s.implicit;
  if (!s.implicit) {
    const std::string name = "Stream " + std::to_string(s.id);
    if (s.id == 0) error(s.pos, "Stream: stream numbers start at 1, got 0", out);
    if (s.first_seq == 0) error(s.pos, name + ": sequence numbers start at 1, got seq 0", out);
    if (state_.any_stream) {
      if (s.id <= state_.stream_id) {
        error(s.pos, name + ": stream numbers must increase; the previous stream is " +
                         std::to_string(state_.stream_id), out);
      }
      if (s.first_seq != state_.next_seq) {
        error(s.pos, name + ": seq " + std::to_string(s.first_seq) +
                         " does not continue the previous stream; expected seq " +
                         std::to_string(state_.next_seq) + " (stream " +
                         std::to_string(state_.stream_id) + " ends at " +
                         std::to_string(state_.next_seq - 1) + ")", out);
      }
    }
    if (s.first_seq + s.commands.size() < s.first_seq) {
      error(s.pos, name + ": sequence numbers overflow 64 bits", out);
    }
  }
  state_.any_stream = true;
  state_.stream_id = s.id;
  state_.next_seq = s.first_seq + s.commands.size();
}

void Validator::end_stream(const Stream& s, std::vector<Diagnostic>& out) {
  const std::string scope =
      s.implicit ? std::string("before the end of the program")
                 : "in stream " + std::to_string(s.id) + " (guards and Time apply within a stream)";
  for (const auto& g : state_.guards) {
    error(g.pos, std::string(op_name(g.op)) + " is not followed by a Move, Slide or Pivot " +
                     scope, out);
  }
  state_.guards.clear();
  if (state_.time_pending) {
    error(state_.time_pos, "Time is not followed by a motion command " + scope, out);
    state_.time_pending = false;
  }
  state_.in_stream = false;
}

void Validator::define_label(const Command& c, const Arg& a, LabelKind kind,
                             std::vector<Diagnostic>& out) {
  const std::string& name = a.text;
  if (is_predefined_frame(name)) {
    error(a.pos, op_s(c) + ": '" + name + "' is a predefined frame label and cannot be redefined",
          out);
    return;
  }
  const auto it = state_.labels.find(name);
  if (it != state_.labels.end() &&
      ((it->second == LabelKind::kFrame) != (kind == LabelKind::kFrame))) {
    const auto p = state_.label_pos.find(name);
    error(a.pos, op_s(c) + ": '" + name + "' is already a " +
                     (it->second == LabelKind::kFrame ? "frame" : "vector") + " label" +
                     (p != state_.label_pos.end() ? " (defined at " + where(p->second) + ")" : "") +
                     "; frame and vector labels share one namespace", out);
    return;
  }
  state_.labels[name] = kind;
  state_.label_pos[name] = a.pos;
}

void Validator::require_vector_label(const Command& c, const Arg& a, const char* what,
                                     std::vector<Diagnostic>& out) const {
  const auto it = state_.labels.find(a.text);
  if (it == state_.labels.end()) {
    error(a.pos, op_s(c) + ": " + what + " '" + a.text + "' is not a defined vector label " +
                     "(define it with LabelVector, LabelNormal, LabelContactPt or TrackContactPt)",
          out);
  } else if (it->second == LabelKind::kFrame) {
    error(a.pos, op_s(c) + ": " + what + " '" + a.text + "' is a frame label, not a vector", out);
  }
}

void Validator::require_contact(const Command& c, std::vector<Diagnostic>& out) const {
  if (state_.contact != ContactState::kNone) return;
  error(c.pos, op_s(c) + ": the slave must be in contact, but no contact is established or " +
                   "declared (" + contact_how() + ")", out);
}

void Validator::require_compliance(const Command& c, std::vector<Diagnostic>& out) const {
  std::vector<std::size_t> f_axes;
  for (std::size_t i = 0; i < 6; ++i) {
    if (state_.selection[i] == Axis::kForce) f_axes.push_back(i);
  }
  if (f_axes.empty()) {
    error(c.pos, op_s(c) + ": needs at least one force-controlled axis, but " +
                     (state_.mode_assigned
                          ? "AssignMode at " + where(state_.mode_pos) + " selects P on all six axes"
                          : std::string("no AssignMode was given (all axes default to P)")),
          out);
    return;
  }
  std::string names;
  for (const auto i : f_axes) {
    if (!state_.preload.known[i] || nonzero(state_.preload.value[i])) return;
    names += (names.empty() ? "" : ", ") + component(Op::kForce, i);
  }
  std::string why;
  if (state_.force_given) {
    why = "Force at " + where(state_.force_pos) + " gives 0 there";
  } else if (state_.mode_assigned) {
    why = "no Force follows AssignMode at " + where(state_.mode_pos) +
          " (AssignMode resets the preload to 0)";
  } else {
    why = "no Force was given";
  }
  error(c.pos, op_s(c) + ": needs a force preload along a force-controlled axis (" + names +
                   "), but " + why, out);
}

void Validator::check_free_axes(const Command& c, const Arg& a, std::size_t first_axis,
                                const char* name, std::vector<Diagnostic>& out) const {
  if (a.form != Arg::Form::kVector) return;
  for (std::size_t k = 0; k < 3 && k < a.scalars.size(); ++k) {
    if (state_.selection[first_axis + k] != Axis::kForce || !nonzero(a.scalars[k])) continue;
    error(a.pos, op_s(c) + ": " + name + "_" + kXYZ[k] + " = " + format_scalar(a.scalars[k]) +
                     (first_axis == 0 ? " moves along " : " rotates about ") + kXYZ[k] +
                     ", which AssignMode at " + where(state_.mode_pos) +
                     " makes force controlled; motions are given along position-controlled "
                     "axes only (B.2)", out);
  }
}

void Validator::consume_guards(const Command& motion, std::vector<Diagnostic>& out) {
  bool force_guard = false;
  for (const auto& g : state_.guards) {
    const auto axes = guard_axes(g.op, state_.selection);
    const bool is_force = g.op == Op::kGuardForce;
    for (std::size_t i = 0; i < 6; ++i) {
      if (!g.six.known[i] || !nonzero(g.six.value[i])) continue;
      if (axes[i]) {
        if (is_force) force_guard = true;
        continue;
      }
      error(g.pos,
            std::string(op_name(g.op)) + ": component " + component(g.op, i) + " is on a " +
                (is_force ? "force" : "position") + "-controlled axis" +
                (state_.mode_assigned ? " (AssignMode at " + where(state_.mode_pos) + ")"
                                      : std::string(" (no AssignMode: all axes are P)")) +
                "; " +
                (is_force ? "force guards act only along position-controlled axes"
                          : "position and acceleration guards act only along force-controlled "
                            "axes") +
                ", so the selection matrix would filter it out of " + op_s(motion) + " at " +
                where(motion.pos) + " (B.2)", out);
    }
  }
  state_.guards.clear();
  state_.time_pending = false;
  if (motion.op == Op::kMove) {
    set_contact(force_guard ? ContactState::kEstablished : ContactState::kNone, "", motion.pos);
  }
}

void Validator::check(const Command& c, std::vector<Diagnostic>& out) {
  check_vector_label_args(c, out);
  switch (c.op) {
    case Op::kLabelVector: define_label(c, c.args[0], LabelKind::kVector, out); break;
    case Op::kLabelNormal:
    case Op::kLabelContactPt:
    case Op::kTrackContactPt: check_contact_label(c, out); break;
    case Op::kCreateFrame: check_create_frame(c, out); break;
    case Op::kAssignFrame: check_assign_frame(c, out); break;
    case Op::kAssignMode:
      state_.selection = selection_of(c);
      state_.mode_assigned = true;
      state_.mode_pos = c.pos;
      state_.preload = Six{};
      state_.force_given = false;
      break;
    case Op::kForce:
      state_.preload = six_of(c);
      state_.force_given = true;
      state_.force_pos = c.pos;
      break;
    case Op::kVelocity: state_.velocity = six_of(c); break;
    case Op::kTime: check_time(c, out); break;
    case Op::kGuardPosition:
    case Op::kGuardForce:
    case Op::kGuardAcceleration: check_guard(c, out); break;
    case Op::kMove:
      check_free_axes(c, c.args[0], 0, "p", out);
      check_free_axes(c, c.args[1], 3, "o", out);
      consume_guards(c, out);
      break;
    case Op::kSlide:
      require_contact(c, out);
      require_compliance(c, out);
      check_free_axes(c, c.args[0], 0, "p", out);
      consume_guards(c, out);
      break;
    case Op::kPivot: check_pivot(c, out); break;
    case Op::kGrasp: check_grasp(c, out); break;
    case Op::kRelease: state_.grasping = false; break;
    case Op::kContact:
      set_contact(ContactState::kDeclared, c.args[0].text + "/" + c.args[1].text, c.pos);
      break;
    case Op::kFreeSpace: set_contact(ContactState::kNone, "", c.pos); break;
    case Op::kTolerance: check_tolerance(c, out); break;
    case Op::kInsert: check_insert(c, out); break;
  }
}

void Validator::set_contact(ContactState contact, std::string type, SourcePos pos) {
  state_.contact = contact;
  state_.contact_type = std::move(type);
  state_.contact_pos = pos;
}

void Validator::check_vector_label_args(const Command& c, std::vector<Diagnostic>& out) const {
  // Vector labels used as arguments must be defined.
  std::size_t i = 0;
  for (const auto& group : signature(c.op).groups) {
    for (const auto& spec : group) {
      if (i < c.args.size() && spec.slot == Slot::kVector && c.args[i].form == Arg::Form::kLabel) {
        require_vector_label(c, c.args[i], spec.name, out);
      }
      ++i;
    }
  }
}

void Validator::check_contact_label(const Command& c, std::vector<Diagnostic>& out) {
  if (state_.contact == ContactState::kNone) {
    error(c.pos, op_s(c) + ": there is no contact " +
                     (c.op == Op::kLabelNormal ? "normal" : "point") + " to label: no " +
                     "contact is established or declared (" + contact_how() + ")", out);
  }
  define_label(c, c.args[0],
               c.op == Op::kTrackContactPt ? LabelKind::kTrackedPoint : LabelKind::kVector, out);
}

void Validator::check_create_frame(const Command& c, std::vector<Diagnostic>& out) {
  const std::string op = op_s(c);
  const auto& sig = signature(c.op);
  // "<origin>" of "<origin>:<ref-fm>"
  const auto strip = [](const char* n) {
    const std::string s(n);
    return s.substr(0, s.find(':'));
  };
  const std::string names[5] = {strip(sig.groups[0][0].name), strip(sig.groups[1][0].name),
                                strip(sig.groups[2][0].name), strip(sig.groups[3][0].name),
                                strip(sig.groups[3][1].name)};
  for (std::size_t i = 0; i < 5; ++i) {
    const Arg& a = c.args[i];
    const auto f = state_.labels.find(a.frame);
    if (f == state_.labels.end() || f->second != LabelKind::kFrame) {
      error(a.pos, op + ": reference frame '" + a.frame + "' of " + names[i] + " is not a " +
                       "defined frame (KB, WST or one made by CreateFrame)", out);
    }
    if (i > 0) require_vector_label(c, a, names[i].c_str(), out);
  }
  for (std::size_t i = 2; i < 5; ++i) {
    for (std::size_t j = i + 1; j < 5; ++j) {
      if (c.args[i].text == c.args[j].text && c.args[i].frame == c.args[j].frame) {
        error(c.args[j].pos, op + ": " + names[i] + " and " + names[j] + " are the same " +
                                 "vector '" + format_arg(c.args[j]) +
                                 "'; the frame would be degenerate", out);
      }
    }
  }
  define_label(c, c.args[0], LabelKind::kFrame, out);
}

void Validator::check_assign_frame(const Command& c, std::vector<Diagnostic>& out) {
  const auto it = state_.labels.find(c.args[0].text);
  if (it == state_.labels.end() || it->second != LabelKind::kFrame) {
    error(c.args[0].pos, op_s(c) + ": '" + c.args[0].text + "' is not a defined frame (KB, WST " +
                             "or one made by CreateFrame)", out);
  } else {
    state_.task_frame = c.args[0].text;
  }
}

void Validator::check_time(const Command& c, std::vector<Diagnostic>& out) {
  const double t = number_arg(c, 0);
  if (t < 0.0) {
    error(c.args[0].pos, op_s(c) + ": t must be >= 0 s (0 lets the workcell choose the timing), " +
                             "got " + format_number(t), out);
  }
  state_.time_pending = true;
  state_.time_pos = c.pos;
}

void Validator::check_guard(const Command& c, std::vector<Diagnostic>& out) {
  const std::string op = op_s(c);
  PendingGuard g{c.op, c.pos, six_of(c)};
  if (all_known_zero(g.six)) {
    error(c.pos, op + ": every component is 0, so it guards nothing (a 0 component means "
                      "'no guard on this axis')", out);
  }
  if (c.op == Op::kGuardPosition && state_.has_tolerances) {
    for (std::size_t i = 0; i < 6; ++i) {
      if (!g.six.known[i]) continue;
      const double limit =
          i < 3 ? state_.tolerances.max_guard_p_m : state_.tolerances.max_guard_o_rad;
      if (std::fabs(g.six.value[i].coef) > limit) {
        error(c.args[i / 3].pos,
              op + ": |" + component(c.op, i) + "| = " +
                  format_number(std::fabs(g.six.value[i].coef)) + (i < 3 ? " m" : " rad") +
                  " exceeds the maximum guarded displacement " + format_number(limit) +
                  (i < 3 ? " m" : " rad") + " stated by Tolerance at " +
                  where(state_.tolerance_pos), out);
      }
    }
  }
  state_.guards.push_back(std::move(g));
}

void Validator::check_pivot(const Command& c, std::vector<Diagnostic>& out) {
  const std::string op = op_s(c);
  require_contact(c, out);
  require_compliance(c, out);
  const double dim = number_arg(c, 2);
  if (!(dim > 0.0)) {
    error(c.args[2].pos, op + ": <dim> must be > 0 m (the size of the critical target " +
                             "contact feature, normally an edge length), got " +
                             format_number(dim), out);
  }
  const Arg& o = c.args[3];
  if (o.form != Arg::Form::kLabel) {
    bool any = false;
    for (const auto& s : o.scalars) any = any || nonzero(s);
    if (!any) error(o.pos, op + ": o is zero; a pivot must rotate about the contact point", out);
  }
  check_free_axes(c, o, 3, "o", out);
  consume_guards(c, out);
  set_contact(ContactState::kDeclared, c.args[0].text + "/" + c.args[1].text, c.pos);
}

void Validator::check_grasp(const Command& c, std::vector<Diagnostic>& out) {
  if (state_.grasping) {
    error(c.pos, op_s(c) + ": the gripper already holds a grasp (Grasp at " +
                     where(state_.grasp_pos) + "); Release first", out);
  }
  if (c.args[0].text == c.args[1].text) {
    error(c.args[1].pos, op_s(c) + ": <feature1> and <feature2> are the same feature '" +
                             c.args[1].text + "'; each finger needs its own", out);
  }
  state_.grasping = true;
  state_.grasp_pos = c.pos;
}

void Validator::check_tolerance(const Command& c, std::vector<Diagnostic>& out) {
  const std::string op = op_s(c);
  const double ep = number_arg(c, 0), eo = number_arg(c, 1);
  const double mp = number_arg(c, 2), mo = number_arg(c, 3);
  bool ok = true;
  if (!(ep > 0.0)) {
    error(c.args[0].pos, op + ": eps_p must be > 0 m, got " + format_number(ep), out);
    ok = false;
  }
  if (!(eo > 0.0)) {
    error(c.args[1].pos, op + ": eps_o must be > 0 rad, got " + format_number(eo), out);
    ok = false;
  }
  if (!(mp >= ep)) {
    error(c.args[2].pos, op + ": max_guard_p = " + format_number(mp) + " m must be at " +
                             "least eps_p = " + format_number(ep) + " m (a guarded motion " +
                             "must be allowed to cover the model uncertainty)", out);
    ok = false;
  }
  if (!(mo >= eo)) {
    error(c.args[3].pos, op + ": max_guard_o = " + format_number(mo) + " rad must be at " +
                             "least eps_o = " + format_number(eo) + " rad", out);
    ok = false;
  }
  if (ok) {
    state_.has_tolerances = true;
    state_.tolerances = {ep, eo, mp, mo};
    state_.tolerance_pos = c.pos;
  }
}

void Validator::check_insert(const Command& c, std::vector<Diagnostic>& out) {
  const std::string op = op_s(c);
  if (!state_.grasping) {
    error(c.pos, op + ": nothing is grasped; Grasp the peg before Insert", out);
  }
  if (c.args[0].text == c.args[1].text) {
    error(c.args[1].pos, op + ": <peg> and <hole> are the same feature '" + c.args[1].text + "'",
          out);
  }
  const Arg& axis = c.args[2];
  if (axis.form != Arg::Form::kLabel) {
    bool any = false;
    for (const auto& s : axis.scalars) any = any || nonzero(s);
    if (!any) error(axis.pos, op + ": axis must be a non-zero direction", out);
  }
  const double depth = number_arg(c, 3), clearance = number_arg(c, 4);
  if (!(depth > 0.0)) {
    error(c.args[3].pos, op + ": depth must be > 0 m, got " + format_number(depth), out);
  }
  if (!(clearance > 0.0)) {
    error(c.args[4].pos, op + ": clearance must be > 0 m, got " + format_number(clearance), out);
  }
  if (!(c.args[5].scalars[0].coef > 0.0)) {
    error(c.args[5].pos, op + ": force must be a positive insertion force, got " +
                             format_scalar(c.args[5].scalars[0]), out);
  }
  for (const auto& g : state_.guards) {
    error(g.pos, std::string(op_name(g.op)) + " is followed by Insert at " + where(c.pos) +
                     ", which monitors its own termination; guards apply to Move, Slide " +
                     "and Pivot only", out);
  }
  state_.guards.clear();
  state_.time_pending = false;
  set_contact(ContactState::kEstablished, "", c.pos);
}

std::vector<Diagnostic> validate(const Program& program, const ValidatorState& initial) {
  std::vector<Diagnostic> out;
  Validator v(initial, program.file);
  for (const auto& s : program.streams) {
    v.begin_stream(s, out);
    for (const auto& c : s.commands) {
      // Commands must be shape-valid (as the parser and from_wire guarantee); report otherwise.
      std::vector<ShapeProblem> problems;
      if (!check_shape(c, problems)) {
        for (auto& p : problems) out.push_back({program.file, p.pos, std::move(p.message)});
        continue;
      }
      v.check(c, out);
    }
    v.end_stream(s, out);
  }
  return out;
}

std::vector<Diagnostic> validate(const Program& program) {
  return validate(program, ValidatorState{});
}

}  // namespace teleprog::lang
