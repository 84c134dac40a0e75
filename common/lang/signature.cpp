#include "common/lang/signature.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

namespace teleprog::lang {

namespace {

constexpr std::array<const char*, kOpCount> kOpNames = {
    "LabelVector", "LabelNormal",   "LabelContactPt", "TrackContactPt", "CreateFrame",
    "AssignFrame", "AssignMode",    "Force",          "Velocity",       "Time",
    "GuardPosition", "GuardForce",  "GuardAcceleration", "Move",        "Slide",
    "Pivot",       "Grasp",         "Release",        "Contact",        "FreeSpace",
    "Tolerance",   "Insert",
};

std::vector<Signature> make_signatures() {
  using S = Slot;
  using Q = Quantity;
  std::vector<Signature> t;
  t.push_back({Op::kLabelVector, {{{S::kNewLabel, "<label>"}, {S::kVector, "v", Q::kLength}}},
               "LabelVector (<label>, v)"});
  t.push_back({Op::kLabelNormal, {{{S::kNewLabel, "<label>"}}}, "LabelNormal (<label>)"});
  t.push_back({Op::kLabelContactPt, {{{S::kNewLabel, "<label>"}}}, "LabelContactPt (<label>)"});
  t.push_back({Op::kTrackContactPt, {{{S::kNewLabel, "<label>"}}}, "TrackContactPt (<label>)"});
  t.push_back({Op::kCreateFrame,
               {{{S::kFramedLabel, "<name>:<ref-fm>"}},
                {{S::kFramedLabel, "<origin>:<ref-fm>"}},
                {{S::kFramedLabel, "<x-axis>:<ref-fm>"}},
                {{S::kFramedLabel, "<y-axis>:<ref-fm>"}, {S::kFramedLabel, "<z-axis>:<ref-fm>"}}},
               "CreateFrame (<name>:<ref-fm>; <origin>:<ref-fm>; <x-axis>:<ref-fm>; "
               "<y-axis>:<ref-fm>, <z-axis>:<ref-fm>)"});
  t.push_back({Op::kAssignFrame, {{{S::kFrameRef, "<name>"}}}, "AssignFrame (<name>)"});
  t.push_back({Op::kAssignMode, {{{S::kSelection, "X"}}},
               "AssignMode (X, X, X, X, X, X) with X in {P, F}"});
  t.push_back({Op::kForce, {{{S::kForceVector, "f", Q::kForce}, {S::kForceVector, "tau", Q::kTorque}}},
               "Force (f, tau)"});
  t.push_back({Op::kVelocity, {{{S::kVector, "v", Q::kSpeed}, {S::kVector, "omega", Q::kAngularSpeed}}},
               "Velocity (v, omega)"});
  t.push_back({Op::kTime, {{{S::kNumber, "t", Q::kTime}}}, "Time (t)"});
  t.push_back({Op::kGuardPosition, {{{S::kVector, "p", Q::kLength}, {S::kVector, "o", Q::kAngle}}},
               "GuardPosition (p, o)"});
  t.push_back({Op::kGuardForce, {{{S::kForceVector, "f", Q::kForce}, {S::kForceVector, "tau", Q::kTorque}}},
               "GuardForce (f, tau)"});
  t.push_back({Op::kGuardAcceleration, {{{S::kVector, "a", Q::kAcceleration}, {S::kVector, "alpha", Q::kAngularAcceleration}}},
               "GuardAcceleration (a, alpha)"});
  t.push_back({Op::kMove, {{{S::kVector, "p", Q::kLength}, {S::kVector, "o", Q::kAngle}}}, "Move (p, o)"});
  t.push_back({Op::kSlide, {{{S::kVector, "p", Q::kLength}}}, "Slide (p)"});
  t.push_back({Op::kPivot,
               {{{S::kFeatureType, "<feature1>"}, {S::kFeatureType, "<feature2>"}},
                {{S::kNumber, "<dim>", Q::kLength}},
                {{S::kVector, "o", Q::kAngle}}},
               "Pivot (<feature1>, <feature2>; <dim>; o)"});
  t.push_back({Op::kGrasp,
               {{{S::kFeatureLabel, "<feature1>"}, {S::kFeatureLabel, "<feature2>"}}},
               "Grasp (<feature1>, <feature2>)"});
  t.push_back({Op::kRelease, {{}}, "Release ()"});
  t.push_back({Op::kContact,
               {{{S::kFeatureType, "<feature1>"}, {S::kFeatureType, "<feature2>"}}},
               "Contact (<feature1>, <feature2>)"});
  t.push_back({Op::kFreeSpace, {{}}, "FreeSpace ()"});
  t.push_back({Op::kTolerance,
               {{{S::kNumber, "eps_p", Q::kLength}, {S::kNumber, "eps_o", Q::kAngle}},
                {{S::kNumber, "max_guard_p", Q::kLength}, {S::kNumber, "max_guard_o", Q::kAngle}}},
               "Tolerance (eps_p, eps_o; max_guard_p, max_guard_o)"});
  t.push_back({Op::kInsert,
               {{{S::kFeatureLabel, "<peg>"}, {S::kFeatureLabel, "<hole>"}},
                {{S::kVector, "axis", Q::kDirection}},
                {{S::kNumber, "depth", Q::kLength}, {S::kNumber, "clearance", Q::kLength}},
                {{S::kForceScalar, "force", Q::kForce}}},
               "Insert (<peg>, <hole>; axis; depth, clearance; force)"});
  return t;
}

const char* describe(Slot slot) {
  switch (slot) {
    case Slot::kNumber: return "a number";
    case Slot::kForceScalar: return "a number or a symbolic force (e.g. F_push, 0.5*F_stick)";
    case Slot::kVector: return "a vector <x, y, z> of numbers, 0 (the zero vector) or a vector label";
    case Slot::kForceVector:
      return "a vector <x, y, z> of numbers or symbolic forces, or 0 (the zero vector)";
    case Slot::kNewLabel: return "a label (without a reference frame)";
    case Slot::kFramedLabel: return "label:frame";
    case Slot::kFrameRef: return "a frame label (without a reference frame)";
    case Slot::kFeatureType: return "one of vertex, edge, face";
    case Slot::kFeatureLabel: return "a feature label (without a reference frame)";
    case Slot::kSelection: return "six of P or F";
  }
  return "?";
}

std::string symbol_list() {
  std::string out;
  for (const auto& s : symbolic_forces()) {
    if (!out.empty()) out += ", ";
    out += s.name;
  }
  return out;
}

std::string format_limit(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// "" when the scalar is acceptable in a numeric (allow_symbol=false) or force position.
std::string check_scalar(const Scalar& s, bool allow_symbol, Quantity quantity) {
  if (!std::isfinite(s.coef)) return "is not a finite number";
  const QuantityLimit limit = limit_of(quantity);
  if (std::abs(s.coef) > limit.max_abs) {
    return "is " + format_limit(s.coef) + ", beyond the limit |x| <= " + format_limit(limit.max_abs) +
           (*limit.unit ? std::string(" ") + limit.unit : std::string()) +
           " (docs/command_language.md, magnitude limits)";
  }
  if (s.symbol.empty()) return "";
  if (!allow_symbol) {
    return "must be a number; the symbol '" + s.symbol +
           "' is allowed only in force arguments (Force, GuardForce, Insert force)";
  }
  if (!is_symbolic_force(s.symbol)) {
    return "uses the unknown symbolic force '" + s.symbol + "' (known: " + symbol_list() + ")";
  }
  return "";
}

bool unused_empty(const Arg& a, bool scalars, bool text, bool frame, bool words) {
  return (scalars || a.scalars.empty()) && (text || a.text.empty()) &&
         (frame || a.frame.empty()) && (words || a.words.empty());
}

std::string bad(Op op, const SlotSpec& spec, const std::string& what) {
  return std::string(op_name(op)) + ": " + spec.name + " " + what;
}

std::string must_be(Op op, const SlotSpec& spec) {
  return bad(op, spec, std::string("must be ") + describe(spec.slot));
}

std::size_t levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const auto ca = std::tolower(static_cast<unsigned char>(a[i - 1]));
      const auto cb = std::tolower(static_cast<unsigned char>(b[j - 1]));
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca == cb ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool same_scalars(const std::vector<Scalar>& a, const std::vector<Scalar>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_bits(a[i].coef, b[i].coef) || a[i].symbol != b[i].symbol) return false;
  }
  return true;
}

}  // namespace

std::string format(const Diagnostic& d) {
  std::string out;
  if (!d.file.empty()) out = d.file + ":";
  return out + std::to_string(d.pos.line) + ":" + std::to_string(d.pos.col) + ": " + d.message;
}

const char* op_name(Op op) {
  const auto i = static_cast<std::size_t>(op);
  return i < kOpNames.size() ? kOpNames[i] : "?";
}

bool op_from_name(const std::string& name, Op& op) {
  for (std::size_t i = 0; i < kOpNames.size(); ++i) {
    if (name == kOpNames[i]) {
      op = static_cast<Op>(i);
      return true;
    }
  }
  return false;
}

QuantityLimit limit_of(Quantity q) {
  constexpr double kTwoPi = 6.283185307179586;
  switch (q) {
    case Quantity::kNone: return {std::numeric_limits<double>::infinity(), ""};
    case Quantity::kLength: return {10.0, "m"};
    case Quantity::kAngle: return {kTwoPi, "rad"};
    case Quantity::kSpeed: return {10.0, "m/s"};
    case Quantity::kAngularSpeed: return {100.0, "rad/s"};
    case Quantity::kAcceleration: return {1000.0, "m/s^2"};
    case Quantity::kAngularAcceleration: return {10000.0, "rad/s^2"};
    case Quantity::kForce: return {10000.0, "N"};
    case Quantity::kTorque: return {1000.0, "N m"};
    case Quantity::kTime: return {3600.0, "s"};
    case Quantity::kDirection: return {1000.0, ""};
  }
  return {std::numeric_limits<double>::infinity(), ""};
}

const Signature& signature(Op op) {
  static const std::vector<Signature> table = make_signatures();
  return table.at(static_cast<std::size_t>(op));
}

const std::vector<SymbolInfo>& symbolic_forces() {
  static const std::vector<SymbolInfo> table = {
      {"F_slide", "keeps contact while sliding (overcomes no more than needed; §8.3)"},
      {"F_push", "pushes or preloads along a position-controlled direction (B.2, B.5)"},
      {"F_contact", "establishes and holds a contact, e.g. the guard of a guarded approach"},
      {"F_stick", "keeps the contact point stuck (no slip) while pivoting (§8.4.2)"},
  };
  return table;
}

bool is_symbolic_force(const std::string& name) {
  for (const auto& s : symbolic_forces()) {
    if (name == s.name) return true;
  }
  return false;
}

bool is_predefined_frame(const std::string& name) {
  return name == kBaseFrame || name == kWristFrame;
}

bool is_identifier(const std::string& text) {
  if (text.empty()) return false;
  const auto alpha = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
  };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(text[0])) return false;
  for (std::size_t i = 1; i < text.size(); ++i) {
    const char c = text[i];
    if (alpha(c) || digit(c)) continue;
    if (c == '.' && i + 1 < text.size() && (alpha(text[i + 1]) || digit(text[i + 1]))) continue;
    return false;
  }
  return true;
}

bool is_feature_type(const std::string& word) {
  return word == "vertex" || word == "edge" || word == "face";
}

std::string check_arg(Op op, const SlotSpec& spec, const Arg& a) {
  using F = Arg::Form;
  switch (spec.slot) {
    case Slot::kNumber:
    case Slot::kForceScalar: {
      if (a.form != F::kScalar || a.scalars.size() != 1 || !unused_empty(a, true, false, false, false))
        return must_be(op, spec);
      const auto m = check_scalar(a.scalars[0], spec.slot == Slot::kForceScalar, spec.quantity);
      return m.empty() ? "" : bad(op, spec, m);
    }
    case Slot::kVector:
    case Slot::kForceVector: {
      const bool force = spec.slot == Slot::kForceVector;
      if (a.form == F::kScalar) {
        if (a.scalars.size() != 1 || !unused_empty(a, true, false, false, false))
          return must_be(op, spec);
        const auto& s = a.scalars[0];
        if (!std::isfinite(s.coef)) return bad(op, spec, "is not a finite number");
        if (!s.symbol.empty() || s.coef != 0.0) {
          return bad(op, spec, std::string("must be ") + describe(spec.slot) +
                                   "; a single scalar is accepted only as 0");
        }
        return "";
      }
      if (a.form == F::kVector) {
        if (!unused_empty(a, true, false, false, false)) return must_be(op, spec);
        if (a.scalars.size() != kVectorSize) {
          return bad(op, spec, "must have 3 elements <x, y, z>, got " +
                                   std::to_string(a.scalars.size()));
        }
        for (std::size_t i = 0; i < a.scalars.size(); ++i) {
          const auto m = check_scalar(a.scalars[i], force, spec.quantity);
          if (!m.empty()) return bad(op, spec, "element " + std::to_string(i + 1) + " " + m);
        }
        return "";
      }
      if (a.form == F::kLabel && !force) {
        if (!unused_empty(a, false, true, true, false) || !is_identifier(a.text))
          return must_be(op, spec);
        if (!a.frame.empty()) {
          return bad(op, spec, "is the label '" + a.text + "' with a reference frame; here " +
                                   "labels take none (they are given in the current task frame)");
        }
        return "";
      }
      return must_be(op, spec);
    }
    case Slot::kNewLabel:
    case Slot::kFrameRef:
    case Slot::kFeatureLabel:
      if (a.form != F::kLabel || !unused_empty(a, false, true, true, false) ||
          !is_identifier(a.text))
        return must_be(op, spec);
      if (!a.frame.empty()) {
        return bad(op, spec, "takes no reference frame (got '" + a.text + ":" + a.frame + "')");
      }
      return "";
    case Slot::kFramedLabel:
      if (a.form != F::kLabel || !unused_empty(a, false, true, true, false) ||
          !is_identifier(a.text))
        return must_be(op, spec);
      if (a.frame.empty()) {
        return bad(op, spec, "needs a reference frame: write '" + a.text + ":KB' or similar");
      }
      if (!is_identifier(a.frame)) return must_be(op, spec);
      return "";
    case Slot::kFeatureType:
      if (a.form != F::kWord || !unused_empty(a, false, true, false, false))
        return must_be(op, spec);
      if (!is_feature_type(a.text)) {
        return bad(op, spec, "must be one of vertex, edge, face (got '" + a.text + "')");
      }
      return "";
    case Slot::kSelection:
      if (a.form != F::kList || !unused_empty(a, false, false, false, true))
        return must_be(op, spec);
      if (a.words.size() != kSelectionSize) {
        return std::string(op_name(op)) + ": needs exactly 6 entries of P or F, got " +
               std::to_string(a.words.size());
      }
      for (std::size_t i = 0; i < a.words.size(); ++i) {
        if (a.words[i] != "P" && a.words[i] != "F") {
          return std::string(op_name(op)) + ": entry " + std::to_string(i + 1) +
                 " must be P (position) or F (force), got '" + a.words[i] + "'";
        }
      }
      return "";
  }
  return must_be(op, spec);
}

bool check_shape(const Command& c, std::vector<ShapeProblem>& problems) {
  const auto before = problems.size();
  const auto& sig = signature(c.op);
  if (c.groups.size() != sig.groups.size()) {
    problems.push_back({c.pos, std::string(op_name(c.op)) + ": expected " +
                                   std::to_string(sig.groups.size()) +
                                   " ';'-separated group(s), got " +
                                   std::to_string(c.groups.size()) + "; form: " + sig.summary});
    return false;
  }
  std::size_t total = 0;
  for (std::size_t g = 0; g < sig.groups.size(); ++g) {
    if (c.groups[g] != sig.groups[g].size()) {
      problems.push_back({c.pos, std::string(op_name(c.op)) + ": group " + std::to_string(g + 1) +
                                     " takes " + std::to_string(sig.groups[g].size()) +
                                     " argument(s), got " + std::to_string(c.groups[g]) +
                                     "; form: " + sig.summary});
      return false;
    }
    total += c.groups[g];
  }
  if (c.args.size() != total) {
    problems.push_back({c.pos, std::string(op_name(c.op)) + ": expected " + std::to_string(total) +
                                   " argument(s), got " + std::to_string(c.args.size())});
    return false;
  }
  std::size_t i = 0;
  for (const auto& group : sig.groups) {
    for (const auto& spec : group) {
      const auto m = check_arg(c.op, spec, c.args[i]);
      if (!m.empty()) problems.push_back({c.args[i].pos, m});
      ++i;
    }
  }
  return problems.size() == before;
}

std::string suggest_op(const std::string& name) {
  std::string best;
  std::size_t best_d = 3;  // suggest only within two edits
  for (const char* candidate : kOpNames) {
    const auto d = levenshtein(name, candidate);
    if (d < best_d) {
      best_d = d;
      best = candidate;
    }
  }
  return best;
}

bool equivalent(const Command& a, const Command& b) {
  if (a.op != b.op || a.seq != b.seq || a.groups != b.groups || a.args.size() != b.args.size())
    return false;
  for (std::size_t i = 0; i < a.args.size(); ++i) {
    const auto& x = a.args[i];
    const auto& y = b.args[i];
    if (x.form != y.form || x.text != y.text || x.frame != y.frame || x.words != y.words ||
        !same_scalars(x.scalars, y.scalars))
      return false;
  }
  return true;
}

bool equivalent(const Stream& a, const Stream& b) {
  if (a.id != b.id || a.first_seq != b.first_seq || a.commands.size() != b.commands.size())
    return false;
  for (std::size_t i = 0; i < a.commands.size(); ++i) {
    if (!equivalent(a.commands[i], b.commands[i])) return false;
  }
  return true;
}

bool equivalent(const Program& a, const Program& b) {
  if (a.streams.size() != b.streams.size()) return false;
  for (std::size_t i = 0; i < a.streams.size(); ++i) {
    if (!equivalent(a.streams[i], b.streams[i])) return false;
  }
  return true;
}

}  // namespace teleprog::lang
