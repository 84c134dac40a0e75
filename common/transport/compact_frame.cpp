#include "common/transport/compact_frame.h"

#include "common/transport/command_codec.h"
#include "common/transport/detail/byte_codec.h"

#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace teleprog::transport {
namespace {

using detail::ByteReader;
using detail::ByteWriter;

// Order is part of the encoding: append only. The controller's terminations, the interpreter's
// and the link check's, the environment update reasons, the interpreter's alert codes.
const std::vector<std::string> kWords = {
    "none", "completed", "guard", "guard not met", "safety hold", "safety comply", "unreachable",
    "grasp failed", "timeout", "rejected", "applied", "inserted", "pong", "execution_error",
    "contact", "request", "error", "aborted", "aborted by the operator", "link_lost",
    "workcell_restarted", "interrupted"};
const detail::Dictionary kDictionary{kWords, 0};

constexpr std::uint8_t kFlag0 = 1 << 3, kFlag1 = 1 << 4, kFlag2 = 1 << 5, kFlag3 = 1 << 6;

bool is_identity(const PoseValue& p) {
  return p.p_m == std::array<double, 3>{0, 0, 0} && p.q_wxyz == std::array<double, 4>{1, 0, 0, 0};
}
template <std::size_t N>
bool is_zero(const std::array<double, N>& v) {
  for (double x : v) {
    if (x != 0.0 || std::signbit(x)) return false;
  }
  return true;
}

void write_pose(ByteWriter& w, const PoseValue& p) {
  for (double x : p.p_m) w.raw(x);
  for (double x : p.q_wxyz) w.raw(x);
}
template <std::size_t N>
void write_raw(ByteWriter& w, const std::array<double, N>& v) {
  for (double x : v) w.raw(x);
}

std::uint8_t body(ByteWriter& w, const CommandStream& m) {
  const std::vector<std::uint8_t> b = pack_stream_body(m);
  for (auto x : b) w.byte(x);
  return 0;
}

std::uint8_t body(ByteWriter& w, const CommandStatus& m) {
  const bool strings = !m.termination.empty() || !m.reason.empty();
  const bool pose = !is_identity(m.achieved_pose), wrench = !is_zero(m.wrench_E), echo = m.echo_sent_s != 0.0;
  w.varint(m.stream_id);
  w.varint(m.seq);
  w.varint(m.index_in_stream);
  w.byte(static_cast<std::uint8_t>(m.state));
  w.varint(m.ack_seq);
  if (strings) {
    w.string(m.termination, kDictionary);
    w.string(m.reason, kDictionary);
  }
  if (pose) write_pose(w, m.achieved_pose);
  if (wrench) write_raw(w, m.wrench_E);
  if (echo) w.raw(m.echo_sent_s);
  return static_cast<std::uint8_t>((strings ? kFlag0 : 0) | (pose ? kFlag1 : 0) | (wrench ? kFlag2 : 0) |
                                   (echo ? kFlag3 : 0));
}

std::uint8_t body(ByteWriter& w, const WorkcellState& m) {
  const bool wrench = !is_zero(m.wrench_E);
  write_raw(w, m.q_rad);
  if (wrench) write_raw(w, m.wrench_E);
  write_pose(w, m.X_WE);
  w.byte(static_cast<std::uint8_t>(m.controller));
  w.varint(m.last_done_seq);
  w.varint(m.executing_seq);
  w.varint(m.queued_commands);
  w.number(m.gripper_width_m);
  // Usually the acknowledgement is the last done command and the hand is empty: both free then.
  const bool ack = m.ack_seq != m.last_done_seq;
  if (ack) w.varint(m.ack_seq);
  if (!m.grasped.empty()) w.string(m.grasped, kDictionary);
  return static_cast<std::uint8_t>((m.gripper_closed ? kFlag0 : 0) | (ack ? kFlag1 : 0) | (wrench ? kFlag2 : 0) |
                                   (m.grasped.empty() ? 0 : kFlag3));
}

void write_objects(ByteWriter& w, const std::vector<ObjectPose>& objects) {
  w.varint(objects.size());
  for (const auto& o : objects) {
    w.string(o.name, kDictionary);
    write_pose(w, o.X_WO);
    w.byte(o.sensed ? 1 : 0);
  }
}

std::uint8_t body(ByteWriter& w, const EnvironmentUpdate& m) {
  w.string(m.reason, kDictionary);
  w.varint(m.related_seq);
  write_objects(w, m.objects);
  return 0;
}

std::uint8_t body(ByteWriter& w, const Alert& m) {
  const bool pose = !is_identity(m.X_WE), wrench = !is_zero(m.wrench_E);
  w.byte(static_cast<std::uint8_t>(m.severity));
  w.string(m.code, kDictionary);
  w.string(m.message, kDictionary);
  w.varint(m.stream_id);
  w.varint(m.seq);
  if (pose) write_pose(w, m.X_WE);
  if (wrench) write_raw(w, m.wrench_E);
  // A remote error report (the contact and the site at the failure): the station's recovery
  // needs it, so slow links carry it too.
  const bool report = m.contact.in_contact || m.environment || !m.objects.empty();
  if (report) {
    w.byte(static_cast<std::uint8_t>((m.contact.in_contact ? 1 : 0) | (m.environment ? 2 : 0)));
    if (m.contact.in_contact) {
      write_raw(w, m.contact.p_W);
      write_raw(w, m.contact.n_W);
    }
    write_objects(w, m.objects);
  }
  return static_cast<std::uint8_t>((pose ? kFlag1 : 0) | (wrench ? kFlag2 : 0) | (report ? kFlag0 : 0));
}

std::uint8_t body(ByteWriter& w, const OperatorControl& m) {
  w.byte(static_cast<std::uint8_t>(m.kind));
  w.varint(m.stream_id);
  w.varint(m.seq);
  return 0;
}

std::uint8_t body(ByteWriter&, const LinkStatistics&) {
  throw std::invalid_argument("LinkStatistics: local to each site, it has no link frame");
}

// ---- reading ----

bool read_pose(ByteReader& r, PoseValue& p) {
  for (double& x : p.p_m) {
    if (!r.raw(x, "pose")) return false;
  }
  for (double& x : p.q_wxyz) {
    if (!r.raw(x, "pose")) return false;
  }
  return true;
}
template <std::size_t N>
bool read_raw(ByteReader& r, std::array<double, N>& v, const char* what) {
  for (double& x : v) {
    if (!r.raw(x, what)) return false;
  }
  return true;
}
template <typename T>
bool read_u32(ByteReader& r, T& out, const char* what) {
  std::uint64_t v = 0;
  if (!r.varint(v, what)) return false;
  if (v > 0xffffffffu) return r.fail(std::string(what) + " beyond 32 bits");
  out = static_cast<T>(v);
  return true;
}
bool read_enum(ByteReader& r, std::uint8_t& out, std::uint8_t last, const char* what) {
  if (!r.byte(out, what)) return false;
  if (out > last) return r.fail("unknown " + std::string(what) + " " + std::to_string(out));
  return true;
}

bool read(ByteReader& r, const std::vector<std::uint8_t>& bytes, std::uint8_t, CommandStream& m) {
  const std::vector<std::uint8_t> rest(bytes.begin() + static_cast<std::ptrdiff_t>(r.pos()), bytes.end());
  UnpackedStream s = unpack_stream_body(rest);
  if (!s.stream) return r.fail("command stream body: " + s.error);
  const Header h = m.header;
  m = std::move(*s.stream);
  m.header = h;
  r.skip_rest();
  return true;
}

bool read(ByteReader& r, const std::vector<std::uint8_t>&, std::uint8_t flags, CommandStatus& m) {
  std::uint8_t state = 0;
  if (!r.varint(m.stream_id, "stream id") || !r.varint(m.seq, "seq") ||
      !read_u32(r, m.index_in_stream, "index in stream") ||
      !read_enum(r, state, static_cast<std::uint8_t>(CommandStatus::State::kDiscarded), "status state") ||
      !r.varint(m.ack_seq, "ack seq")) {
    return false;
  }
  m.state = static_cast<CommandStatus::State>(state);
  if ((flags & kFlag0) && !(r.string(m.termination, kDictionary) && r.string(m.reason, kDictionary))) return false;
  if ((flags & kFlag1) && !read_pose(r, m.achieved_pose)) return false;
  if ((flags & kFlag2) && !read_raw(r, m.wrench_E, "wrench")) return false;
  return !(flags & kFlag3) || r.raw(m.echo_sent_s, "echo");
}

bool read(ByteReader& r, const std::vector<std::uint8_t>&, std::uint8_t flags, WorkcellState& m) {
  std::uint8_t controller = 0;
  if (!read_raw(r, m.q_rad, "joints")) return false;
  if ((flags & kFlag2) && !read_raw(r, m.wrench_E, "wrench")) return false;
  if (!read_pose(r, m.X_WE) ||
      !read_enum(r, controller, static_cast<std::uint8_t>(WorkcellState::Controller::kStopped), "controller") ||
      !r.varint(m.last_done_seq, "last done seq") || !r.varint(m.executing_seq, "executing seq") ||
      !read_u32(r, m.queued_commands, "queued commands") || !r.number(m.gripper_width_m)) {
    return false;
  }
  m.ack_seq = m.last_done_seq;
  if ((flags & kFlag1) && !r.varint(m.ack_seq, "ack seq")) return false;
  if ((flags & kFlag3) && !r.string(m.grasped, kDictionary)) return false;
  m.controller = static_cast<WorkcellState::Controller>(controller);
  m.gripper_closed = flags & kFlag0;
  return true;
}

bool read_objects(ByteReader& r, std::vector<ObjectPose>& objects) {
  std::uint64_t count = 0;
  if (!r.count(15, count, kMaxObjectsPerUpdate, "objects")) return false;
  objects.resize(count);
  for (auto& o : objects) {
    std::uint8_t sensed = 0;
    if (!r.string(o.name, kDictionary) || !read_pose(r, o.X_WO) || !read_enum(r, sensed, 1, "sensed flag")) {
      return false;
    }
    o.sensed = sensed == 1;
  }
  return true;
}

bool read(ByteReader& r, const std::vector<std::uint8_t>&, std::uint8_t, EnvironmentUpdate& m) {
  return r.string(m.reason, kDictionary) && r.varint(m.related_seq, "related seq") && read_objects(r, m.objects);
}

bool read(ByteReader& r, const std::vector<std::uint8_t>&, std::uint8_t flags, Alert& m) {
  std::uint8_t severity = 0;
  if (!read_enum(r, severity, static_cast<std::uint8_t>(Alert::Severity::kError), "severity") ||
      !r.string(m.code, kDictionary) || !r.string(m.message, kDictionary) || !r.varint(m.stream_id, "stream id") ||
      !r.varint(m.seq, "seq")) {
    return false;
  }
  m.severity = static_cast<Alert::Severity>(severity);
  if ((flags & kFlag1) && !read_pose(r, m.X_WE)) return false;
  if ((flags & kFlag2) && !read_raw(r, m.wrench_E, "wrench")) return false;
  if (!(flags & kFlag0)) return true;
  std::uint8_t report = 0;
  if (!read_enum(r, report, 3, "error report flags")) return false;
  m.contact.in_contact = report & 1;
  m.environment = report & 2;
  if (m.contact.in_contact &&
      (!read_raw(r, m.contact.p_W, "contact point") || !read_raw(r, m.contact.n_W, "contact normal"))) {
    return false;
  }
  return read_objects(r, m.objects);
}

bool read(ByteReader& r, const std::vector<std::uint8_t>&, std::uint8_t, OperatorControl& m) {
  std::uint8_t kind = 0;
  if (!read_enum(r, kind, static_cast<std::uint8_t>(OperatorControl::Kind::kPing), "control kind") ||
      !r.varint(m.stream_id, "stream id") || !r.varint(m.seq, "seq")) {
    return false;
  }
  m.kind = static_cast<OperatorControl::Kind>(kind);
  return true;
}

bool read(ByteReader& r, const std::vector<std::uint8_t>&, std::uint8_t, LinkStatistics&) {
  return r.fail("link statistics never cross the link");
}

template <std::size_t I = 0>
Message default_of(std::size_t index) {
  if constexpr (I + 1 < std::variant_size_v<Message>) {
    if (index != I) return default_of<I + 1>(index);
  }
  return Message{std::in_place_index<I>};
}

}  // namespace

const char* compact_source(Topic topic) {
  return direction_of(topic) == Direction::kUplink ? "station" : "workcell";
}

std::vector<std::uint8_t> pack_compact_frame(const Message& message) {
  if (const auto* s = std::get_if<CommandStream>(&message)) {
    if (const std::string e = packing_error(*s); !e.empty()) throw std::invalid_argument("CommandStream." + e);
  }
  const Topic topic = topic_of(message);
  const Header& h = header_of(message);
  ByteWriter w;
  w.byte(static_cast<std::uint8_t>(topic));
  w.varint(h.seq);
  w.zigzag(static_cast<std::int64_t>(std::llround(h.sent_s * 1000.0)));
  const std::uint8_t flags = std::visit([&w](const auto& m) { return body(w, m); }, message);
  std::vector<std::uint8_t> bytes = w.take();
  bytes[0] |= flags;
  return bytes;
}

UnpackedFrame unpack_compact_frame(const std::vector<std::uint8_t>& bytes) {
  UnpackedFrame out;
  ByteReader r(bytes);
  std::uint8_t tag = 0;
  std::uint64_t seq = 0;
  std::int64_t sent_ms = 0;
  if (r.byte(tag, "tag") && r.varint(seq, "header seq") && r.zigzag(sent_ms, "header time")) {
    const std::size_t topic = tag & 0x7;
    if (topic >= kTopicCount) {
      r.fail("unknown topic " + std::to_string(topic));
    } else {
      Message m = default_of(topic);
      Header& h = header_of(m);
      h = {compact_source(static_cast<Topic>(topic)), seq, static_cast<double>(sent_ms) / 1000.0};
      const bool ok = std::visit([&](auto& typed) { return read(r, bytes, tag, typed); }, m);
      if (ok && !r.at_end()) r.fail(std::to_string(bytes.size() - r.pos()) + " trailing bytes");
      if (ok && !r.failed()) out.message = std::move(m);
    }
  }
  if (!out.message) out.error = r.failed() ? r.error() : "malformed frame";
  return out;
}

}  // namespace teleprog::transport
