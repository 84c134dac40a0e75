// The station loop with and without a browser watching (issue 17, performance): the default
// scenario (scenarios/table_slide.yaml, its scripted plan) on the in-process rig paced at
// wall-clock time over the earth-moon link, once as the plain live station and once as the
// UiStation with the browser server and one WebSocket client reading every frame (30 Hz).
// Segments alternate (plain, UI, plain, UI, ...; each the whole task, ~10 s) so that both see the
// same machine; each times every
// station tick that ran a loop cycle (the work of the station loop's cycle: session, generator,
// supervisor, and with the UI the hand-over to the server) and reports p50, p99 and the ratio of
// the p99s, and the WebSocket traffic: bytes per frame, and per second at 30 frames a second.
//   tp_ui_bench [--pairs N] [--link configs/links/earth_moon.yaml] [--port P]
#include "common/link_profile/link_profile.h"
#include "common/scenario/scenario.h"
#include "common/time/clock.h"
#include "idl/dds/dds_endpoint.h"
#include "operator_station/ui/server.h"
#include "operator_station/ui/ui_run.h"
#include "operator_station/ui/ui_station.h"
#include "tools/run/rig.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace teleprog;

/// Times the ticks of a station that ran a loop cycle (the session's last cycle time moved).
class TimedStation final : public station::Station {
 public:
  explicit TimedStation(station::Station& inner) : inner_(inner) {}
  void receive(const transport::Message& m, double now_s) override { inner_.receive(m, now_s); }
  std::vector<transport::Message> tick(double now_s) override {
    const double t0 = time::SteadyClock::steady_now_s();
    auto out = inner_.tick(now_s);
    const double dt_us = 1e6 * (time::SteadyClock::steady_now_s() - t0);
    const double cycle_s = inner_.live()->output().t_s;
    if (cycle_s != last_cycle_s_) cycle_us.push_back(dt_us);
    last_cycle_s_ = cycle_s;
    return out;
  }
  bool done() const override { return inner_.done(); }
  std::optional<double> next_event_s(double now_s) const override { return inner_.next_event_s(now_s); }
  supervisor::RunSummary summary() const override { return inner_.summary(); }
  const std::vector<supervisor::TrackedCommand>& commands() const override { return inner_.commands(); }
  const supervisor::FoldedHistory& folded() const override { return inner_.folded(); }
  std::vector<station::SentStream> take_streams() override { return inner_.take_streams(); }
  std::optional<supervisor::RemoteError> take_error() override { return inner_.take_error(); }
  const session::StationSession* live() const override { return inner_.live(); }

  std::vector<double> cycle_us;

 private:
  station::Station& inner_;
  double last_cycle_s_ = -1;
};

struct Segment {
  std::vector<double> cycle_us;
  double wall_s = 0;
  std::uint64_t client_bytes = 0;
  std::uint64_t client_frames = 0;
  std::uint64_t server_bytes = 0;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

std::string assets_dir() {
  const std::string built = ui::default_assets_dir();
  if (std::filesystem::exists(built + "/index.html")) return built;
  const std::string dir = std::filesystem::temp_directory_path() / "tp_ui_bench_assets";  // the page is not needed here
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/index.html") << "<html></html>";
  return dir;
}

Segment run_segment(const scenario::Scenario& s, const link::LinkProfile& link, bool with_ui, double seconds, std::uint16_t port) {
  const station::StationOptions options = station::options_for("teleprogramming", link, &dds::link_frame_size);
  std::unique_ptr<station::Station> plain;
  std::unique_ptr<ui::UiStation> display;
  std::unique_ptr<ui::UiServer> server;
  std::unique_ptr<ui::TestClient> client;
  if (with_ui) {
    display = ui::UiStation::make(s, options, ui::OperatorKind::kScripted);
    ui::ServerOptions so;
    so.port = port;
    so.assets_dir = assets_dir();
    server = std::make_unique<ui::UiServer>(display->display_model(link), so);
    display->attach(server.get());
    client = std::make_unique<ui::TestClient>("127.0.0.1", server->port());
  } else {
    plain = station::make_station(s, std::nullopt, options);
  }
  TimedStation timed(with_ui ? static_cast<station::Station&>(*display) : *plain);
  run::RigOptions ro;
  ro.paced = true;
  ro.link_stats_period_s = with_ui ? 1.0 : 0.0;
  run::InProcessRig rig(s, link, timed, ro);
  const double t0 = time::SteadyClock::steady_now_s();
  std::uint64_t frames = 0;
  const std::uint64_t bytes0 = client ? client->bytes_received() : 0;
  rig.run(seconds);
  Segment seg;
  seg.wall_s = time::SteadyClock::steady_now_s() - t0;
  if (client) {
    while (auto m = client->receive(0.0)) frames += m->find("\"type\":\"frame\"") != std::string::npos;
    seg.client_bytes = client->bytes_received() - bytes0;
    seg.client_frames = frames;
    seg.server_bytes = server->counters().bytes_sent;
  }
  seg.cycle_us = std::move(timed.cycle_us);
  if (!timed.done()) std::fprintf(stderr, "the task did not finish within %.0f s\n", seconds);
  return seg;
}

void print(const char* label, const std::vector<double>& us) {
  std::printf("  %-28s %6zu cycles  p50 %8.1f us  p99 %8.1f us  max %8.1f us\n", label, us.size(), percentile(us, 0.5),
              percentile(us, 0.99), us.empty() ? 0.0 : *std::max_element(us.begin(), us.end()));
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = 120;  // mission-time limit of one task
  int pairs = 5;
  std::string link_file = "configs/links/earth_moon.yaml";
  std::uint16_t port = 0;
  for (int i = 1; i + 1 < argc; ++i) {  // (scripts/bench's --benchmark_min_time is ignored)
    if (!std::strcmp(argv[i], "--pairs")) pairs = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--link")) link_file = argv[++i];
    else if (!std::strcmp(argv[i], "--port")) port = static_cast<std::uint16_t>(std::stoi(argv[++i]));
  }
  const std::string source = TELEPROG_SOURCE_DIR;
  const auto s = scenario::load_scenario(source + "/scenarios/table_slide.yaml");
  const auto link = link::load_profile(source + "/" + link_file);
  std::vector<double> plain, with_ui;
  std::uint64_t bytes = 0, frames = 0;
  double ui_wall_s = 0;
  for (int rep = 0; rep < pairs; ++rep) {
    const Segment a = run_segment(s, link, false, seconds, port);
    plain.insert(plain.end(), a.cycle_us.begin(), a.cycle_us.end());
    const Segment b = run_segment(s, link, true, seconds, port);
    with_ui.insert(with_ui.end(), b.cycle_us.begin(), b.cycle_us.end());
    bytes += b.client_bytes;
    frames += b.client_frames;
    ui_wall_s += b.wall_s;
  }
  std::printf("station loop cycles, table_slide over %s, paced, %d runs of the task each, alternating:\n", link.name.c_str(), pairs);
  print("no browser", plain);
  print("one browser client (30 Hz)", with_ui);
  const double p99_plain = percentile(plain, 0.99), p99_ui = percentile(with_ui, 0.99);
  std::printf("  p99 ratio (with / without): %.3f   p50 ratio: %.3f\n", p99_plain > 0 ? p99_ui / p99_plain : 0.0,
              percentile(plain, 0.5) > 0 ? percentile(with_ui, 0.5) / percentile(plain, 0.5) : 0.0);
  const double per_frame = frames ? static_cast<double>(bytes) / static_cast<double>(frames) : 0.0;
  std::printf("WebSocket to the client: %.0f B per frame, %.1f kB/s at 30 frames/s; over the runs %.1f kB/s, %.1f frames/s\n",
              per_frame, 30 * per_frame / 1000.0, bytes / ui_wall_s / 1000.0, frames / ui_wall_s);
  return 0;
}
