// The browser server on loopback (real sockets, a free port): it serves the display's assets,
// greets every WebSocket client with "hello", refuses connections without the token when one is
// set, answers bad and oversized messages with an "error" and goes on, gives the controls to one
// client at a time, and zeroes the controller's axes when they go stale (dead man's switch).
#include "operator_station/ui/server.h"

#include "common/robot/geometry.h"
#include "common/robot/robot_model.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace teleprog::ui {
namespace {

using nlohmann::json;

std::string assets() {
  const std::string dir = TELEPROG_BINARY_DIR "/server_test_assets";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/index.html") << "<html>display</html>";
  std::ofstream(dir + "/app.js") << "console.log(1)";
  return dir;
}

DisplayModel model(const std::string& kind = "human") {
  DisplayModel m;
  m.scenario = "unit";
  m.operator_kind = kind;
  m.robot = robot::load_robot_model(TELEPROG_SOURCE_DIR "/configs/robots/puma560.yaml");
  m.links = robot::puma_link_geometry(m.robot);
  m.gripper = robot::parallel_jaw_gripper(0.06);
  return m;
}

ServerOptions options(const std::string& token = "") {
  ServerOptions o;
  o.port = 0;
  o.token = token;
  o.assets_dir = assets();
  o.axes_timeout_s = 0.3;
  return o;
}

std::vector<Inbound> wait_inbound(UiServer& s, std::size_t n) {
  std::vector<Inbound> all;
  for (int i = 0; i < 200 && all.size() < n; ++i) {
    for (auto& in : s.take()) all.push_back(in);
    if (all.size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return all;
}

TEST(UiServer, ServesTheAssetsAndGreetsAWebSocketClient) {
  UiServer s(model(), options());
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/"), std::make_pair(200, std::string("<html>display</html>")));
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/app.js").first, 200);
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/nothing.js").first, 404);
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/../CMakeCache.txt").first, 403);
  TestClient c("127.0.0.1", s.port());
  const auto hello = c.receive_type("hello", 5);
  ASSERT_TRUE(hello);
  EXPECT_EQ(json::parse(*hello)["version"], kProtocolVersion);
  EXPECT_TRUE(c.receive_type("control", 5));
  // The loop hands a frame over: every client gets it.
  session::SessionOutput o;
  o.t_s = 1.5;
  s.publish(o, 1.5);
  const auto frame = c.receive_type("frame", 5);
  ASSERT_TRUE(frame);
  EXPECT_EQ(json::parse(*frame)["t_s"], 1.5);
  s.finish(true, "task done");
  EXPECT_TRUE(c.receive_type("done", 5));
}

TEST(UiServer, WithATokenEveryConnectionMustPresentIt) {
  UiServer s(model(), options("s3cret"));
  EXPECT_NE(s.url().find("?token=s3cret"), std::string::npos);
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/").first, 401);
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/?token=wrong").first, 401);
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/?token=s3cret").first, 200);
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/app.js", "teleprog_token=s3cret").first, 200);
  EXPECT_EQ(http_get("127.0.0.1", s.port(), "/ws").first, 401);
  try {
    TestClient refused("127.0.0.1", s.port(), "/ws");
    FAIL() << "a WebSocket without the token was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("refused"), std::string::npos) << e.what();
  }
  TestClient ok("127.0.0.1", s.port(), "/ws?token=s3cret");
  EXPECT_TRUE(ok.receive_type("hello", 5));
  EXPECT_GE(s.counters().refused, 3u);
}

TEST(UiServer, ANonLoopbackAddressWithoutATokenIsRefusedAtTheStart) {
  ServerOptions o = options();
  o.address = "0.0.0.0";
  EXPECT_THROW(UiServer(model(), o), std::invalid_argument);
}

TEST(UiServer, BadAndOversizedMessagesGetAnErrorAndTheConnectionGoesOn) {
  UiServer s(model(), options());
  TestClient c("127.0.0.1", s.port());
  ASSERT_TRUE(c.receive_type("control", 5));
  c.send("not json");
  auto e = c.receive_type("error", 5);
  ASSERT_TRUE(e);
  EXPECT_EQ(json::parse(*e)["code"], "bad_json");
  c.send(R"({"type":"axes","axes":[9,0,0,0,0,0]})");
  e = c.receive_type("error", 5);
  ASSERT_TRUE(e);
  EXPECT_NE(json::parse(*e)["message"].get<std::string>().find("axes[0]"), std::string::npos);
  c.send(std::string(kMaxClientMessageBytes + 10, ' '));
  e = c.receive_type("error", 5);
  ASSERT_TRUE(e);
  EXPECT_EQ(json::parse(*e)["code"], "too_large");
  c.send(R"({"type":"ping","id":5,"client_time_ms":1})");
  const auto pong = c.receive_type("pong", 5);
  ASSERT_TRUE(pong);
  EXPECT_EQ(json::parse(*pong)["id"], 5);
  EXPECT_EQ(s.counters().rejected, 3u);
}

TEST(UiServer, OneClientAtATimeHoldsTheControls) {
  UiServer s(model(), options());
  TestClient a("127.0.0.1", s.port()), b("127.0.0.1", s.port());
  ASSERT_TRUE(a.receive_type("control", 5));
  ASSERT_TRUE(b.receive_type("control", 5));
  a.send(R"({"type":"take_control"})");
  auto ca = a.receive_type("control", 5);
  ASSERT_TRUE(ca);
  EXPECT_EQ(json::parse(*ca)["you"], true);
  auto cb = b.receive_type("control", 5);
  ASSERT_TRUE(cb);
  EXPECT_EQ(json::parse(*cb)["you"], false);
  b.send(R"({"type":"take_control"})");
  auto e = b.receive_type("error", 5);
  ASSERT_TRUE(e);
  EXPECT_EQ(json::parse(*e)["code"], "controls_held");
  b.send(R"({"type":"mode","mode":"slide"})");
  e = b.receive_type("error", 5);
  ASSERT_TRUE(e);
  EXPECT_EQ(json::parse(*e)["code"], "not_controller");
  a.send(R"({"type":"mode","mode":"slide"})");
  // Two joins (history requests) and a's mode selection reach the loop; b's never.
  const auto in = wait_inbound(s, 3);
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in.back().command.kind, CommandKind::kMode);
  EXPECT_EQ(in.back().command.mode, filter::Mode::slide);
}

TEST(UiServer, SpectatorsOfAScriptedPlanCannotTakeTheControls) {
  UiServer s(model("scripted"), options());
  TestClient a("127.0.0.1", s.port());
  a.send(R"({"type":"take_control"})");
  const auto e = a.receive_type("error", 5);
  ASSERT_TRUE(e);
  EXPECT_EQ(json::parse(*e)["code"], "spectator");
}

TEST(UiServer, TheControllersStaleAxesAreZeroed) {
  UiServer s(model(), options());
  TestClient a("127.0.0.1", s.port());
  a.send(R"({"type":"take_control"})");
  ASSERT_TRUE(a.receive_type("control", 5));
  a.send(R"({"type":"axes","axes":[0,0,-1,0,0,0]})");
  // join, the axes, then after axes_timeout_s (0.3 s) the zeroed axes.
  const auto in = wait_inbound(s, 3);
  ASSERT_EQ(in.size(), 3u);
  EXPECT_EQ(in[1].command.axes.axes[2], -1.0);
  EXPECT_EQ(in[2].command.kind, CommandKind::kAxes);
  for (double v : in[2].command.axes.axes) EXPECT_EQ(v, 0.0);
}

}  // namespace
}  // namespace teleprog::ui
