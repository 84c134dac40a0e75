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

// The offending argument, for error messages: "the word 'edge'", "a vector of 2 scalars".
std::string describe(const CommandArg& a) {
  switch (a.kind) {
    case Kind::kScalar:
      if (a.scalars.size() == 1) {
        return "the scalar " + scalar_text(a.scalars[0]);
      }
      return "a scalar argument of " + std::to_string(a.scalars.size()) + " scalars";
    case Kind::kVector: return "a vector of " + std::to_string(a.scalars.size()) + " scalars";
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

// Reads a WireCommand's arguments in order, one IDL field each; `field_` is the IDL path of
// the construct's struct ("CommandStream.commands[3].args.move").
class ArgReader {
 public:
  ArgReader(const transport::WireCommand& w, std::string field) : w_(w), field_(std::move(field)) {}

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
    if (i_ >= w_.args.size()) fail(field_ + "." + name, "missing argument");
    return w_.args[i_++];
  }
  [[noreturn]] void wrong(const char* name, const CommandArg& a, const char* expected) const {
    fail(field_ + "." + name, "expected " + std::string(expected) + ", got " + describe(a));
  }

  const transport::WireCommand& w_;
  std::string field_;
  std::size_t i_ = 0;
};

msg::CommandArgs frame_and_force_to_idl(lang::Op op, const transport::WireCommand& w,
                                        const std::string& args) {
  using lang::Op;
  msg::CommandArgs out;
  switch (op) {
    case Op::kLabelVector: {
      ArgReader r(w, args + ".label_vector");
      msg::LabelVector c;
      c.label(r.label("label"));
      c.v(r.vector("v"));
      out.label_vector(std::move(c));
      break;
    }
    case Op::kLabelNormal: {
      msg::LabelNormal c;
      c.label(ArgReader(w, args + ".label_normal").label("label"));
      out.label_normal(std::move(c));
      break;
    }
    case Op::kLabelContactPt: {
      msg::LabelContactPt c;
      c.label(ArgReader(w, args + ".label_contact_pt").label("label"));
      out.label_contact_pt(std::move(c));
      break;
    }
    case Op::kTrackContactPt: {
      msg::TrackContactPt c;
      c.label(ArgReader(w, args + ".track_contact_pt").label("label"));
      out.track_contact_pt(std::move(c));
      break;
    }
    case Op::kCreateFrame: {
      ArgReader r(w, args + ".create_frame");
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
      c.name(ArgReader(w, args + ".assign_frame").label("name"));
      out.assign_frame(std::move(c));
      break;
    }
    case Op::kAssignMode: {
      msg::AssignMode c;
      c.selection(ArgReader(w, args + ".assign_mode").selection("selection"));
      out.assign_mode(std::move(c));
      break;
    }
    case Op::kForce: {
      ArgReader r(w, args + ".force");
      msg::Force c;
      c.f(r.force_vector("f"));
      c.tau(r.force_vector("tau"));
      out.force(std::move(c));
      break;
    }
    case Op::kVelocity: {
      ArgReader r(w, args + ".velocity");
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

msg::CommandArgs guard_and_motion_to_idl(lang::Op op, const transport::WireCommand& w,
                                         const std::string& args) {
  using lang::Op;
  msg::CommandArgs out;
  switch (op) {
    case Op::kTime: {
      msg::Time c;
      c.t_s(ArgReader(w, args + ".time").number("t_s"));
      out.time(std::move(c));
      break;
    }
    case Op::kGuardPosition: {
      ArgReader r(w, args + ".guard_position");
      msg::GuardPosition c;
      c.p(r.vector("p"));
      c.o(r.vector("o"));
      out.guard_position(std::move(c));
      break;
    }
    case Op::kGuardForce: {
      ArgReader r(w, args + ".guard_force");
      msg::GuardForce c;
      c.f(r.force_vector("f"));
      c.tau(r.force_vector("tau"));
      out.guard_force(std::move(c));
      break;
    }
    case Op::kGuardAcceleration: {
      ArgReader r(w, args + ".guard_acceleration");
      msg::GuardAcceleration c;
      c.a(r.vector("a"));
      c.alpha(r.vector("alpha"));
      out.guard_acceleration(std::move(c));
      break;
    }
    case Op::kMove: {
      ArgReader r(w, args + ".move");
      msg::Move c;
      c.p(r.vector("p"));
      c.o(r.vector("o"));
      out.move(std::move(c));
      break;
    }
    case Op::kSlide: {
      msg::Slide c;
      c.p(ArgReader(w, args + ".slide").vector("p"));
      out.slide(std::move(c));
      break;
    }
    case Op::kPivot: {
      ArgReader r(w, args + ".pivot");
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

msg::CommandArgs effector_and_extension_to_idl(lang::Op op, const transport::WireCommand& w,
                                               const std::string& args) {
  using lang::Op;
  msg::CommandArgs out;
  switch (op) {
    case Op::kGrasp: {
      ArgReader r(w, args + ".grasp");
      msg::Grasp c;
      c.feature1(r.label("feature1"));
      c.feature2(r.label("feature2"));
      out.grasp(std::move(c));
      break;
    }
    case Op::kContact: {
      ArgReader r(w, args + ".contact");
      msg::Contact c;
      c.feature1(r.feature("feature1"));
      c.feature2(r.feature("feature2"));
      out.contact(std::move(c));
      break;
    }
    case Op::kTolerance: {
      ArgReader r(w, args + ".tolerance");
      msg::Tolerance c;
      c.eps_p_m(r.number("eps_p_m"));
      c.eps_o_rad(r.number("eps_o_rad"));
      c.max_guard_p_m(r.number("max_guard_p_m"));
      c.max_guard_o_rad(r.number("max_guard_o_rad"));
      out.tolerance(std::move(c));
      break;
    }
    case Op::kInsert: {
      ArgReader r(w, args + ".insert");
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
  for (std::size_t i = 0; i < groups.size(); ++i) s += (i > 0 ? ", " : "") + std::to_string(groups[i]);
  return s + "}";
}

// The argument counts of the construct's groups, and their total.
std::vector<std::uint32_t> group_sizes(lang::Op op, std::size_t& total) {
  std::vector<std::uint32_t> sizes;
  total = 0;
  for (const auto& group : lang::signature(op).groups) {
    sizes.push_back(static_cast<std::uint32_t>(group.size()));
    total += group.size();
  }
  return sizes;
}

// A language construct: its arguments must have the signature's count and groups (the groups
// either as the signature has them or, for one group, empty: both decode to the same command).
msg::CommandArgs construct_to_idl(lang::Op op, const transport::WireCommand& w,
                                  const std::string& field) {
  std::size_t total = 0;
  const auto sizes = group_sizes(op, total);
  if (!w.groups.empty() && w.groups != sizes) {
    fail(field + ".groups", "got " + groups_text(w.groups) + ", " + lang::signature(op).summary +
                                " has " + groups_text(sizes));
  }
  if (w.args.size() != total) {
    fail(field + ".args", "got " + std::to_string(w.args.size()) + " arguments, " +
                              lang::signature(op).summary + " takes " + std::to_string(total));
  }
  const std::string args = field + ".args";
  switch (op) {
    case lang::Op::kLabelVector:
    case lang::Op::kLabelNormal:
    case lang::Op::kLabelContactPt:
    case lang::Op::kTrackContactPt:
    case lang::Op::kCreateFrame:
    case lang::Op::kAssignFrame:
    case lang::Op::kAssignMode:
    case lang::Op::kForce:
    case lang::Op::kVelocity: return frame_and_force_to_idl(op, w, args);
    case lang::Op::kTime:
    case lang::Op::kGuardPosition:
    case lang::Op::kGuardForce:
    case lang::Op::kGuardAcceleration:
    case lang::Op::kMove:
    case lang::Op::kSlide:
    case lang::Op::kPivot: return guard_and_motion_to_idl(op, w, args);
    default: return effector_and_extension_to_idl(op, w, args);
  }
}

msg::CommandArgs ping_to_idl(const transport::WireCommand& w, const std::string& field) {
  if (!w.groups.empty() && w.groups != std::vector<std::uint32_t>{static_cast<std::uint32_t>(w.args.size())}) {
    fail(field + ".groups", "got " + groups_text(w.groups) + ", Ping takes one group");
  }
  if (w.args.empty() || w.args.size() > 2) {
    fail(field + ".args", "got " + std::to_string(w.args.size()) +
                              " arguments, Ping (number[, payload]) takes 1 or 2");
  }
  ArgReader r(w, field + ".args.ping");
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

CommandArg vector_arg(const msg::Vector& v, const std::string& field) {
  CommandArg a;
  switch (v.form()) {
    case msg::VECTOR_LITERAL:
      a.kind = Kind::kVector;
      for (const double x : v.xyz()) a.scalars.push_back({x, ""});
      return a;
    case msg::VECTOR_ZERO: return number_arg(v.xyz()[0]);
    case msg::VECTOR_LABEL: return text_arg(Kind::kLabel, v.label());
  }
  fail(field + ".form", "unknown value " + std::to_string(static_cast<std::uint32_t>(v.form())));
}

CommandArg force_vector_arg(const msg::ForceVector& v, const std::string& field) {
  CommandArg a;
  switch (v.form()) {
    case msg::VECTOR_LITERAL:
      a.kind = Kind::kVector;
      for (const auto& s : v.xyz()) a.scalars.push_back({s.coef(), s.symbol()});
      return a;
    case msg::VECTOR_ZERO: return scalar_arg(v.xyz()[0]);
    case msg::VECTOR_LABEL: fail(field + ".form", "VECTOR_LABEL: a force vector takes no label");
  }
  fail(field + ".form", "unknown value " + std::to_string(static_cast<std::uint32_t>(v.form())));
}

CommandArg feature_arg(msg::FeatureType f, const std::string& field) {
  switch (f) {
    case msg::FEATURE_VERTEX: return text_arg(Kind::kWord, "vertex");
    case msg::FEATURE_EDGE: return text_arg(Kind::kWord, "edge");
    case msg::FEATURE_FACE: return text_arg(Kind::kWord, "face");
  }
  fail(field, "unknown value " + std::to_string(static_cast<std::uint32_t>(f)));
}

CommandArg selection_arg(const std::array<msg::AxisControl, 6>& selection, const std::string& field) {
  std::string text;
  for (std::size_t i = 0; i < selection.size(); ++i) {
    if (selection[i] != msg::AXIS_P && selection[i] != msg::AXIS_F) {
      fail(field + "[" + std::to_string(i) + "]",
           "unknown value " + std::to_string(static_cast<std::uint32_t>(selection[i])));
    }
    text += std::string(i > 0 ? "," : "") + (selection[i] == msg::AXIS_F ? "F" : "P");
  }
  return text_arg(Kind::kList, text);
}

std::vector<CommandArg> frame_and_force_from_idl(const msg::CommandArgs& in, const std::string& f) {
  switch (in._d()) {
    case msg::OP_LABEL_VECTOR:
      return {text_arg(Kind::kLabel, in.label_vector().label()),
              vector_arg(in.label_vector().v(), f + ".label_vector.v")};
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
      return {selection_arg(in.assign_mode().selection(), f + ".assign_mode.selection")};
    case msg::OP_FORCE:
      return {force_vector_arg(in.force().f(), f + ".force.f"),
              force_vector_arg(in.force().tau(), f + ".force.tau")};
    case msg::OP_VELOCITY:
      return {vector_arg(in.velocity().v(), f + ".velocity.v"),
              vector_arg(in.velocity().omega(), f + ".velocity.omega")};
    default: throw std::logic_error("frame_and_force_from_idl: not a B.1/B.2 construct");
  }
}

std::vector<CommandArg> motion_and_others_from_idl(const msg::CommandArgs& in, const std::string& f) {
  switch (in._d()) {
    case msg::OP_TIME: return {number_arg(in.time().t_s())};
    case msg::OP_GUARD_POSITION:
      return {vector_arg(in.guard_position().p(), f + ".guard_position.p"),
              vector_arg(in.guard_position().o(), f + ".guard_position.o")};
    case msg::OP_GUARD_FORCE:
      return {force_vector_arg(in.guard_force().f(), f + ".guard_force.f"),
              force_vector_arg(in.guard_force().tau(), f + ".guard_force.tau")};
    case msg::OP_GUARD_ACCELERATION:
      return {vector_arg(in.guard_acceleration().a(), f + ".guard_acceleration.a"),
              vector_arg(in.guard_acceleration().alpha(), f + ".guard_acceleration.alpha")};
    case msg::OP_MOVE:
      return {vector_arg(in.move().p(), f + ".move.p"), vector_arg(in.move().o(), f + ".move.o")};
    case msg::OP_SLIDE: return {vector_arg(in.slide().p(), f + ".slide.p")};
    case msg::OP_PIVOT: {
      const auto& c = in.pivot();
      return {feature_arg(c.feature1(), f + ".pivot.feature1"),
              feature_arg(c.feature2(), f + ".pivot.feature2"), number_arg(c.dim_m()),
              vector_arg(c.o(), f + ".pivot.o")};
    }
    case msg::OP_GRASP:
      return {text_arg(Kind::kLabel, in.grasp().feature1()),
              text_arg(Kind::kLabel, in.grasp().feature2())};
    case msg::OP_CONTACT:
      return {feature_arg(in.contact().feature1(), f + ".contact.feature1"),
              feature_arg(in.contact().feature2(), f + ".contact.feature2")};
    case msg::OP_TOLERANCE: {
      const auto& c = in.tolerance();
      return {number_arg(c.eps_p_m()), number_arg(c.eps_o_rad()), number_arg(c.max_guard_p_m()),
              number_arg(c.max_guard_o_rad())};
    }
    case msg::OP_INSERT: {
      const auto& c = in.insert();
      return {text_arg(Kind::kLabel, c.peg()), text_arg(Kind::kLabel, c.hole()),
              vector_arg(c.axis(), f + ".insert.axis"), number_arg(c.depth_m()),
              number_arg(c.clearance_m()), scalar_arg(c.force())};
    }
    case msg::OP_RELEASE:
    case msg::OP_FREE_SPACE: return {};
    default: throw std::logic_error("motion_and_others_from_idl: not a B.2-B.4/extension construct");
  }
}

}  // namespace

msg::Command to_idl(const transport::WireCommand& w, const std::string& field) {
  msg::Command out;
  out.seq(w.seq);
  lang::Op op{};
  if (w.op == kPingOp) {
    out.args(ping_to_idl(w, field));
  } else if (lang::op_from_name(w.op, op)) {
    out.args(construct_to_idl(op, w, field));
  } else {
    fail(field + ".op", "unknown construct '" + w.op + "'");
  }
  return out;
}

transport::WireCommand from_idl(const msg::Command& c, const std::string& field) {
  transport::WireCommand w;
  w.seq = c.seq();
  const msg::CommandArgs& in = c.args();
  const std::string args = field + ".args";
  if (in._d() == msg::OP_PING) {
    w.op = kPingOp;
    w.args.push_back(number_arg(in.ping().number()));
    if (!in.ping().payload().empty()) w.args.push_back(text_arg(Kind::kWord, in.ping().payload()));
    return w;
  }
  if (static_cast<std::uint32_t>(in._d()) >= static_cast<std::uint32_t>(lang::kOpCount)) {
    fail(args, "unknown construct " + std::to_string(static_cast<std::uint32_t>(in._d())));
  }
  const auto op = static_cast<lang::Op>(in._d());
  w.op = lang::op_name(op);
  w.args = in._d() <= msg::OP_VELOCITY ? frame_and_force_from_idl(in, args)
                                       : motion_and_others_from_idl(in, args);
  std::size_t total = 0;
  const auto sizes = group_sizes(op, total);
  if (sizes.size() > 1) w.groups = sizes;  // one group: empty, as lang::to_wire writes it
  return w;
}

}  // namespace teleprog::dds
