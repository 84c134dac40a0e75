#include "common/lang/wire.h"

#include "common/lang/signature.h"

#include <stdexcept>

namespace teleprog::lang {

namespace {

using transport::CommandArg;

CommandArg arg_to_wire(const Arg& a) {
  CommandArg w;
  switch (a.form) {
    case Arg::Form::kScalar: w.kind = CommandArg::Kind::kScalar; break;
    case Arg::Form::kVector: w.kind = CommandArg::Kind::kVector; break;
    case Arg::Form::kLabel: w.kind = CommandArg::Kind::kLabel; break;
    case Arg::Form::kWord: w.kind = CommandArg::Kind::kWord; break;
    case Arg::Form::kList: w.kind = CommandArg::Kind::kList; break;
  }
  for (const auto& s : a.scalars) w.scalars.push_back({s.coef, s.symbol});
  w.text = a.text;
  w.frame = a.frame;
  if (a.form == Arg::Form::kList) {
    for (std::size_t i = 0; i < a.words.size(); ++i) w.text += (i > 0 ? "," : "") + a.words[i];
  }
  return w;
}

bool arg_from_wire(const CommandArg& w, Arg& a, std::string& error) {
  switch (w.kind) {
    case CommandArg::Kind::kScalar: a.form = Arg::Form::kScalar; break;
    case CommandArg::Kind::kVector: a.form = Arg::Form::kVector; break;
    case CommandArg::Kind::kLabel: a.form = Arg::Form::kLabel; break;
    case CommandArg::Kind::kWord: a.form = Arg::Form::kWord; break;
    case CommandArg::Kind::kList: a.form = Arg::Form::kList; break;
    default:
      error = "unknown argument kind " + std::to_string(static_cast<int>(w.kind));
      return false;
  }
  if (w.scalars.size() > kWireMaxScalars) {
    error = "an argument has " + std::to_string(w.scalars.size()) + " scalars (IDL bound " +
            std::to_string(kWireMaxScalars) + ")";
    return false;
  }
  for (const auto& s : w.scalars) a.scalars.push_back({s.coef, s.symbol});
  a.frame = w.frame;
  if (a.form == Arg::Form::kList) {
    // Split on ','; an empty text is an empty list (check_arg then rejects it).
    std::size_t start = 0;
    while (!w.text.empty()) {
      const auto comma = w.text.find(',', start);
      a.words.push_back(w.text.substr(start, comma == std::string::npos ? std::string::npos
                                                                        : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  } else {
    a.text = w.text;
  }
  return true;
}

}  // namespace

transport::WireCommand to_wire(const Command& c) {
  transport::WireCommand w;
  w.seq = c.seq;
  w.op = op_name(c.op);
  for (const auto& a : c.args) w.args.push_back(arg_to_wire(a));
  if (signature(c.op).groups.size() > 1) w.groups = c.groups;
  return w;
}

Decoded<Command> from_wire(const transport::WireCommand& w) {
  Decoded<Command> out;
  Command c;
  c.seq = w.seq;
  if (!op_from_name(w.op, c.op)) {
    out.error = "unknown op '" + w.op + "'";
    return out;
  }
  if (w.args.size() > kWireMaxArgs || w.groups.size() > kWireMaxGroups) {
    out.error = w.op + ": " + std::to_string(w.args.size()) + " args / " +
                std::to_string(w.groups.size()) + " groups exceed the IDL bounds";
    return out;
  }
  if (w.groups.empty()) {
    c.groups = {static_cast<std::uint32_t>(w.args.size())};
  } else {
    c.groups = w.groups;
  }
  std::uint64_t total = 0;
  for (const auto g : c.groups) total += g;
  if (total != w.args.size()) {
    out.error = w.op + ": groups add up to " + std::to_string(total) + " arguments but " +
                std::to_string(w.args.size()) + " are present";
    return out;
  }
  for (std::size_t i = 0; i < w.args.size(); ++i) {
    Arg a;
    std::string e;
    if (!arg_from_wire(w.args[i], a, e)) {
      out.error = w.op + ": argument " + std::to_string(i + 1) + ": " + e;
      return out;
    }
    c.args.push_back(std::move(a));
  }
  std::vector<ShapeProblem> problems;
  if (!check_shape(c, problems)) {
    for (const auto& p : problems) out.error += (out.error.empty() ? "" : "; ") + p.message;
    return out;
  }
  out.value = std::move(c);
  return out;
}

transport::CommandStream to_wire(const Stream& s) {
  if (s.commands.size() > kWireMaxCommands) {
    throw std::length_error("to_wire: stream " + std::to_string(s.id) + " holds " +
                            std::to_string(s.commands.size()) + " commands (IDL bound " +
                            std::to_string(kWireMaxCommands) + ")");
  }
  transport::CommandStream w;
  w.stream_id = s.id;
  w.first_seq = s.first_seq;
  w.closes_stream = true;
  for (const auto& c : s.commands) w.commands.push_back(to_wire(c));
  return w;
}

Decoded<Stream> from_wire(const transport::CommandStream& w) {
  Decoded<Stream> out;
  if (w.commands.size() > kWireMaxCommands) {
    out.error = "stream " + std::to_string(w.stream_id) + " holds " +
                std::to_string(w.commands.size()) + " commands (IDL bound " +
                std::to_string(kWireMaxCommands) + ")";
    return out;
  }
  Stream s;
  s.id = w.stream_id;
  s.first_seq = w.first_seq;
  for (std::size_t i = 0; i < w.commands.size(); ++i) {
    if (w.commands[i].seq != w.first_seq + i) {
      out.error = "stream " + std::to_string(w.stream_id) + ": command " + std::to_string(i + 1) +
                  " has seq " + std::to_string(w.commands[i].seq) + ", expected " +
                  std::to_string(w.first_seq + i);
      return out;
    }
    auto c = from_wire(w.commands[i]);
    if (!c.ok()) {
      out.error = "stream " + std::to_string(w.stream_id) + ", seq " +
                  std::to_string(w.commands[i].seq) + ": " + c.error;
      return out;
    }
    s.commands.push_back(std::move(*c.value));
  }
  out.value = std::move(s);
  return out;
}

}  // namespace teleprog::lang
