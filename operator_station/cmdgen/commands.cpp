#include "operator_station/cmdgen/commands.h"

#include "common/lang/printer.h"
#include "common/lang/signature.h"

#include <stdexcept>

namespace teleprog::cmdgen::build {

using lang::Arg;
using lang::Command;
using lang::Op;

lang::Scalar scalar(double coef, const std::string& symbol) {
  lang::Scalar s;
  s.coef = coef == 0.0 ? 0.0 : coef;  // never -0 (it would print as "-0")
  s.symbol = symbol;
  return s;
}

Arg number(double value) {
  Arg a;
  a.form = Arg::Form::kScalar;
  a.scalars = {scalar(value)};
  return a;
}

Arg force_scalar(const lang::Scalar& s) {
  Arg a;
  a.form = Arg::Form::kScalar;
  a.scalars = {s};
  return a;
}

Arg vector(const std::array<lang::Scalar, 3>& v) {
  bool zero = true;
  for (const auto& s : v) zero = zero && s.coef == 0.0;
  if (zero) return number(0.0);  // the seed's shorthand: Force (<0, 0, -F>, 0)
  Arg a;
  a.form = Arg::Form::kVector;
  for (const auto& s : v) a.scalars.push_back(s.coef == 0.0 ? scalar(0.0) : s);
  return a;
}

Arg vector(double x, double y, double z) { return vector({scalar(x), scalar(y), scalar(z)}); }

Arg label(const std::string& text, const std::string& frame) {
  Arg a;
  a.form = Arg::Form::kLabel;
  a.text = text;
  a.frame = frame;
  return a;
}

Arg word(const std::string& text) {
  Arg a;
  a.form = Arg::Form::kWord;
  a.text = text;
  return a;
}

Command make(Op op, std::vector<Arg> args, std::vector<std::uint32_t> groups) {
  Command c;
  c.op = op;
  c.args = std::move(args);
  c.groups = std::move(groups);
  std::vector<lang::ShapeProblem> problems;
  if (!lang::check_shape(c, problems)) {
    std::string what = std::string("cmdgen: generated ") + lang::op_name(op) + " is malformed:";
    for (const auto& p : problems) what += " " + p.message + ";";
    throw std::logic_error(what);
  }
  return c;
}

Command assign_mode(const std::array<bool, 6>& force) {
  Arg a;
  a.form = Arg::Form::kList;
  for (bool f : force) a.words.push_back(f ? "F" : "P");
  return make(Op::kAssignMode, {a}, {1});
}

Command force(const Arg& f, const Arg& tau) { return make(Op::kForce, {f, tau}, {2}); }

Command time(double t_s) { return make(Op::kTime, {number(t_s)}, {1}); }

Command guard(Op guard_op, const Arg& a, const Arg& b) { return make(guard_op, {a, b}, {2}); }

Command move(const Arg& p, const Arg& o) { return make(Op::kMove, {p, o}, {2}); }

Command slide(const Arg& p) { return make(Op::kSlide, {p}, {1}); }

Command pivot(const std::string& feature1, const std::string& feature2, double dim_m,
              const Arg& o) {
  return make(Op::kPivot, {word(feature1), word(feature2), number(dim_m), o}, {2, 1, 1});
}

Command label_vector(const std::string& name, double x, double y, double z) {
  Arg v;
  v.form = Arg::Form::kVector;
  v.scalars = {scalar(x), scalar(y), scalar(z)};  // written out even when zero (an origin)
  return make(Op::kLabelVector, {label(name), v}, {2});
}

Command create_frame(const std::string& name, const std::string& origin, const std::string& x,
                     const std::string& y, const std::string& z, const std::string& ref) {
  return make(Op::kCreateFrame,
              {label(name, ref), label(origin, ref), label(x, ref), label(y, ref), label(z, ref)},
              {1, 1, 1, 2});
}

Command assign_frame(const std::string& name) {
  return make(Op::kAssignFrame, {label(name)}, {1});
}

Command contact(const std::string& feature1, const std::string& feature2) {
  return make(Op::kContact, {word(feature1), word(feature2)}, {2});
}

Command tolerance(double eps_p_m, double eps_o_rad, double max_p_m, double max_o_rad) {
  return make(Op::kTolerance, {number(eps_p_m), number(eps_o_rad), number(max_p_m),
                               number(max_o_rad)},
              {2, 2});
}

Command grasp(const std::string& feature1, const std::string& feature2) {
  return make(Op::kGrasp, {label(feature1), label(feature2)}, {2});
}

Command release() { return make(Op::kRelease, {}, {0}); }

Command insert(const std::string& peg, const std::string& hole, double ax, double ay, double az,
               double depth_m, double clearance_m) {
  return make(Op::kInsert,
              {label(peg), label(hole), vector(ax, ay, az), number(depth_m), number(clearance_m),
               force_scalar(scalar(1.0, "F_push"))},
              {2, 1, 2, 1});
}

}  // namespace teleprog::cmdgen::build
