#include "common/lang/printer.h"

#include <charconv>

namespace teleprog::lang {

std::string format_number(double value) {
  // Shortest round-trip digits; plain decimals in the range people write (0.0001, 250), the
  // exponent form outside it (1e-07, 1e+20). Either reads back to the same double.
  char buf[400];
  const double magnitude = value < 0 ? -value : value;
  const bool plain = magnitude == 0.0 || (magnitude >= 1e-5 && magnitude < 1e15);
  const auto r = std::to_chars(buf, buf + sizeof buf, value,
                               plain ? std::chars_format::fixed : std::chars_format::scientific);
  return std::string(buf, r.ptr);
}

std::string format_scalar(const Scalar& s) {
  if (s.symbol.empty()) return format_number(s.coef);
  if (s.coef == 1.0) return s.symbol;
  if (s.coef == -1.0) return "-" + s.symbol;
  return format_number(s.coef) + "*" + s.symbol;
}

std::string format_arg(const Arg& a) {
  switch (a.form) {
    case Arg::Form::kScalar:
      return a.scalars.empty() ? std::string("0") : format_scalar(a.scalars[0]);
    case Arg::Form::kVector: {
      std::string out = "<";
      for (std::size_t i = 0; i < a.scalars.size(); ++i) {
        if (i > 0) out += ", ";
        out += format_scalar(a.scalars[i]);
      }
      return out + ">";
    }
    case Arg::Form::kLabel:
      return a.frame.empty() ? a.text : a.text + ":" + a.frame;
    case Arg::Form::kWord:
      return a.text;
    case Arg::Form::kList: {
      std::string out;
      for (std::size_t i = 0; i < a.words.size(); ++i) {
        if (i > 0) out += ", ";
        out += a.words[i];
      }
      return out;
    }
  }
  return "?";
}

std::string print(const Command& c) {
  std::string out = std::string(op_name(c.op)) + " (";
  std::size_t i = 0;
  for (std::size_t g = 0; g < c.groups.size(); ++g) {
    if (g > 0) out += "; ";
    for (std::uint32_t k = 0; k < c.groups[g] && i < c.args.size(); ++k, ++i) {
      if (k > 0) out += ", ";
      out += format_arg(c.args[i]);
    }
  }
  // Arguments beyond the groups (a malformed AST) are still shown rather than dropped.
  for (; i < c.args.size(); ++i) out += (i > 0 ? ", " : "") + format_arg(c.args[i]);
  return out + ")";
}

namespace {

void comments(std::string& out, const std::vector<std::string>& lines, const char* indent) {
  for (const auto& line : lines) {
    out += line == kBlankLine ? std::string("\n") : indent + std::string("#") + line + "\n";
  }
}

void command_line(std::string& out, const Command& c, const char* indent) {
  comments(out, c.comments_before, indent);
  out += indent + print(c);
  if (c.has_trailing_comment) out += "  #" + c.trailing_comment;
  out += "\n";
}

}  // namespace

std::string print(const Program& p) {
  std::string out;
  bool first = true;
  for (const auto& s : p.streams) {
    if (s.implicit) {
      comments(out, s.comments_before, "");
      for (const auto& c : s.commands) command_line(out, c, "");
      comments(out, s.comments_at_end, "");
      continue;
    }
    if (!first) out += "\n";
    first = false;
    comments(out, s.comments_before, "");
    out += "Stream " + std::to_string(s.id) + " seq " + std::to_string(s.first_seq) + " {\n";
    for (const auto& c : s.commands) command_line(out, c, "  ");
    comments(out, s.comments_at_end, "  ");
    out += "}\n";
  }
  comments(out, p.trailing_comments, "");
  return out;
}

}  // namespace teleprog::lang
