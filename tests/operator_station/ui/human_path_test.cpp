// The human path end to end without a browser: a test client sends the protocol's input messages
// (docs/ui_protocol.md) to a UiStation on the in-process rig (the simulated workcell across the
// in-memory link, unpaced), as the browser would for a person driving table_slide by keys:
// approach until contact, slide along the table, lift off, finish. The task succeeds; with the
// table 10 mm lower in truth the guarded approach fails, the session holds her until "resume",
// and "abort" ends the session as failed.
#include "common/link_profile/link_profile.h"
#include "common/scenario/scenario.h"
#include "idl/dds/dds_endpoint.h"
#include "operator_station/ui/ui_run.h"
#include "operator_station/ui/ui_station.h"
#include "tests/operator_station/ui/fake_port.h"
#include "tools/run/rig.h"

#include <gtest/gtest.h>

#include <functional>

namespace teleprog::ui {
namespace {

const std::string kSource = TELEPROG_SOURCE_DIR;

std::string axes(double x, double y, double z) {
  return "{\"type\":\"axes\",\"axes\":[" + std::to_string(x) + "," + std::to_string(y) + "," + std::to_string(z) +
         ",0,0,0],\"speed\":1,\"clutch\":false}";
}

/// A person at the (simulated) browser: the rig advances in 20 ms of mission time between her
/// looks at the display.
struct Person {
  Person(const std::string& scenario_file, const std::string& link_file)
      : scenario(scenario::load_scenario(kSource + scenario_file)),
        profile(link::load_profile(kSource + link_file)),
        station(UiStation::make(scenario, station::options_for("teleprogramming", profile, &dds::link_frame_size),
                                OperatorKind::kHuman)) {
    station->attach(&port);
    rig = std::make_unique<run::InProcessRig>(scenario, profile, *station);
  }
  const session::SessionOutput& seen() const { return port.frame.out; }
  /// Runs until `done` holds (true) or `limit_s` of mission time passed (false).
  bool until(const std::function<bool()>& done, double limit_s) {
    const double end_s = rig->now_s() + limit_s;
    while (rig->now_s() < end_s) {
      if (rig->run(rig->now_s() + 0.02)) return done();
      if (done()) return true;
    }
    return false;
  }
  void approach() {
    port.send(axes(0, 0, -1));
    ASSERT_TRUE(until([&] { return !seen().seen.contacts.empty(); }, 20.0)) << "no contact";
    port.send(axes(0, 0, 0));
  }
  void slide_and_lift() {
    port.send(R"({"type":"mode","mode":"slide"})");
    ASSERT_TRUE(until([&] { return seen().seen.mode == filter::Mode::slide; }, 2.0));
    port.send(axes(1, 0, 0));
    until([] { return false; }, 1.5);
    port.send(axes(0, 0, 1));
    ASSERT_TRUE(until([&] { return seen().seen.contacts.empty(); }, 5.0)) << "still in contact";
    until([] { return false; }, 0.5);
    port.send(axes(0, 0, 0));
    port.send(R"({"type":"finish"})");
  }

  scenario::Scenario scenario;
  link::LinkProfile profile;
  testing::FakePort port;
  std::unique_ptr<UiStation> station;
  std::unique_ptr<run::InProcessRig> rig;
};

TEST(HumanPath, APersonsKeysDriveTableSlideToSuccessThroughTheProtocol) {
  Person p("/scenarios/table_slide.yaml", "/configs/links/test_short.yaml");
  ASSERT_TRUE(p.until([&] { return p.port.published > 0; }, 5.0));
  const double z0 = p.seen().seen.X_WE.translation().z();
  p.approach();
  EXPECT_EQ(p.seen().seen.mode, filter::Mode::freeze);  // a new contact freezes the motion
  EXPECT_LT(p.seen().seen.X_WE.translation().z(), z0 - 0.07);
  const double z_contact = p.seen().seen.X_WE.translation().z();
  const double x_contact = p.seen().seen.X_WE.translation().x();
  p.slide_and_lift();
  EXPECT_GT(p.seen().seen.X_WE.translation().x(), x_contact + 0.02);
  EXPECT_GT(p.seen().seen.X_WE.translation().z(), z_contact);
  ASSERT_TRUE(p.until([&] { return p.station->done(); }, 60.0));
  p.station->conclude(p.rig->now_s());
  const supervisor::RunSummary s = p.station->summary();
  EXPECT_TRUE(s.success) << s.failure_reason;
  EXPECT_EQ(s.stats.errors_detected, 0u);
  EXPECT_GT(s.stats.commands_executed, 5u);
  EXPECT_TRUE(p.port.finished && p.port.success) << p.port.summary;
  // The display saw the guarded approach's task frame and every command reach done.
  bool guarded = false;
  for (const auto& st : p.port.frame.out.streams) {
    for (const auto& c : st.stream.commands) guarded = guarded || c.op == lang::Op::kGuardForce;
  }
  EXPECT_TRUE(guarded);
}

TEST(HumanPath, AFailedGuardHoldsThePersonUntilSheResumesAndTheTaskThenSucceeds) {
  Person p("/tests/web/table_slide_low.yaml", "/configs/links/test_short.yaml");
  p.approach();
  ASSERT_TRUE(p.until([&] { return p.seen().phase == session::Phase::kAwaitingOperator; }, 10.0));
  ASSERT_TRUE(p.port.frame.out.remote_error.has_value());
  // Held: no cycle runs while she decides.
  const double t_held = p.seen().t_s;
  p.until([] { return false; }, 1.0);
  EXPECT_EQ(p.seen().t_s, t_held);
  EXPECT_EQ(p.seen().phase, session::Phase::kAwaitingOperator);
  // The model is at the sensed table (10 mm lower), shown as a sensed move.
  bool moved = false;
  for (const auto& m : p.port.frame.out.sensed_moves) {
    moved = moved || (m.object == "table" && std::abs(m.X_WO_to.translation().z() - m.X_WO_from.translation().z() + 0.010) < 0.002);
  }
  EXPECT_TRUE(moved);
  p.port.send(R"({"type":"resume"})");
  ASSERT_TRUE(p.until([&] { return p.seen().phase == session::Phase::kRunning; }, 2.0));
  p.approach();
  p.slide_and_lift();
  ASSERT_TRUE(p.until([&] { return p.station->done(); }, 60.0));
  const supervisor::RunSummary s = p.station->summary();
  EXPECT_TRUE(s.success) << s.failure_reason;
  EXPECT_EQ(p.seen().recoveries, 1);
}

TEST(HumanPath, AbortEndsTheSessionAsFailedByTheOperator) {
  Person p("/tests/web/table_slide_low.yaml", "/configs/links/test_short.yaml");
  p.approach();
  ASSERT_TRUE(p.until([&] { return p.seen().phase == session::Phase::kAwaitingOperator; }, 10.0));
  p.port.send(R"({"type":"abort"})");
  ASSERT_TRUE(p.until([&] { return p.station->done(); }, 10.0));
  const supervisor::RunSummary s = p.station->summary();
  EXPECT_FALSE(s.success);
  EXPECT_NE(s.failure_reason.find("aborted by the operator"), std::string::npos) << s.failure_reason;
}

TEST(HumanPath, ResumeWithoutAnErrorIsRefusedWithAReplyAndTheSessionGoesOn) {
  Person p("/scenarios/table_slide.yaml", "/configs/links/test_short.yaml");
  p.port.send(R"({"type":"resume"})", 7);
  p.until([] { return false; }, 0.2);
  ASSERT_FALSE(p.port.replies.empty());
  EXPECT_EQ(p.port.replies.back().client, 7u);
  EXPECT_TRUE(p.port.replies.back().error);
  EXPECT_EQ(p.seen().phase, session::Phase::kRunning);
}

TEST(HumanPath, TaskDialogueEditsAreValidatedAndAppliedInPlace) {
  Person p("/scenarios/table_slide.yaml", "/configs/links/test_short.yaml");
  p.port.send(R"({"type":"task_edit","edit":"set_flags","object":"chair","movable":true,"pushable":false})");
  p.port.send(R"({"type":"task_edit","edit":"add_wanted","pair":["table","table"]})");
  p.port.send(R"({"type":"task_edit","edit":"set_flags","object":"table","movable":false,"pushable":true})");
  p.until([] { return false; }, 0.1);
  ASSERT_EQ(p.port.replies.size(), 3u);
  EXPECT_TRUE(p.port.replies[0].error);
  EXPECT_NE(p.port.replies[0].message.find("object: unknown object 'chair'"), std::string::npos) << p.port.replies[0].message;
  EXPECT_TRUE(p.port.replies[1].error);
  EXPECT_NE(p.port.replies[1].message.find("pair: a pair needs two different objects"), std::string::npos) << p.port.replies[1].message;
  EXPECT_FALSE(p.port.replies[2].error) << p.port.replies[2].message;
  ASSERT_FALSE(p.port.scenes.empty());
  const world::Object* table = p.port.scenes.back().find("table");
  ASSERT_NE(table, nullptr);
  EXPECT_TRUE(table->pushable);
  EXPECT_FALSE(table->fixed);
  EXPECT_TRUE(p.station->live()->model().find("table")->pushable);
}

}  // namespace
}  // namespace teleprog::ui

namespace teleprog::ui {
namespace {

TEST(Spectators, TheScriptedPlanRunsAsWithoutADisplayAndTheDisplayWatchesIt) {
  const auto s = scenario::load_scenario(kSource + "/scenarios/table_slide.yaml");
  const auto profile = link::load_profile(kSource + "/configs/links/test_short.yaml");
  const auto options = station::options_for("teleprogramming", profile, &dds::link_frame_size);
  auto watched = UiStation::make(s, options, operator_for(s, "auto"));
  EXPECT_EQ(watched->kind(), OperatorKind::kScripted);
  testing::FakePort port;
  watched->attach(&port);
  run::InProcessRig with_display(s, profile, *watched);
  ASSERT_TRUE(with_display.run(120));
  auto plain = station::make_station(s, std::nullopt, options);
  run::InProcessRig without(s, profile, *plain);
  ASSERT_TRUE(without.run(120));
  EXPECT_TRUE(watched->summary().success);
  // The same commands at the same times: watching changes nothing.
  ASSERT_EQ(watched->commands().size(), plain->commands().size());
  for (std::size_t i = 0; i < plain->commands().size(); ++i) {
    EXPECT_EQ(watched->commands()[i].command.op, plain->commands()[i].command.op);
    EXPECT_EQ(watched->commands()[i].finished_s, plain->commands()[i].finished_s);
  }
  EXPECT_GT(port.published, 100);
  port.send(R"({"type":"mode","mode":"slide"})", 2);
  watched->tick(with_display.now_s());
  ASSERT_FALSE(port.replies.empty());
  EXPECT_EQ(port.replies.back().code, "spectator");
}

TEST(StartUi, ASpaceMouseThatIsNotThereIsSaidPlainly) {
  const auto s = scenario::load_scenario(kSource + "/scenarios/table_slide.yaml");
  UiOptions o;
  o.enabled = true;
  o.operator_kind = "human";
  o.input = "spacemouse";
  o.port = 0;
  try {
    start_ui(s, station::StationOptions{}, link::LinkProfile{}, o);
    GTEST_SKIP() << "a SpaceMouse and spacenavd are present on this machine";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--input spacemouse: no SpaceMouse:"), std::string::npos) << what;
    EXPECT_TRUE(what.find("libspnav") != std::string::npos || what.find("spacenavd") != std::string::npos) << what;
  }
}

TEST(StartUi, APersonOrASpaceMouseWithoutTheDisplayIsRefusedNamingTheFlag) {
  UiOptions o;
  EXPECT_NO_THROW(check_flags_without_ui(o));
  o.operator_kind = "scripted";  // what a run without a display does anyway
  EXPECT_NO_THROW(check_flags_without_ui(o));
  o.operator_kind = "human";
  EXPECT_THROW(check_flags_without_ui(o), std::invalid_argument);
  o.enabled = true;
  EXPECT_NO_THROW(check_flags_without_ui(o));
  o = UiOptions{};
  o.input = "spacemouse";
  try {
    check_flags_without_ui(o);
    ADD_FAILURE() << "--input spacemouse without --ui was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--input spacemouse needs --ui"), std::string::npos) << e.what();
  }
}

TEST(StartUi, TheOperatorIsAPersonWithoutAPlanAndScriptedOnlyWithOne) {
  const auto with_plan = scenario::load_scenario(kSource + "/scenarios/table_slide.yaml");
  const auto without = scenario::load_scenario(kSource + "/tests/web/table_slide_low.yaml");
  EXPECT_EQ(operator_for(with_plan, "auto"), OperatorKind::kScripted);
  EXPECT_EQ(operator_for(with_plan, "human"), OperatorKind::kHuman);
  EXPECT_EQ(operator_for(without, "auto"), OperatorKind::kHuman);
  EXPECT_THROW(operator_for(without, "scripted"), std::invalid_argument);
  EXPECT_THROW(operator_for(without, "robot"), std::invalid_argument);
}

}  // namespace
}  // namespace teleprog::ui
