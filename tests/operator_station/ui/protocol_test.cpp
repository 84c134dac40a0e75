// The browser protocol (docs/ui_protocol.md): every client message survives encode -> parse, bad
// and oversized messages are refused with the code and the field, the server's messages carry
// what the display needs in the documented frames and units, and the access rules (loopback by
// default, a token otherwise) hold.
#include "operator_station/ui/access.h"
#include "operator_station/ui/protocol.h"

#include "common/robot/kinematics.h"
#include "common/robot/robot_model.h"
#include "operator_station/world/polyhedron.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace teleprog::ui {
namespace {

using nlohmann::json;

ClientCommand round_trip(const ClientCommand& c) { return parse_client_message(encode_client_message(c)); }

std::string code_of(const std::string& text) {
  try {
    parse_client_message(text);
  } catch (const ProtocolError& e) {
    return e.code() + ": " + e.what();
  }
  return "accepted";
}

TEST(ClientMessages, EveryKindSurvivesEncodeAndParse) {
  for (int k = 0; k <= static_cast<int>(CommandKind::kPing); ++k) {
    ClientCommand c;
    c.kind = static_cast<CommandKind>(k);
    c.insert.hole = "fixture_hole";  // the fields a kind requires
    c.insert.depth_m = 0.01;
    EXPECT_EQ(round_trip(c).kind, c.kind) << to_string(c.kind);
  }
  ClientCommand axes;
  axes.kind = CommandKind::kAxes;
  axes.axes.axes = {0.5, -1, 0.25, 0, 1, -0.125};
  axes.axes.speed = 3;
  axes.axes.clutch = true;
  const ClientCommand a = round_trip(axes);
  EXPECT_EQ(a.axes.axes, axes.axes.axes);
  EXPECT_EQ(a.axes.speed, 3);
  EXPECT_TRUE(a.axes.clutch);

  ClientCommand mode;
  mode.kind = CommandKind::kMode;
  for (auto m : {filter::Mode::free_general, filter::Mode::freeze, filter::Mode::slide, filter::Mode::pivot, filter::Mode::push}) {
    mode.mode = m;
    EXPECT_EQ(round_trip(mode).mode, m) << filter::to_string(m);
  }
  ClientCommand grasp;
  grasp.kind = CommandKind::kGrasp;
  grasp.object = "block";
  EXPECT_EQ(round_trip(grasp).object, "block");

  ClientCommand insert;
  insert.kind = CommandKind::kInsert;
  insert.insert.hole = "fixture_hole";
  insert.insert.depth_m = 0.02;
  insert.insert.clearance_m = 0.0005;
  insert.insert.axis_W = geometry::Vector3(0, 0, -1);
  const ClientCommand i = round_trip(insert);
  EXPECT_EQ(i.insert.hole, "fixture_hole");
  EXPECT_EQ(i.insert.depth_m, 0.02);
  EXPECT_EQ(i.insert.clearance_m, 0.0005);
  ASSERT_TRUE(i.insert.axis_W.has_value());
  EXPECT_EQ(*i.insert.axis_W, geometry::Vector3(0, 0, -1));

  ClientCommand flags;
  flags.kind = CommandKind::kTaskEdit;
  flags.edit.kind = session::TaskEdit::Kind::kSetFlags;
  flags.edit.object = "block";
  flags.edit.pushable = true;
  const ClientCommand f = round_trip(flags);
  EXPECT_EQ(f.edit.kind, session::TaskEdit::Kind::kSetFlags);
  EXPECT_EQ(f.edit.object, "block");
  EXPECT_FALSE(f.edit.movable);
  EXPECT_TRUE(f.edit.pushable);
  ClientCommand pair = flags;
  pair.edit.kind = session::TaskEdit::Kind::kRemoveUnwanted;
  pair.edit.pair = {"tool", "wall"};
  const ClientCommand p = round_trip(pair);
  EXPECT_EQ(p.edit.kind, session::TaskEdit::Kind::kRemoveUnwanted);
  EXPECT_EQ(p.edit.pair, (world::NamePair{"tool", "wall"}));

  ClientCommand ping;
  ping.kind = CommandKind::kPing;
  ping.ping_id = 42;
  ping.client_time_ms = 1234.5;
  EXPECT_EQ(round_trip(ping).ping_id, 42);
  EXPECT_EQ(round_trip(ping).client_time_ms, 1234.5);
}

TEST(ClientMessages, MalformedOnesAreRefusedNamingTheField) {
  EXPECT_EQ(code_of("{").rfind("bad_json", 0), 0u);
  EXPECT_EQ(code_of("[1,2]").rfind("bad_message", 0), 0u);
  EXPECT_NE(code_of("{}").find("type: missing"), std::string::npos) << code_of("{}");
  EXPECT_NE(code_of(R"({"type":"fly"})").find("type: unknown message type 'fly'"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"axes","axes":[1,2,3]})").find("axes: expected 6 numbers"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"axes","axes":[0,0,1.5,0,0,0]})").find("axes[2]: expected a number in [-1, 1]"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"axes","axes":[0,0,0,0,0,"x"]})").find("axes[5]"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"axes","axes":[0,0,0,0,0,0],"speed":9})").find("speed: expected a number in [0, 3]"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"axes","axes":[0,0,0,0,0,0],"clutch":1})").find("clutch: expected true or false"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"mode","mode":"hover"})").find("mode: unknown mode 'hover'"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"insert","depth_m":0.01})").find("hole: missing"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"insert","hole":"h","depth_m":-1})").find("depth_m: expected a number"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"task_edit","edit":"paint"})").find("edit: unknown task edit 'paint'"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"task_edit","edit":"add_wanted","pair":["a"]})").find("pair: expected [object, object]"), std::string::npos);
  EXPECT_NE(code_of(R"({"type":"task_edit","edit":"set_flags","object":"a","movable":true})").find("pushable: missing"), std::string::npos);
  EXPECT_EQ(code_of(R"({"type":"hello","version":99})").rfind("bad_version", 0), 0u);
  EXPECT_EQ(code_of(R"({"type":"hello","version":1})"), "accepted");
}

TEST(ClientMessages, OversizedOnesAreRefusedBeforeParsing) {
  const std::string big = R"({"type":"ping","pad":")" + std::string(kMaxClientMessageBytes, 'x') + "\"}";
  EXPECT_EQ(code_of(big).rfind("too_large", 0), 0u) << code_of(big);
  const std::string fits = R"({"type":"ping","pad":")" + std::string(kMaxClientMessageBytes - 40, 'x') + "\"}";
  EXPECT_EQ(code_of(fits), "accepted");
}

DisplayModel small_model() {
  DisplayModel m;
  m.scenario = "unit";
  m.operator_kind = "human";
  world::Object box;
  box.name = "table";
  box.shape = world::Polyhedron::box(geometry::Vector3(0.6, 0.6, 0.05));
  box.pieces = {box.shape};
  m.scene.objects.push_back(box);
  m.scene.wanted = {{"tool", "table"}};
  m.tool = "tool";
  m.robot = robot::load_robot_model(TELEPROG_SOURCE_DIR "/configs/robots/puma560.yaml");
  m.links = robot::puma_link_geometry(m.robot);
  m.gripper = robot::parallel_jaw_gripper(0.06);
  m.link.name = "earth_moon";
  m.link.uplink.delay_s = 1.28;
  m.link.downlink.delay_s = 1.28;
  return m;
}

TEST(ServerMessages, HelloCarriesTheBRepsTheArmTheGripperAndTheLink) {
  const DisplayModel m = small_model();
  const json h = json::parse(encode_hello(m, 3, 0));
  EXPECT_EQ(h["type"], "hello");
  EXPECT_EQ(h["version"], kProtocolVersion);
  EXPECT_EQ(h["client"], 3);
  EXPECT_EQ(h["operator"], "human");
  const json& table = h["scene"]["objects"][0];
  EXPECT_EQ(table["name"], "table");
  EXPECT_EQ(table["shape"]["vertices"].size(), 8u);
  EXPECT_EQ(table["shape"]["faces"].size(), 6u);
  EXPECT_EQ(table["shape"]["edges"].size(), 12u);
  EXPECT_EQ(h["scene"]["wanted"][0][1], "table");
  EXPECT_EQ(h["robot"]["links"].size(), 7u);
  EXPECT_EQ(h["robot"]["gripper"]["opening_m"], 0.06);
  EXPECT_EQ(h["link"]["uplink"]["delay_s"], 1.28);
}

TEST(ServerMessages, AFrameCarriesTheStateTheGhostAndTheEventsInWAndSI) {
  const DisplayModel m = small_model();
  DisplayFrame f;
  f.t_s = 12.5;
  session::SessionOutput o;
  o.phase = session::Phase::kAwaitingOperator;
  o.seen.X_WE = geometry::make_pose(geometry::Matrix3::Identity(), geometry::Vector3(0.65, -0.15, 0.3));
  o.seen.body_names = {"table", "tool"};
  o.seen.X_WO = {geometry::Pose::Identity(), o.seen.X_WE};
  world::Contact c;
  c.f1 = {1, world::FeatureType::face, 4};
  c.f2 = {0, world::FeatureType::face, 5};
  c.type = world::ContactType::face_face;
  c.p_W = geometry::Vector3(0.65, -0.15, 0.07);
  o.seen.contacts = {c};
  o.loop.rendered_B.f = geometry::Vector3(0, 0, 2.0);
  transport::WorkcellState ws;
  ws.header.sent_s = 11.0;
  ws.controller = transport::WorkcellState::Controller::kError;
  o.remote_state = ws;
  o.remote_state_received_s = 12.3;
  transport::Alert alert;
  alert.code = "guard_not_met";
  alert.message = "guard not met";
  o.alerts = {alert};
  supervisor::RemoteError e;
  e.seq = 14;
  e.op = "Move";
  e.reason = "guard not met";
  o.remote_error = e;
  o.sensed_moves = {{"table", geometry::Pose::Identity(), geometry::make_pose(geometry::Matrix3::Identity(), geometry::Vector3(0, 0, -0.01))}};
  supervisor::TrackedCommand tc;
  tc.seq = 14;
  tc.state = supervisor::CommandState::kFailed;
  o.command_changes = {tc};
  f.add(o);
  const json j = json::parse(encode_frame(m, f));
  EXPECT_EQ(j["type"], "frame");
  EXPECT_EQ(j["t_s"], 12.5);
  EXPECT_EQ(j["phase"], "awaiting_operator");
  EXPECT_EQ(j["X_WE"]["p"][2], 0.3);
  EXPECT_EQ(j["X_WE"]["q"][0], 1.0);  // w first
  EXPECT_EQ(j["X_WL"].size(), 7u);
  EXPECT_EQ(j["contacts"][0]["mo"], "tool");
  EXPECT_EQ(j["contacts"][0]["env"], "table");
  EXPECT_EQ(j["contacts"][0]["f2"]["type"], "face");
  EXPECT_EQ(j["contacts"][0]["f2"]["index"], 5);
  EXPECT_EQ(j["contacts"][0]["type"], world::to_string(world::ContactType::face_face));
  EXPECT_DOUBLE_EQ(j["force_N"].get<double>(), 2.0);  // R_WE = R_EH = I: the handle's force as it is
  EXPECT_EQ(j["ghost"]["controller"], "error");
  EXPECT_EQ(j["ghost"]["X_WL"].size(), 7u);
  EXPECT_EQ(j["ghost"]["received_s"], 12.3);
  EXPECT_EQ(j["events"]["alerts"][0]["code"], "guard_not_met");
  EXPECT_EQ(j["events"]["remote_error"]["seq"], 14);
  EXPECT_EQ(j["events"]["commands"][0]["state"], "failed");
  EXPECT_EQ(j["events"]["sensed_moves"][0]["X_WO_to"]["p"][2], -0.01);
  f.clear_events();
  const json k = json::parse(encode_frame(m, f));
  EXPECT_TRUE(k["events"]["alerts"].empty());
  EXPECT_TRUE(k["events"]["remote_error"].is_null());
  EXPECT_EQ(k["phase"], "awaiting_operator");  // the state stays
}

TEST(ServerMessages, ControlRepliesPongDoneAndSceneSayWhatTheyMean) {
  EXPECT_EQ(json::parse(encode_control(2, 2))["you"], true);
  EXPECT_EQ(json::parse(encode_control(2, 3))["you"], false);
  EXPECT_EQ(json::parse(encode_control(0, 0))["you"], false);
  EXPECT_EQ(json::parse(encode_reply(true, "not_controller", "x"))["type"], "error");
  EXPECT_EQ(json::parse(encode_reply(false, "finish", "x"))["type"], "notice");
  const json p = json::parse(encode_pong(7, 99.5, 3.25));
  EXPECT_EQ(p["id"], 7);
  EXPECT_EQ(p["client_time_ms"], 99.5);
  EXPECT_EQ(p["t_s"], 3.25);
  EXPECT_EQ(json::parse(encode_done(false, "task failed: x"))["success"], false);
  const json s = json::parse(encode_scene(small_model().scene));
  EXPECT_EQ(s["objects"][0]["fixed"], true);
  EXPECT_EQ(s["wanted"].size(), 1u);
}

TEST(Access, LoopbackNeedsNoTokenAnyOtherAddressDoes) {
  EXPECT_TRUE(is_loopback_address("127.0.0.1"));
  EXPECT_TRUE(is_loopback_address("127.1.2.3"));
  EXPECT_TRUE(is_loopback_address("::1"));
  EXPECT_TRUE(is_loopback_address("localhost"));
  EXPECT_FALSE(is_loopback_address("0.0.0.0"));
  EXPECT_FALSE(is_loopback_address("192.168.1.2"));
  EXPECT_NO_THROW(check_access_options("127.0.0.1", ""));
  EXPECT_NO_THROW(check_access_options("0.0.0.0", "s3cret"));
  try {
    check_access_options("0.0.0.0", "");
    FAIL() << "no token accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--ui-token"), std::string::npos) << e.what();
  }
  EXPECT_THROW(check_access_options("not-an-address", "t"), std::invalid_argument);
}

TEST(Access, ATokenIsPresentedByQueryOrCookieAndComparedWhole) {
  EXPECT_EQ(presented_token("/ws?token=abc", ""), "abc");
  EXPECT_EQ(presented_token("/ws?x=1&token=abc&y=2", ""), "abc");
  EXPECT_EQ(presented_token("/app.js", "a=1; teleprog_token=abc; b=2"), "abc");
  EXPECT_EQ(presented_token("/app.js", "teleprog_tokenx=abc"), "");
  EXPECT_TRUE(authorized("", "/", ""));
  EXPECT_TRUE(authorized("abc", "/?token=abc", ""));
  EXPECT_FALSE(authorized("abc", "/", ""));
  EXPECT_FALSE(authorized("abc", "/?token=ab", ""));
  EXPECT_FALSE(authorized("abc", "/?token=abcd", ""));
  EXPECT_FALSE(authorized("abc", "/?token=abd", ""));
  EXPECT_EQ(path_of("/app.js?token=x"), "/app.js");
}

}  // namespace
}  // namespace teleprog::ui
