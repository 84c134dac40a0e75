#include "operator_station/ui/protocol.h"

#include "common/lang/ast.h"
#include "common/lang/printer.h"
#include "operator_station/operator/plan.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>

namespace teleprog::ui {
namespace {

using nlohmann::json;
using geometry::Pose;
using geometry::Vector3;

constexpr std::array<const char*, 13> kCommandNames = {"hello", "take_control", "release_control", "axes", "mode",
                                                       "grasp", "release", "insert", "finish", "resume",
                                                       "abort", "task_edit", "ping"};

// Numbers for the display are rounded to a millionth (a micrometre, a microradian's worth of a
// quaternion, a micronewton): finer than anything shown, and frames a third the size.
double r6(double x) { return std::round(x * 1e6) / 1e6; }

json vec(const Vector3& v) { return json::array({r6(v.x()), r6(v.y()), r6(v.z())}); }

json pose(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  const Vector3 p = X.translation();
  return {{"p", vec(p)}, {"q", json::array({r6(q.w()), r6(q.x()), r6(q.y()), r6(q.z())})}};
}

json pose(const transport::PoseValue& X) {
  return {{"p", json::array({r6(X.p_m[0]), r6(X.p_m[1]), r6(X.p_m[2])})},
          {"q", json::array({r6(X.q_wxyz[0]), r6(X.q_wxyz[1]), r6(X.q_wxyz[2]), r6(X.q_wxyz[3])})}};
}

json poses(const std::vector<Pose>& Xs) {
  json a = json::array();
  for (const auto& X : Xs) a.push_back(pose(X));
  return a;
}

json polyhedron(const std::vector<Vector3>& vertices, const std::vector<std::vector<int>>& faces) {
  json v = json::array();
  for (const auto& p : vertices) v.push_back(vec(p));
  return {{"vertices", v}, {"faces", faces}};
}

json polyhedron(const world::Polyhedron& p) {
  std::vector<std::vector<int>> faces;
  for (const auto& f : p.faces()) faces.push_back(f.loop);
  json j = polyhedron(p.vertices(), faces);
  json edges = json::array();
  for (const auto& e : p.edges()) edges.push_back(json::array({e.v0, e.v1}));
  j["edges"] = edges;
  return j;
}

json convex(const robot::ConvexPolyhedron& p) {
  json j = polyhedron(p.vertices, p.faces);
  j["name"] = p.name;
  return j;
}

json pairs(const std::vector<world::NamePair>& list) {
  json a = json::array();
  for (const auto& [x, y] : list) a.push_back(json::array({x, y}));
  return a;
}

json object_flags(const world::Object& o) {
  return {{"name", o.name}, {"fixed", o.fixed}, {"movable", o.movable}, {"pushable", o.pushable}, {"friction", o.friction}};
}

json link_json(const link::LinkProfile& l) {
  const auto direction = [](const link::DirectionSpec& d) {
    json outages = json::array();
    for (const auto& o : d.outages) outages.push_back({{"start_s", o.start_s}, {"duration_s", o.duration_s}, {"period_s", o.period_s}});
    return json{{"delay_s", d.delay_s}, {"bandwidth_bps", d.bandwidth_bps}, {"outages", outages}};
  };
  return {{"name", l.name}, {"uplink", direction(l.uplink)}, {"downlink", direction(l.downlink)}};
}

json contact_json(const master::Observation& seen, const world::Contact& c) {
  const auto name = [&](int b) { return b >= 0 && b < static_cast<int>(seen.body_names.size()) ? seen.body_names[static_cast<std::size_t>(b)] : std::string(); };
  const auto feature = [](const world::Feature& f) { return json{{"type", world::to_string(f.type)}, {"index", f.index}}; };
  return {{"mo", name(c.f1.object)}, {"env", name(c.f2.object)}, {"f1", feature(c.f1)}, {"f2", feature(c.f2)},
          {"type", world::to_string(c.type)}, {"p_W", vec(c.p_W)}, {"n_W", vec(c.n_W)}, {"e_W", vec(c.e_W)}};
}

json ghost_json(const DisplayModel& model, const session::SessionOutput& o) {
  if (!o.remote_state) return nullptr;
  const transport::WorkcellState& s = *o.remote_state;
  robot::Joints q;
  for (int i = 0; i < 6; ++i) q(i) = s.q_rad[static_cast<std::size_t>(i)];
  static constexpr std::array<const char*, 6> kController = {"idle", "executing", "holding", "complying", "error", "stopped"};
  return {{"q_rad", s.q_rad}, {"X_WE", pose(s.X_WE)}, {"X_WL", poses(link_poses_W(model.robot, q))},
          {"controller", kController.at(static_cast<std::size_t>(s.controller))}, {"sent_s", s.header.sent_s},
          {"received_s", o.remote_state_received_s}, {"last_done_seq", s.last_done_seq},
          {"executing_seq", s.executing_seq}, {"queued_commands", s.queued_commands},
          {"gripper_closed", s.gripper_closed}, {"gripper_width_m", s.gripper_width_m}, {"wrench_E", s.wrench_E}};
}

json link_stats_json(const session::SessionOutput& o) {
  json a = json::array();
  for (const auto& l : o.link) {
    if (!l) continue;
    a.push_back({{"direction", l->direction}, {"sent_s", l->header.sent_s}, {"offered", l->offered},
                 {"delivered", l->delivered}, {"dropped_loss", l->dropped_loss}, {"dropped_queue", l->dropped_queue},
                 {"dropped_outage", l->dropped_outage}, {"duplicated", l->duplicated},
                 {"bytes_offered", l->bytes_offered}, {"bytes_delivered", l->bytes_delivered},
                 {"mean_latency_s", l->mean_latency_s}});
  }
  return a;
}

json streams_json(const std::vector<session::SubmittedStream>& streams) {
  json a = json::array();
  for (const auto& s : streams) {
    json commands = json::array();
    for (std::size_t i = 0; i < s.stream.commands.size(); ++i) {
      const lang::Command& c = s.stream.commands[i];
      commands.push_back({{"seq", s.id == 0 ? 0 : s.first_seq + i}, {"op", lang::op_name(c.op)}, {"text", lang::print(c)}});
    }
    a.push_back({{"id", s.id}, {"first_seq", s.first_seq}, {"end", cmdgen::to_string(s.stream.end)},
                 {"t_begin_s", s.stream.t_begin_s}, {"t_end_s", s.stream.t_end_s}, {"commands", commands}});
  }
  return a;
}

json commands_json(const std::vector<supervisor::TrackedCommand>& changes) {
  json a = json::array();
  for (const auto& c : changes) {
    a.push_back({{"seq", c.seq}, {"stream_id", c.stream_id}, {"index", c.index_in_stream}, {"op", lang::op_name(c.command.op)},
                 {"state", supervisor::state_name(c.state)}, {"submitted_s", c.submitted_s}, {"sent_s", c.sent_s},
                 {"started_s", c.started_s}, {"finished_s", c.finished_s}, {"termination", c.termination},
                 {"reason", c.reason}});
  }
  return a;
}

json events_json(const session::SessionOutput& o) {
  json alerts = json::array();
  for (const auto& a : o.alerts) {
    static constexpr std::array<const char*, 3> kSeverity = {"info", "warning", "error"};
    alerts.push_back({{"severity", kSeverity.at(static_cast<std::size_t>(a.severity))}, {"code", a.code},
                      {"message", a.message}, {"seq", a.seq}, {"stream_id", a.stream_id}, {"sent_s", a.header.sent_s},
                      {"source", a.header.source}});
  }
  json error = nullptr;
  if (o.remote_error) {
    const auto& e = *o.remote_error;
    error = {{"seq", e.seq}, {"stream_id", e.stream_id}, {"op", e.op}, {"reason", e.reason},
             {"detected_s", e.detected_s}, {"dropped", e.dropped}, {"X_WE", pose(e.X_WE)}};
  }
  json moves = json::array();
  for (const auto& m : o.sensed_moves) moves.push_back({{"object", m.object}, {"X_WO_from", pose(m.X_WO_from)}, {"X_WO_to", pose(m.X_WO_to)}});
  return {{"streams", streams_json(o.streams)}, {"commands", commands_json(o.command_changes)}, {"alerts", alerts},
          {"remote_error", error}, {"sensed_moves", moves}};
}

json state_json(const DisplayModel& model, const session::SessionOutput& o) {
  json bodies = json::array();
  for (std::size_t b = 0; b < o.seen.body_names.size(); ++b) bodies.push_back({{"name", o.seen.body_names[b]}, {"X_WO", pose(o.seen.X_WO[b])}});
  json contacts = json::array();
  for (const auto& c : o.seen.contacts) contacts.push_back(contact_json(o.seen, c));
  json staged = json::array();
  for (const auto& s : o.staged) staged.push_back({{"object", s.object}, {"X_WO", pose(s.X_WO)}});
  const Vector3 force_W = o.seen.X_WE.linear() * model.R_EH * o.loop.rendered_B.f;
  const supervisor::SupervisorStats& st = o.stats;
  return {{"phase", session::to_string(o.phase)}, {"mode", filter::to_string(o.seen.mode)}, {"X_WE", pose(o.seen.X_WE)},
          {"held", o.seen.held}, {"bodies", bodies}, {"q_arm", json::array({r6(o.q_arm(0)), r6(o.q_arm(1)), r6(o.q_arm(2)), r6(o.q_arm(3)), r6(o.q_arm(4)), r6(o.q_arm(5))})},
          {"X_WL", poses(link_poses_W(model.robot, o.q_arm))}, {"arm_following", o.arm_following},
          {"refusal", o.refusal}, {"device_state", master::to_string(o.loop.device_state)}, {"contacts", contacts},
          {"force_W", vec(force_W)}, {"force_N", r6(force_W.norm())},
          {"task_frame", {{"name", o.task_frame.name}, {"X_WT", pose(o.task_frame.X_WT)}}}, {"staged", staged},
          {"ghost", ghost_json(model, o)}, {"link", link_stats_json(o)},
          {"stats", {{"commands_sent", st.commands_sent}, {"streams_sent", st.streams_sent},
                     {"commands_executed", st.commands_executed}, {"errors_detected", st.errors_detected},
                     {"retransmissions", st.retransmissions}, {"uplink_bytes", st.uplink_bytes}}},
          {"recoveries", o.recoveries}, {"restart_step", o.restart_step ? json(*o.restart_step) : json(nullptr)},
          {"failure", o.failure}};
}

// ---- parsing ----

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw ProtocolError("bad_message", field + ": " + why);
}

const json& field(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) bad(key, "missing");
  return *it;
}

double number(const json& j, const char* key, double lo, double hi) {
  const json& v = field(j, key);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo || v.get<double>() > hi) {
    bad(key, "expected a number in [" + lang::format_number(lo) + ", " + lang::format_number(hi) + "]");
  }
  return v.get<double>();
}

double number_or(const json& j, const char* key, double fallback, double lo, double hi) {
  return j.contains(key) ? number(j, key, lo, hi) : fallback;
}

bool boolean(const json& j, const char* key, std::optional<bool> fallback = std::nullopt) {
  if (!j.contains(key) && fallback) return *fallback;
  const json& v = field(j, key);
  if (!v.is_boolean()) bad(key, "expected true or false");
  return v.get<bool>();
}

std::string text(const json& j, const char* key, bool required = true) {
  if (!required && !j.contains(key)) return "";
  const json& v = field(j, key);
  if (!v.is_string()) bad(key, "expected a string");
  return v.get<std::string>();
}

human::HeldAxes parse_axes(const json& j) {
  human::HeldAxes h;
  const json& a = field(j, "axes");
  if (!a.is_array() || a.size() != 6) bad("axes", "expected 6 numbers in [-1, 1] (x, y, z, rx, ry, rz in W)");
  for (std::size_t i = 0; i < 6; ++i) {
    if (!a[i].is_number() || !std::isfinite(a[i].get<double>()) || std::abs(a[i].get<double>()) > 1.0) {
      bad("axes[" + std::to_string(i) + "]", "expected a number in [-1, 1]");
    }
    h.axes[i] = a[i].get<double>();
  }
  h.speed = number_or(j, "speed", 1.0, 0.0, human::kFast);
  h.clutch = boolean(j, "clutch", false);
  return h;
}

master::InsertRequest parse_insert(const json& j) {
  master::InsertRequest r;
  r.hole = text(j, "hole");
  if (r.hole.empty()) bad("hole", "expected the hole's feature label, e.g. fixture_hole");
  r.depth_m = number(j, "depth_m", 1e-6, 1.0);
  r.clearance_m = number_or(j, "clearance_m", 0.0, 0.0, 0.1);
  if (j.contains("axis_W")) {
    const json& a = j["axis_W"];
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number()) {
      bad("axis_W", "expected 3 numbers");
    }
    const Vector3 axis(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
    if (!axis.allFinite() || axis.norm() < 1e-9) bad("axis_W", "expected a finite non-zero direction");
    r.axis_W = axis;
  }
  return r;
}

session::TaskEdit parse_edit(const json& j) {
  session::TaskEdit e;
  try {
    e.kind = session::task_edit_kind(text(j, "edit"));
  } catch (const std::invalid_argument& x) {
    bad("edit", x.what());
  }
  if (e.kind == session::TaskEdit::Kind::kSetFlags) {
    e.object = text(j, "object");
    e.movable = boolean(j, "movable");
    e.pushable = boolean(j, "pushable");
    return e;
  }
  const json& p = field(j, "pair");
  if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string()) bad("pair", "expected [object, object]");
  e.pair = {p[0].get<std::string>(), p[1].get<std::string>()};
  return e;
}

void parse_body(const json& j, ClientCommand& c) {
  switch (c.kind) {
    case CommandKind::kHello:
      c.version = static_cast<int>(number(j, "version", 0, 1e6));
      if (c.version != kProtocolVersion) {
        throw ProtocolError("bad_version", "version: the station speaks protocol " + std::to_string(kProtocolVersion) +
                                               ", the client " + std::to_string(c.version));
      }
      break;
    case CommandKind::kAxes: c.axes = parse_axes(j); break;
    case CommandKind::kMode: {
      const std::string name = text(j, "mode");
      const auto m = scripted::parse_mode(name);
      if (!m) bad("mode", "unknown mode '" + name + "' (expected free, free_freeze_position, free_freeze_orientation, freeze, slide, pivot, push, push_align)");
      c.mode = *m;
      break;
    }
    case CommandKind::kGrasp: c.object = text(j, "object", false); break;
    case CommandKind::kInsert: c.insert = parse_insert(j); break;
    case CommandKind::kTaskEdit: c.edit = parse_edit(j); break;
    case CommandKind::kPing:
      c.ping_id = number_or(j, "id", 0, -1e15, 1e15);
      c.client_time_ms = number_or(j, "client_time_ms", 0, -1e15, 1e15);
      break;
    default: break;
  }
}

}  // namespace

std::vector<Pose> link_poses_W(const robot::RobotModel& robot, const robot::Joints& q) {
  const robot::FkResult fk = robot::forward_kinematics(robot, q);
  std::vector<Pose> X(7);
  X[0] = robot.X_WB;
  for (std::size_t i = 0; i < 6; ++i) X[i + 1] = robot.X_WB * fk.X_BL[i];
  return X;
}

const char* to_string(CommandKind kind) { return kCommandNames.at(static_cast<std::size_t>(kind)); }

bool needs_control(CommandKind kind) {
  switch (kind) {
    case CommandKind::kHello:
    case CommandKind::kTakeControl:
    case CommandKind::kReleaseControl:
    case CommandKind::kPing: return false;
    default: return true;
  }
}

ClientCommand parse_client_message(std::string_view message) {
  if (message.size() > kMaxClientMessageBytes) {
    throw ProtocolError("too_large", "message of " + std::to_string(message.size()) + " bytes; at most " +
                                         std::to_string(kMaxClientMessageBytes) + " are accepted");
  }
  json j;
  try {
    j = json::parse(message);
  } catch (const json::parse_error& e) {
    throw ProtocolError("bad_json", std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw ProtocolError("bad_message", "expected a JSON object with a \"type\"");
  const std::string type = text(j, "type");
  ClientCommand c;
  bool found = false;
  for (std::size_t i = 0; i < kCommandNames.size() && !found; ++i) {
    if (type == kCommandNames[i]) {
      c.kind = static_cast<CommandKind>(i);
      found = true;
    }
  }
  if (!found) bad("type", "unknown message type '" + type + "'");
  try {
    parse_body(j, c);
  } catch (const json::exception& e) {
    throw ProtocolError("bad_message", std::string("malformed field: ") + e.what());
  }
  return c;
}

std::string encode_client_message(const ClientCommand& c) {
  json j{{"type", to_string(c.kind)}};
  switch (c.kind) {
    case CommandKind::kHello: j["version"] = c.version; break;
    case CommandKind::kAxes: j["axes"] = c.axes.axes; j["speed"] = c.axes.speed; j["clutch"] = c.axes.clutch; break;
    case CommandKind::kMode: j["mode"] = filter::to_string(c.mode); break;
    case CommandKind::kGrasp: if (!c.object.empty()) j["object"] = c.object; break;
    case CommandKind::kInsert:
      j["hole"] = c.insert.hole;
      j["depth_m"] = c.insert.depth_m;
      j["clearance_m"] = c.insert.clearance_m;
      if (c.insert.axis_W) j["axis_W"] = vec(*c.insert.axis_W);
      break;
    case CommandKind::kTaskEdit:
      j["edit"] = session::to_string(c.edit.kind);
      if (c.edit.kind == session::TaskEdit::Kind::kSetFlags) {
        j["object"] = c.edit.object;
        j["movable"] = c.edit.movable;
        j["pushable"] = c.edit.pushable;
      } else {
        j["pair"] = json::array({c.edit.pair.first, c.edit.pair.second});
      }
      break;
    case CommandKind::kPing: j["id"] = c.ping_id; j["client_time_ms"] = c.client_time_ms; break;
    default: break;
  }
  return j.dump();
}

std::string encode_hello(const DisplayModel& m, std::uint64_t client, std::uint64_t controller) {
  json objects = json::array();
  for (const auto& o : m.scene.objects) {
    json j = object_flags(o);
    j["X_WO"] = pose(o.X_WO);
    j["shape"] = polyhedron(o.shape);
    objects.push_back(j);
  }
  json links = json::array();
  for (const auto& l : m.links) {
    json parts = json::array();
    for (const auto& p : l.parts) parts.push_back(convex(p));
    links.push_back({{"link", l.link}, {"name", l.name}, {"parts", parts}});
  }
  const json gripper = {{"opening_m", m.gripper.opening_m}, {"palm", convex(m.gripper.palm)},
                        {"finger_left", convex(m.gripper.finger_left)}, {"finger_right", convex(m.gripper.finger_right)}};
  return json{{"type", "hello"}, {"version", kProtocolVersion}, {"client", client}, {"controller", controller},
              {"scenario", m.scenario}, {"operator", m.operator_kind}, {"tool", m.tool},
              {"loop_period_s", m.loop_period_s}, {"link", link_json(m.link)},
              {"scene", {{"objects", objects}, {"wanted", pairs(m.scene.wanted)}, {"unwanted", pairs(m.scene.unwanted)}}},
              {"robot", {{"name", m.robot.name}, {"X_WB", pose(m.robot.X_WB)}, {"links", links}, {"gripper", gripper}}}}
      .dump();
}

std::string encode_frame(const DisplayModel& model, const DisplayFrame& f) {
  json j = state_json(model, f.out);
  j["type"] = "frame";
  j["t_s"] = f.t_s;
  j["events"] = events_json(f.out);
  j["done"] = f.done;
  j["success"] = f.success;
  j["summary"] = f.summary;
  return j.dump();
}

std::string encode_scene(const world::Scene& scene) {
  json objects = json::array();
  for (const auto& o : scene.objects) objects.push_back(object_flags(o));
  return json{{"type", "scene"}, {"objects", objects}, {"wanted", pairs(scene.wanted)}, {"unwanted", pairs(scene.unwanted)}}.dump();
}

std::string encode_control(std::uint64_t controller, std::uint64_t client) {
  return json{{"type", "control"}, {"controller", controller}, {"you", controller != 0 && controller == client}}.dump();
}

std::string encode_reply(bool error, const std::string& code, const std::string& message) {
  return json{{"type", error ? "error" : "notice"}, {"code", code}, {"message", message}}.dump();
}

std::string encode_done(bool success, const std::string& summary) {
  return json{{"type", "done"}, {"success", success}, {"summary", summary}}.dump();
}

std::string encode_pong(double ping_id, double client_time_ms, double t_s) {
  return json{{"type", "pong"}, {"id", ping_id}, {"client_time_ms", client_time_ms}, {"t_s", t_s}}.dump();
}

}  // namespace teleprog::ui
