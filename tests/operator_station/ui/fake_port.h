#pragma once
// A UiPort for the tests: the clients' messages go in as the protocol's text (parsed as the server
// parses them), and what the station hands over is kept for the test to read.
#include "operator_station/ui/protocol.h"
#include "operator_station/ui/ui_port.h"

#include <string>
#include <vector>

namespace teleprog::ui::testing {

class FakePort final : public UiPort {
 public:
  /// A client's message, as text (throws ProtocolError like the server would answer it).
  void send(const std::string& text, std::uint64_t client = 1) { inbound_.push_back({client, parse_client_message(text)}); }
  std::vector<Inbound> take() override {
    std::vector<Inbound> out;
    out.swap(inbound_);
    return out;
  }
  void publish(const session::SessionOutput& out, double t_s) override {
    frame.t_s = t_s;
    frame.add(out);
    ++published;
  }
  void publish_scene(const world::Scene& scene) override { scenes.push_back(scene); }
  void reply(std::uint64_t client, bool error, const std::string& code, const std::string& message) override {
    replies.push_back({client, error, code, message});
  }
  void finish(bool ok, const std::string& text) override {
    finished = true;
    success = ok;
    summary = text;
  }

  DisplayFrame frame;  ///< the state as last handed over, with every event since the start
  int published = 0;
  std::vector<world::Scene> scenes;
  std::vector<DisplayFrame::Reply> replies;
  bool finished = false;
  bool success = false;
  std::string summary;

 private:
  std::vector<Inbound> inbound_;
};

}  // namespace teleprog::ui::testing
