#pragma once
// The station's browser server (the UiPort of ui_port.h): HTTP for the display's static assets
// and one WebSocket ("/ws") per browser for the session, on a thread of its own. Boost.Beast lives
// in server.cpp only (it is heavy to compile); this header names none of it.
//
//   ui::UiServer server(display_model, {.address = "127.0.0.1", .port = 8080, .assets_dir = dir});
//   std::printf("open %s\n", server.url().c_str());
//   loop: for (auto& in : server.take()) ...; server.publish(session.output(), now);
//
// Clients: every browser gets "hello" (the model) and then a "frame" whenever the session
// changed, at most at `frame_rate_hz`. One client at a time holds the controls (take_control /
// release_control); the others watch. A client's bad or oversized message gets an "error" reply and a log line and
// never stops the session; a client whose queue of unsent messages overflows (it reads too
// slowly) is disconnected. When the controller's axes are not refreshed within axes_timeout_s (a
// browser tab that lost focus, a dropped connection) the server zeroes them (a dead man's switch).

#include "operator_station/ui/ui_port.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace teleprog::ui {

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< a loopback address unless `token` is set (access.h)
  std::uint16_t port = 8080;          ///< 0: any free port (tests)
  std::string token;                  ///< every connection must present it ("" none)
  std::string assets_dir;             ///< index.html and the bundle (web/, built into the build tree)
  /// The frame timer: a frame goes out at most this often, and only when the session changed
  /// (its loop cycles at 30 Hz): twice the cycle rate, so no cycle waits a whole period.
  double frame_rate_hz = 60.0;
  double axes_timeout_s = 1.0;        ///< the controller's axes are zeroed when older than this
};

class UiServer final : public UiPort {
 public:
  /// Binds and starts serving. @throws std::invalid_argument from check_access_options or for a
  /// non-positive rate; std::runtime_error naming address:port when it cannot listen there.
  UiServer(DisplayModel model, ServerOptions options);
  ~UiServer() override;
  UiServer(const UiServer&) = delete;
  UiServer& operator=(const UiServer&) = delete;

  std::uint16_t port() const;
  /// The page's URL (with ?token=... when a token is set).
  std::string url() const;

  std::vector<Inbound> take() override;
  void publish(const session::SessionOutput& out, double t_s) override;
  void publish_scene(const world::Scene& scene) override;
  void reply(std::uint64_t client, bool error, const std::string& code, const std::string& message) override;
  void finish(bool success, const std::string& summary) override;

  /// Sends what the loop handed over last (the final frame, "done") now and waits until every
  /// client has it, or timeout_s passed: before the process ends.
  void flush(double timeout_s);

  struct Counters {
    std::uint64_t connections = 0;    ///< WebSocket clients accepted so far
    std::uint64_t refused = 0;        ///< requests refused for a missing or wrong token
    std::uint64_t rejected = 0;       ///< client messages rejected (bad, oversized, not allowed)
    std::uint64_t frames = 0;         ///< frames encoded (each sent to every client)
    std::uint64_t messages_sent = 0;  ///< WebSocket messages written, all clients
    std::uint64_t bytes_sent = 0;     ///< their payload bytes
  };
  Counters counters() const;
  /// Clients connected now.
  std::size_t clients() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A WebSocket client of the station (tests, benchmarks): connects to ws://host:port/target
/// and reads on a thread of its own. @throws std::runtime_error when the connection or the
/// handshake fails (the message says which, with the HTTP status of a refused handshake).
class TestClient {
 public:
  TestClient(const std::string& host, std::uint16_t port, const std::string& target = "/ws");
  ~TestClient();
  TestClient(const TestClient&) = delete;
  TestClient& operator=(const TestClient&) = delete;
  void send(const std::string& text);
  /// The next message received within timeout_s; nullopt when none came (or the connection closed).
  std::optional<std::string> receive(double timeout_s);
  /// The next message whose "type" is `type` within timeout_s (others are skipped).
  std::optional<std::string> receive_type(const std::string& type, double timeout_s);
  std::uint64_t bytes_received() const;
  bool closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One HTTP GET of http://host:port/target (tests): the status code and the body.
/// @throws std::runtime_error when no connection can be made.
std::pair<int, std::string> http_get(const std::string& host, std::uint16_t port, const std::string& target,
                                     const std::string& cookie = "");

}  // namespace teleprog::ui
