#include "common/transport/command_codec.h"

#include "common/transport/detail/byte_codec.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace teleprog::transport {
namespace {

// Order is part of the encoding: append only.
const std::vector<std::string> kDictionary = {
    // Appendix B constructs and the extensions of docs/command_language.md.
    "LabelVector", "LabelNormal", "LabelContactPt", "TrackContactPt", "CreateFrame", "AssignFrame",
    "AssignMode", "Force", "Velocity", "Time", "GuardPosition", "GuardForce", "GuardAcceleration",
    "Move", "Slide", "Pivot", "Grasp", "Release", "Contact", "FreeSpace", "Tolerance", "Insert",
    // Symbolic forces (App. B.5), predefined frames, feature types, the link check.
    "F_slide", "F_push", "F_contact", "F_stick", "KB", "WST", "vertex", "edge", "face", "Ping",
    // Labels the command generator names (v1.., cp1.., tf1..): the first few of each.
    "v1", "v2", "v3", "v4", "v5", "v6", "v7", "v8", "v9", "tf1", "tf2", "tf3", "tf4", "tf5",
    "cp1", "cp2", "cp3", "n1", "n2", "n3"};

constexpr std::uint64_t kSelectionCodes = 126;  // P/F lists of 1..6 entries: 2 + 4 + ... + 64
const detail::Dictionary kWords{kDictionary, kSelectionCodes};

// "P,F,F" -> its selection code (n = 3, mask = 0b110), counted from the first extra code;
// nullopt for anything else.
std::optional<std::uint64_t> selection_code(const std::string& s) {
  if (s.size() % 2 == 0 || s.size() > 11) return std::nullopt;
  const std::size_t n = (s.size() + 1) / 2;
  std::uint64_t mask = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = s[2 * i];
    if (c != 'P' && c != 'F') return std::nullopt;
    if (i + 1 < n && s[2 * i + 1] != ',') return std::nullopt;
    if (c == 'F') mask |= std::uint64_t{1} << i;
  }
  return (std::uint64_t{1} << n) - 2 + mask;
}

std::string selection_list(std::uint64_t selection) {
  const std::uint64_t code = selection + 2;  // = 2^n + mask, 2 <= code < 128
  std::size_t n = 0;
  while ((std::uint64_t{2} << n) <= code) ++n;  // n = floor(log2(code))
  const std::uint64_t mask = code - (std::uint64_t{1} << n);
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) s += ',';
    s += (mask >> i & 1) ? 'F' : 'P';
  }
  return s;
}

// ---- writing ----

class Writer : public detail::ByteWriter {
 public:
  void string(const std::string& s) {
    if (!s.empty()) {
      for (const auto& word : kDictionary) {
        if (word == s) return detail::ByteWriter::string(s, kWords);
      }
      if (const auto code = selection_code(s)) return varint(kWords.first_extra_code() + *code);
    }
    detail::ByteWriter::string(s, kWords);
  }
};

void write_count_nibble(std::uint64_t count, std::uint8_t& nibble, std::vector<std::uint64_t>& extra) {
  if (count < 15) {
    nibble = static_cast<std::uint8_t>(count);
  } else {
    nibble = 15;
    extra.push_back(count);
  }
}

void write_command(Writer& w, const WireCommand& c, bool explicit_seq) {
  if (explicit_seq) w.varint(c.seq);
  w.string(c.op);
  std::uint8_t args = 0, groups = 0;
  std::vector<std::uint64_t> extra;
  write_count_nibble(c.args.size(), args, extra);
  write_count_nibble(c.groups.size(), groups, extra);
  w.byte(static_cast<std::uint8_t>(args | groups << 4));
  for (const auto e : extra) w.varint(e);
  for (const auto g : c.groups) w.varint(g);
  for (const auto& a : c.args) {
    bool symbols = false;
    for (const auto& s : a.scalars) symbols = symbols || !s.symbol.empty();
    const bool strings = !a.text.empty() || !a.frame.empty();
    const std::size_t n = a.scalars.size();
    std::uint8_t head = static_cast<std::uint8_t>(static_cast<std::uint8_t>(a.kind) & 0x7);
    head |= static_cast<std::uint8_t>((n < 7 ? n : 7) << 3);
    if (symbols) head |= 0x40;
    if (strings) head |= 0x80;
    w.byte(head);
    if (n >= 7) w.varint(n);
    for (const auto& s : a.scalars) {
      w.number(s.coef);
      if (symbols) w.string(s.symbol);
    }
    if (strings) {
      w.string(a.text);
      w.string(a.frame);
    }
  }
}

// ---- reading ----

class Reader : public detail::ByteReader {
 public:
  using detail::ByteReader::ByteReader;
  bool string(std::string& s) {
    std::optional<std::uint64_t> selection;
    if (!detail::ByteReader::string(s, kWords, &selection)) return false;
    if (selection) s = selection_list(*selection);
    return true;
  }
};

bool read_arg(Reader& r, CommandArg& a) {
  std::uint8_t head = 0;
  if (!r.byte(head, "argument")) return false;
  const std::uint8_t kind = head & 0x7;
  if (kind > static_cast<std::uint8_t>(CommandArg::Kind::kList)) {
    return r.fail("unknown argument kind " + std::to_string(kind));
  }
  a.kind = static_cast<CommandArg::Kind>(kind);
  std::uint64_t n = 0;
  if (!r.count(static_cast<std::uint8_t>((head >> 3 & 0x7) == 7 ? 15 : head >> 3 & 0x7), n,
               kMaxScalarsPerArg, "scalars")) {
    return false;
  }
  a.scalars.resize(n);
  for (auto& s : a.scalars) {
    if (!r.number(s.coef)) return false;
    if ((head & 0x40) && !r.string(s.symbol)) return false;
  }
  if (head & 0x80) return r.string(a.text) && r.string(a.frame);
  return true;
}

bool read_command(Reader& r, WireCommand& c, bool explicit_seq) {
  if (explicit_seq && !r.varint(c.seq, "command seq")) return false;
  if (!r.string(c.op)) return false;
  std::uint8_t counts = 0;
  if (!r.byte(counts, "command counts")) return false;
  std::uint64_t args = 0, groups = 0;
  if (!r.count(counts & 0xf, args, kMaxArgsPerCommand, "arguments")) return false;
  if (!r.count(counts >> 4, groups, kMaxGroupsPerCommand, "groups")) return false;
  c.groups.resize(groups);
  for (auto& g : c.groups) {
    std::uint64_t v = 0;
    if (!r.varint(v, "group size")) return false;
    if (v > kMaxArgsPerCommand) return r.fail("group of " + std::to_string(v) + " arguments");
    g = static_cast<std::uint32_t>(v);
  }
  c.args.resize(args);
  for (auto& a : c.args) {
    if (!read_arg(r, a)) return false;
  }
  return true;
}

}  // namespace

std::vector<std::uint8_t> pack_stream_body(const CommandStream& stream) {
  bool consecutive = true;
  for (std::size_t i = 0; i < stream.commands.size(); ++i) {
    consecutive = consecutive && stream.commands[i].seq == stream.first_seq + i;
  }
  Writer w;
  w.varint(stream.stream_id);
  w.varint(stream.first_seq);
  w.byte(static_cast<std::uint8_t>((stream.closes_stream ? 1 : 0) | (stream.retransmission ? 2 : 0) |
                                   (consecutive ? 0 : 4)));
  w.varint(stream.commands.size());
  for (const auto& c : stream.commands) write_command(w, c, !consecutive);
  return w.take();
}

UnpackedStream unpack_stream_body(const std::vector<std::uint8_t>& bytes) {
  UnpackedStream out;
  Reader r(bytes);
  CommandStream s;
  std::uint8_t flags = 0;
  std::uint64_t count = 0;
  if (r.varint(s.stream_id, "stream id") && r.varint(s.first_seq, "first seq") &&
      r.byte(flags, "flags") && r.count(15, count, kMaxCommandsPerMessage, "commands")) {
    if (flags > 7) r.fail("unknown flags " + std::to_string(flags));
    s.closes_stream = flags & 1;
    s.retransmission = flags & 2;
    const bool explicit_seq = flags & 4;
    s.commands.resize(r.failed() ? 0 : count);
    for (std::size_t i = 0; i < s.commands.size(); ++i) {
      s.commands[i].seq = s.first_seq + i;
      if (!read_command(r, s.commands[i], explicit_seq)) break;
    }
    if (!r.failed() && !r.at_end()) {
      r.fail(std::to_string(bytes.size() - r.pos()) + " trailing bytes after the last command");
    }
  }
  if (r.failed()) {
    out.error = r.error();
  } else {
    out.stream = std::move(s);
  }
  return out;
}

std::string packing_error(const CommandStream& stream) {
  const auto over = [](const std::string& field, std::size_t n, std::size_t bound) {
    if (n <= bound) return std::string();
    return field + ": " + std::to_string(n) + " elements exceed the bound of " +
           std::to_string(bound);
  };
  std::string e = over("commands", stream.commands.size(), kMaxCommandsPerMessage);
  for (std::size_t i = 0; i < stream.commands.size() && e.empty(); ++i) {
    const WireCommand& c = stream.commands[i];
    const std::string at = "commands[" + std::to_string(i) + "]";
    e = over(at + ".args", c.args.size(), kMaxArgsPerCommand);
    if (e.empty()) e = over(at + ".groups", c.groups.size(), kMaxGroupsPerCommand);
    for (std::size_t g = 0; g < c.groups.size() && e.empty(); ++g) {
      if (c.groups[g] > kMaxArgsPerCommand) {
        e = at + ".groups[" + std::to_string(g) + "]: a group of " + std::to_string(c.groups[g]) +
            " arguments exceeds the bound of " + std::to_string(kMaxArgsPerCommand);
      }
    }
    for (std::size_t j = 0; j < c.args.size() && e.empty(); ++j) {
      e = over(at + ".args[" + std::to_string(j) + "].scalars", c.args[j].scalars.size(),
               kMaxScalarsPerArg);
    }
  }
  return e;
}

const std::vector<std::string>& codec_dictionary() { return kDictionary; }

}  // namespace teleprog::transport
