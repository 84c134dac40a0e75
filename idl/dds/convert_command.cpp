// One command in wire form (transport::WireCommand, the generic shape the codec, the reliable
// protocol and the language's wire decoder share) <-> its IDL struct of idl/teleprog.idl (one per
// construct, in the union CommandArgs). The construct's signature (common/lang/signature.h) fixes
// which IDL field each argument position fills; the argument forms are those of
// docs/command_language.md §8 (zero shorthand as one scalar, selection as a "P,F,..." list).
//
// to_idl rejects only what the typed IDL cannot carry (an unknown construct, a wrong count or
// form of arguments), naming the field and the offending value. Values are not judged here:
// non-finite numbers, unknown symbols or malformed labels travel as they are and the workcell's
// lang::from_wire rejects them with a status, as it would for any sender.
#include "idl/dds/convert.h"

#include "common/lang/printer.h"
#include "common/lang/signature.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace teleprog::dds {
namespace {

using transport::CommandArg;
using Kind = CommandArg::Kind;

static_assert(msg::OP_LABEL_VECTOR == static_cast<int>(lang::Op::kLabelVector) &&
                  msg::OP_MOVE == static_cast<int>(lang::Op::kMove) &&
                  msg::OP_RELEASE == static_cast<int>(lang::Op::kRelease) &&
                  msg::OP_INSERT == static_cast<int>(lang::Op::kInsert) &&
                  msg::OP_PING == lang::kOpCount,
              "idl/teleprog.idl's Op lists the constructs in the order of lang::Op, then Ping");

constexpr const char* kPingOp = "Ping";

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

std::string scalar_text(const transport::Scalar& s) {
  if (std::isfinite(s.coef)) return lang::format_scalar({s.coef, s.symbol});
  return (std::isnan(s.coef) ? "nan" : s.coef > 0 ? "inf" : "-inf") +
         (s.symbol.empty() ? "" : "*" + s.symbol);
}

// The offending argument, for error messages: "the word 'edge'", "the vector <0, F_push>".
std::string describe(const CommandArg& a) {
  switch (a.kind) {
    case Kind::kScalar:
      if (a.scalars.size() == 1) {
        return "the scalar " + scalar_text(a.scalars[0]);
      }
      return "a scalar argument of " + std::to_string(a.scalars.size()) + " scalars";
    case Kind::kVector: {
      std::string v = "the vector <";
      for (std::size_t i = 0; i < a.scalars.size(); ++i) {
        v += (i > 0 ? ", " : "") + scalar_text(a.scalars[i]);
      }
      return v + ">";
    }
    case Kind::kLabel: return "the label '" + a.text + (a.frame.empty() ? "" : ":" + a.frame) + "'";
    case Kind::kWord: return "the word '" + a.text + "'";
    case Kind::kList: return "the list '" + a.text + "'";
  }
  return "an argument of unknown kind " + std::to_string(static_cast<int>(a.kind));
}

bool no_symbols(const CommandArg& a) {
  for (const auto& s : a.scalars) {
    if (!s.symbol.empty()) return false;
  }
  return true;
}

bool is_zero_shorthand(const CommandArg& a) {
  return a.kind == Kind::kScalar && a.scalars.size() == 1 && a.scalars[0].coef == 0.0 &&
         a.scalars[0].symbol.empty() && a.text.empty() && a.frame.empty();
}

// Reads a WireCommand's arguments in order, one IDL field each; `member_` is the construct's
// member of CommandArgs ("move"). Field paths are composed only on failure.
class ArgReader {
 public:
  ArgReader(const transport::WireCommand& w, const char* member) : w_(w), member_(member) {}

  double number(const char* name) {
    const CommandArg& a = next(name);
    if (a.kind != Kind::kScalar || a.scalars.size() != 1 || !no_symbols(a) || !a.text.empty() ||
        !a.frame.empty()) {
      wrong(name, a, "a number");
    }
    return a.scalars[0].coef;
  }
  msg::Scalar force_scalar(const char* name) {
    const CommandArg& a = next(name);
    if (a.kind != Kind::kScalar || a.scalars.size() != 1 || !a.text.empty() || !a.frame.empty()) {
      wrong(name, a, "a number or a symbolic force");
    }
    return scalar(a.scalars[0]);
  }
  msg::Vector vector(const char* name) {
    const CommandArg& a = next(name);
    msg::Vector v;
    if (a.kind == Kind::kVector && a.scalars.size() == 3 && no_symbols(a) && a.text.empty() &&
        a.frame.empty()) {
      v.form(msg::VECTOR_LITERAL);
      v.xyz({a.scalars[0].coef, a.scalars[1].coef, a.scalars[2].coef});
    } else if (is_zero_shorthand(a)) {
      v.form(msg::VECTOR_ZERO);
      v.xyz({a.scalars[0].coef, a.scalars[0].coef, a.scalars[0].coef});
    } else if (a.kind == Kind::kLabel && a.scalars.empty() && a.frame.empty()) {
      v.form(msg::VECTOR_LABEL);
      v.label(a.text);
    } else {
      wrong(name, a, "<x, y, z> of numbers, the zero vector 0 or a vector label without a frame");
    }
    return v;
  }
  msg::ForceVector force_vector(const char* name) {
    const CommandArg& a = next(name);
    msg::ForceVector v;
    if (a.kind == Kind::kVector && a.scalars.size() == 3 && a.text.empty() && a.frame.empty()) {
      v.form(msg::VECTOR_LITERAL);
      v.xyz({scalar(a.scalars[0]), scalar(a.scalars[1]), scalar(a.scalars[2])});
    } else if (is_zero_shorthand(a)) {
      v.form(msg::VECTOR_ZERO);
      const msg::Scalar zero = scalar(a.scalars[0]);
      v.xyz({zero, zero, zero});
    } else {
      wrong(name, a, "<x, y, z> of numbers or symbolic forces, or the zero vector 0");
    }
    return v;
  }
  std::string label(const char* name) {
    const CommandArg& a = next(name);
    if (a.kind != Kind::kLabel || !a.scalars.empty() || !a.frame.empty()) {
      wrong(name, a, "a label without a reference frame");
    }
    return a.text;
  }
  msg::FramedLabel framed_label(const char* name) {
    const CommandArg& a = next(name);
    if (a.kind != Kind::kLabel || !a.scalars.empty()) wrong(name, a, "label:frame");
    msg::FramedLabel l;
    l.label(a.text);
    l.frame(a.frame);
    return l;
  }
  msg::FeatureType feature(const char* name) {
    const CommandArg& a = next(name);
    if (a.kind == Kind::kWord && a.scalars.empty() && a.frame.empty()) {
      if (a.text == "vertex") return msg::FEATURE_VERTEX;
      if (a.text == "edge") return msg::FEATURE_EDGE;
      if (a.text == "face") return msg::FEATURE_FACE;
    }
    wrong(name, a, "one of vertex, edge, face");
  }
  std::array<msg::AxisControl, 6> selection(const char* name) {
    const CommandArg& a = next(name);
    std::array<msg::AxisControl, 6> out{};
    // Exactly "X,X,X,X,X,X" with X in {P, F}.
    bool ok = a.kind == Kind::kList && a.scalars.empty() && a.frame.empty() && a.text.size() == 11;
    for (std::size_t i = 0; ok && i < out.size(); ++i) {
      const char c = a.text[2 * i];
      ok = (c == 'P' || c == 'F') && (i == 5 || a.text[2 * i + 1] == ',');
      out[i] = c == 'F' ? msg::AXIS_F : msg::AXIS_P;
    }
    if (!ok) wrong(name, a, "six of P or F");
    return out;
  }
  std::string payload(const char* name) {
    if (i_ == w_.args.size()) return "";
    const CommandArg& a = next(name);
    if (a.kind != Kind::kWord || a.text.empty() || !a.scalars.empty() || !a.frame.empty()) {
      wrong(name, a, "a word (the padding of a link measurement)");
    }
    return a.text;
  }

 private:
  static msg::Scalar scalar(const transport::Scalar& s) {
    msg::Scalar out;
    out.coef(s.coef);
    out.symbol(s.symbol);
    return out;
  }
  const CommandArg& next(const char* name) {
    if (i_ >= w_.args.size()) fail(field(name), "missing argument");
    return w_.args[i_++];
  }
  [[noreturn]] void wrong(const char* name, const CommandArg& a, const char* expected) const {
    fail(field(name), "expected " + std::string(expected) + ", got " + describe(a));
  }
  std::string field(const char* name) const { return std::string("args.") + member_ + "." + name; }

  const transport::WireCommand& w_;
  const char* member_;
  std::size_t i_ = 0;
};

msg::CommandArgs frame_and_force_to_idl(lang::Op op, const transport::WireCommand& w) {
  using lang::Op;
  msg::CommandArgs out;
  switch (op) {
    case Op::kLabelVector: {
      ArgReader r(w, "label_vector");
      msg::LabelVector c;
      c.label(r.label("label"));
      c.v(r.vector("v"));
      out.label_vector(std::move(c));
      break;
    }
    case Op::kLabelNormal: {
      msg::LabelNormal c;
      c.label(ArgReader(w, "label_normal").label("label"));
      out.label_normal(std::move(c));
      break;
    }
    case Op::kLabelContactPt: {
      msg::LabelContactPt c;
      c.label(ArgReader(w, "label_contact_pt").label("label"));
      out.label_contact_pt(std::move(c));
      break;
    }
    case Op::kTrackContactPt: {
      msg::TrackContactPt c;
      c.label(ArgReader(w, "track_contact_pt").label("label"));
      out.track_contact_pt(std::move(c));
      break;
    }
    case Op::kCreateFrame: {
      ArgReader r(w, "create_frame");
      msg::CreateFrame c;
      c.name(r.framed_label("name"));
      c.origin(r.framed_label("origin"));
      c.x_axis(r.framed_label("x_axis"));
      c.y_axis(r.framed_label("y_axis"));
      c.z_axis(r.framed_label("z_axis"));
      out.create_frame(std::move(c));
      break;
    }
    case Op::kAssignFrame: {
      msg::AssignFrame c;
      c.name(ArgReader(w, "assign_frame").label("name"));
      out.assign_frame(std::move(c));
      break;
    }
    case Op::kAssignMode: {
      msg::AssignMode c;
      c.selection(ArgReader(w, "assign_mode").selection("selection"));
      out.assign_mode(std::move(c));
      break;
    }
    case Op::kForce: {
      ArgReader r(w, "force");
      msg::Force c;
      c.f(r.force_vector("f"));
      c.tau(r.force_vector("tau"));
      out.force(std::move(c));
      break;
    }
    case Op::kVelocity: {
      ArgReader r(w, "velocity");
      msg::Velocity c;
      c.v(r.vector("v"));
      c.omega(r.vector("omega"));
      out.velocity(std::move(c));
      break;
    }
    default: throw std::logic_error("frame_and_force_to_idl: not a B.1/B.2 construct");
  }
  return out;
}

msg::CommandArgs guard_and_motion_to_idl(lang::Op op, const transport::WireCommand& w) {
  using lang::Op;
  msg::CommandArgs out;
  switch (op) {
    case Op::kTime: {
      msg::Time c;
      c.t_s(ArgReader(w, "time").number("t_s"));
      out.time(std::move(c));
      break;
    }
    case Op::kGuardPosition: {
      ArgReader r(w, "guard_position");
      msg::GuardPosition c;
      c.p(r.vector("p"));
      c.o(r.vector("o"));
      out.guard_position(std::move(c));
      break;
    }
    case Op::kGuardForce: {
      ArgReader r(w, "guard_force");
      msg::GuardForce c;
      c.f(r.force_vector("f"));
      c.tau(r.force_vector("tau"));
      out.guard_force(std::move(c));
      break;
    }
    case Op::kGuardAcceleration: {
      ArgReader r(w, "guard_acceleration");
      msg::GuardAcceleration c;
      c.a(r.vector("a"));
      c.alpha(r.vector("alpha"));
      out.guard_acceleration(std::move(c));
      break;
    }
    case Op::kMove: {
      ArgReader r(w, "move");
      msg::Move c;
      c.p(r.vector("p"));
      c.o(r.vector("o"));
      out.move(std::move(c));
      break;
    }
    case Op::kSlide: {
      msg::Slide c;
      c.p(ArgReader(w, "slide").vector("p"));
      out.slide(std::move(c));
      break;
    }
    case Op::kPivot: {
      ArgReader r(w, "pivot");
      msg::Pivot c;
      c.feature1(r.feature("feature1"));
      c.feature2(r.feature("feature2"));
      c.dim_m(r.number("dim_m"));
      c.o(r.vector("o"));
      out.pivot(std::move(c));
      break;
    }
    default: throw std::logic_error("guard_and_motion_to_idl: not a B.2/B.3 motion construct");
  }
  return out;
}

msg::CommandArgs effector_and_extension_to_idl(lang::Op op, const transport::WireCommand& w) {
  using lang::Op;
  msg::CommandArgs out;
  switch (op) {
    case Op::kGrasp: {
      ArgReader r(w, "grasp");
      msg::Grasp c;
      c.feature1(r.label("feature1"));
      c.feature2(r.label("feature2"));
      out.grasp(std::move(c));
      break;
    }
    case Op::kContact: {
      ArgReader r(w, "contact");
      msg::Contact c;
      c.feature1(r.feature("feature1"));
      c.feature2(r.feature("feature2"));
      out.contact(std::move(c));
      break;
    }
    case Op::kTolerance: {
      ArgReader r(w, "tolerance");
      msg::Tolerance c;
      c.eps_p_m(r.number("eps_p_m"));
      c.eps_o_rad(r.number("eps_o_rad"));
      c.max_guard_p_m(r.number("max_guard_p_m"));
      c.max_guard_o_rad(r.number("max_guard_o_rad"));
      out.tolerance(std::move(c));
      break;
    }
    case Op::kInsert: {
      ArgReader r(w, "insert");
      msg::Insert c;
      c.peg(r.label("peg"));
      c.hole(r.label("hole"));
      c.axis(r.vector("axis"));
      c.depth_m(r.number("depth_m"));
      c.clearance_m(r.number("clearance_m"));
      c.force(r.force_scalar("force"));
      out.insert(std::move(c));
      break;
    }
    case Op::kRelease: out._d() = msg::OP_RELEASE; break;
    case Op::kFreeSpace: out._d() = msg::OP_FREE_SPACE; break;
    default: throw std::logic_error("effector_and_extension_to_idl: not a B.4/extension construct");
  }
  return out;
}

std::string groups_text(const std::vector<std::uint32_t>& groups) {
  std::string s = "{";
  for (std::size_t i = 0; i < groups.size(); ++i) {
    s += (i > 0 ? ", " : "") + std::to_string(groups[i]);
  }
  return s + "}";
}

std::string group_sizes_text(const lang::Signature& sig) {
  std::vector<std::uint32_t> sizes;
  for (const auto& group : sig.groups) sizes.push_back(static_cast<std::uint32_t>(group.size()));
  return groups_text(sizes);
}

// A language construct: its arguments must have the signature's count and groups. The groups
// are as the signature has them or, for a one-group construct, may be empty (lang::from_wire
// reads both as the same command; from_idl writes the canonical form of lang::to_wire).
msg::CommandArgs construct_to_idl(lang::Op op, const transport::WireCommand& w) {
  const lang::Signature& sig = lang::signature(op);
  bool same_groups =
      w.groups.empty() ? sig.groups.size() == 1 : w.groups.size() == sig.groups.size();
  std::size_t total = 0;
  for (std::size_t g = 0; g < sig.groups.size(); ++g) {
    total += sig.groups[g].size();
    same_groups = same_groups && (w.groups.empty() || w.groups[g] == sig.groups[g].size());
  }
  if (!same_groups) {
    fail("groups", "got " + groups_text(w.groups) + ", " + sig.summary + " has " +
                       group_sizes_text(sig));
  }
  if (w.args.size() != total) {
    fail("args", "got " + std::to_string(w.args.size()) + " arguments, " + sig.summary +
                     " takes " + std::to_string(total));
  }
  // lang::Op lists the frame and force constructs (B.1, B.2), then guards and motions, then
  // the rest.
  if (op <= lang::Op::kVelocity) return frame_and_force_to_idl(op, w);
  if (op <= lang::Op::kPivot) return guard_and_motion_to_idl(op, w);
  return effector_and_extension_to_idl(op, w);
}

msg::CommandArgs ping_to_idl(const transport::WireCommand& w) {
  const std::vector<std::uint32_t> one_group{static_cast<std::uint32_t>(w.args.size())};
  if (!w.groups.empty() && w.groups != one_group) {
    fail("groups", "got " + groups_text(w.groups) + ", Ping takes one group");
  }
  if (w.args.empty() || w.args.size() > 2) {
    fail("args", "got " + std::to_string(w.args.size()) +
                     " arguments, Ping (number[, payload]) takes 1 or 2");
  }
  ArgReader r(w, "ping");
  msg::Ping ping;
  ping.number(r.number("number"));
  ping.payload(r.payload("payload"));
  msg::CommandArgs out;
  out.ping(std::move(ping));
  return out;
}

// ---- IDL -> wire ----

CommandArg number_arg(double v) {
  CommandArg a;
  a.kind = Kind::kScalar;
  a.scalars = {{v, ""}};
  return a;
}

CommandArg scalar_arg(const msg::Scalar& s) {
  CommandArg a;
  a.kind = Kind::kScalar;
  a.scalars = {{s.coef(), s.symbol()}};
  return a;
}

CommandArg text_arg(Kind kind, std::string text, std::string frame = "") {
  CommandArg a;
  a.kind = kind;
  a.text = std::move(text);
  a.frame = std::move(frame);
  return a;
}

CommandArg vector_arg(const msg::Vector& v, const char* field) {
  CommandArg a;
  switch (v.form()) {
    case msg::VECTOR_LITERAL:
      a.kind = Kind::kVector;
      for (const double x : v.xyz()) a.scalars.push_back({x, ""});
      return a;
    case msg::VECTOR_ZERO:
      // The shorthand 0 (or -0), nothing else: to_idl could not send the value back.
      if (v.xyz()[0] != 0.0) fail(std::string(field) + ".xyz", "VECTOR_ZERO holds 0 or -0, got " + std::to_string(v.xyz()[0]));
      return number_arg(v.xyz()[0]);
    case msg::VECTOR_LABEL: return text_arg(Kind::kLabel, v.label());
  }
  fail(std::string(field) + ".form",
       "unknown value " + std::to_string(static_cast<std::uint32_t>(v.form())));
}

CommandArg force_vector_arg(const msg::ForceVector& v, const char* field) {
  CommandArg a;
  switch (v.form()) {
    case msg::VECTOR_LITERAL:
      a.kind = Kind::kVector;
      for (const auto& s : v.xyz()) a.scalars.push_back({s.coef(), s.symbol()});
      return a;
    case msg::VECTOR_ZERO:
      if (v.xyz()[0].coef() != 0.0 || !v.xyz()[0].symbol().empty()) {
        fail(std::string(field) + ".xyz", "VECTOR_ZERO holds the number 0 or -0");
      }
      return scalar_arg(v.xyz()[0]);
    case msg::VECTOR_LABEL:
      fail(std::string(field) + ".form", "VECTOR_LABEL: a force vector takes no label");
  }
  fail(std::string(field) + ".form",
       "unknown value " + std::to_string(static_cast<std::uint32_t>(v.form())));
}

CommandArg feature_arg(msg::FeatureType f, const char* field) {
  switch (f) {
    case msg::FEATURE_VERTEX: return text_arg(Kind::kWord, "vertex");
    case msg::FEATURE_EDGE: return text_arg(Kind::kWord, "edge");
    case msg::FEATURE_FACE: return text_arg(Kind::kWord, "face");
  }
  fail(field, "unknown value " + std::to_string(static_cast<std::uint32_t>(f)));
}

CommandArg selection_arg(const std::array<msg::AxisControl, 6>& selection, const char* field) {
  std::string text;
  for (std::size_t i = 0; i < selection.size(); ++i) {
    if (selection[i] != msg::AXIS_P && selection[i] != msg::AXIS_F) {
      fail(std::string(field) + "[" + std::to_string(i) + "]",
           "unknown value " + std::to_string(static_cast<std::uint32_t>(selection[i])));
    }
    text += std::string(i > 0 ? "," : "") + (selection[i] == msg::AXIS_F ? "F" : "P");
  }
  return text_arg(Kind::kList, text);
}

std::vector<CommandArg> frame_and_force_from_idl(const msg::CommandArgs& in) {
  switch (in._d()) {
    case msg::OP_LABEL_VECTOR:
      return {text_arg(Kind::kLabel, in.label_vector().label()),
              vector_arg(in.label_vector().v(), "args.label_vector.v")};
    case msg::OP_LABEL_NORMAL: return {text_arg(Kind::kLabel, in.label_normal().label())};
    case msg::OP_LABEL_CONTACT_PT: return {text_arg(Kind::kLabel, in.label_contact_pt().label())};
    case msg::OP_TRACK_CONTACT_PT: return {text_arg(Kind::kLabel, in.track_contact_pt().label())};
    case msg::OP_CREATE_FRAME: {
      const auto& c = in.create_frame();
      std::vector<CommandArg> out;
      for (const auto* l : {&c.name(), &c.origin(), &c.x_axis(), &c.y_axis(), &c.z_axis()}) {
        out.push_back(text_arg(Kind::kLabel, l->label(), l->frame()));
      }
      return out;
    }
    case msg::OP_ASSIGN_FRAME: return {text_arg(Kind::kLabel, in.assign_frame().name())};
    case msg::OP_ASSIGN_MODE:
      return {selection_arg(in.assign_mode().selection(), "args.assign_mode.selection")};
    case msg::OP_FORCE:
      return {force_vector_arg(in.force().f(), "args.force.f"),
              force_vector_arg(in.force().tau(), "args.force.tau")};
    case msg::OP_VELOCITY:
      return {vector_arg(in.velocity().v(), "args.velocity.v"),
              vector_arg(in.velocity().omega(), "args.velocity.omega")};
    default: throw std::logic_error("frame_and_force_from_idl: not a B.1/B.2 construct");
  }
}

std::vector<CommandArg> motion_and_others_from_idl(const msg::CommandArgs& in) {
  switch (in._d()) {
    case msg::OP_TIME: return {number_arg(in.time().t_s())};
    case msg::OP_GUARD_POSITION:
      return {vector_arg(in.guard_position().p(), "args.guard_position.p"),
              vector_arg(in.guard_position().o(), "args.guard_position.o")};
    case msg::OP_GUARD_FORCE:
      return {force_vector_arg(in.guard_force().f(), "args.guard_force.f"),
              force_vector_arg(in.guard_force().tau(), "args.guard_force.tau")};
    case msg::OP_GUARD_ACCELERATION:
      return {vector_arg(in.guard_acceleration().a(), "args.guard_acceleration.a"),
              vector_arg(in.guard_acceleration().alpha(), "args.guard_acceleration.alpha")};
    case msg::OP_MOVE:
      return {vector_arg(in.move().p(), "args.move.p"), vector_arg(in.move().o(), "args.move.o")};
    case msg::OP_SLIDE: return {vector_arg(in.slide().p(), "args.slide.p")};
    case msg::OP_PIVOT: {
      const auto& c = in.pivot();
      return {feature_arg(c.feature1(), "args.pivot.feature1"),
              feature_arg(c.feature2(), "args.pivot.feature2"), number_arg(c.dim_m()),
              vector_arg(c.o(), "args.pivot.o")};
    }
    case msg::OP_GRASP:
      return {text_arg(Kind::kLabel, in.grasp().feature1()),
              text_arg(Kind::kLabel, in.grasp().feature2())};
    case msg::OP_CONTACT:
      return {feature_arg(in.contact().feature1(), "args.contact.feature1"),
              feature_arg(in.contact().feature2(), "args.contact.feature2")};
    case msg::OP_TOLERANCE: {
      const auto& c = in.tolerance();
      return {number_arg(c.eps_p_m()), number_arg(c.eps_o_rad()), number_arg(c.max_guard_p_m()),
              number_arg(c.max_guard_o_rad())};
    }
    case msg::OP_INSERT: {
      const auto& c = in.insert();
      return {text_arg(Kind::kLabel, c.peg()), text_arg(Kind::kLabel, c.hole()),
              vector_arg(c.axis(), "args.insert.axis"), number_arg(c.depth_m()),
              number_arg(c.clearance_m()), scalar_arg(c.force())};
    }
    case msg::OP_RELEASE:
    case msg::OP_FREE_SPACE: return {};
    default: throw std::logic_error("motion_and_others_from_idl: not a B.2-B.4/extension op");
  }
}

}  // namespace

msg::Command to_idl(const transport::WireCommand& w) {
  msg::Command out;
  out.seq(w.seq);
  lang::Op op{};
  if (w.op == kPingOp) {
    out.args(ping_to_idl(w));
  } else if (lang::op_from_name(w.op, op)) {
    out.args(construct_to_idl(op, w));
  } else {
    fail("op", "unknown construct '" + w.op + "'");
  }
  return out;
}

transport::WireCommand from_idl(const msg::Command& c) {
  transport::WireCommand w;
  w.seq = c.seq();
  const msg::CommandArgs& in = c.args();
  if (in._d() == msg::OP_PING) {
    w.op = kPingOp;
    w.args.push_back(number_arg(in.ping().number()));
    if (!in.ping().payload().empty()) w.args.push_back(text_arg(Kind::kWord, in.ping().payload()));
    return w;
  }
  if (static_cast<std::uint32_t>(in._d()) >= static_cast<std::uint32_t>(lang::kOpCount)) {
    fail("args", "unknown construct " + std::to_string(static_cast<std::uint32_t>(in._d())));
  }
  const auto op = static_cast<lang::Op>(in._d());
  w.op = lang::op_name(op);
  w.args = in._d() <= msg::OP_VELOCITY ? frame_and_force_from_idl(in)
                                       : motion_and_others_from_idl(in);
  if (const auto& groups = lang::signature(op).groups; groups.size() > 1) {
    for (const auto& g : groups) w.groups.push_back(static_cast<std::uint32_t>(g.size()));
  }  // one group: empty, as lang::to_wire writes it
  return w;
}

}  // namespace teleprog::dds
