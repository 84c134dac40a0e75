// The Boost.Beast part of the browser server (server.h): the only translation unit that includes
// Beast. One io_context on one thread runs the acceptor, every HTTP and WebSocket session and the
// frame timer, so the sessions' state needs no lock; what the station loop hands over (frames,
// scene, replies, the end) and what it takes (the clients' commands) passes through Impl::mutex.
#include "operator_station/ui/server.h"

#include "common/log/log.h"
#include "operator_station/ui/access.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace teleprog::ui {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

// A client this many messages behind is disconnected (≈ 4 s of frames at 30 Hz).
constexpr std::size_t kMaxQueuedMessages = 120;
// Hard limit of one WebSocket message (beyond it the connection fails); messages between
// kMaxClientMessageBytes and this are answered with an "error" and the connection stays.
constexpr std::size_t kReadLimitBytes = 1 << 20;

const char* content_type(std::string_view path) {
  const auto ends = [&](std::string_view ext) {
    return path.size() >= ext.size() && path.substr(path.size() - ext.size()) == ext;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".png")) return "image/png";
  if (ends(".json") || ends(".map")) return "application/json";
  return "application/octet-stream";
}

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

struct UiServer::Impl {
  class WsSession;
  class HttpSession;

  Impl(DisplayModel m, ServerOptions o) : model(std::move(m)), options(std::move(o)), acceptor(ioc), timer(ioc) {}

  DisplayModel model;
  ServerOptions options;
  net::io_context ioc{1};
  tcp::acceptor acceptor;
  net::steady_timer timer;
  std::thread thread;

  // Shared with the station loop (under mutex).
  mutable std::mutex mutex;
  DisplayFrame pending;
  bool has_frame = false;
  std::vector<Inbound> inbound;
  std::optional<world::Scene> scene;
  std::vector<DisplayFrame::Reply> replies;
  std::optional<std::pair<bool, std::string>> finished;

  // The io thread's own.
  std::map<std::uint64_t, std::shared_ptr<WsSession>> sessions;
  std::uint64_t next_id = 1;
  std::uint64_t controller = 0;
  double controller_axes_s = -1;  // steady time of the controller's last non-zero axes (-1: zero)
  DisplayFrame sending;           // the frame being encoded (swapped with pending)
  std::string done_message;       // once finished
  std::atomic<double> last_t_s{0.0};

  std::atomic<std::uint64_t> connections{0}, refused{0}, rejected{0}, frames{0}, messages_sent{0}, bytes_sent{0};

  void listen();
  void accept();
  void tick();
  void broadcast(const std::shared_ptr<const std::string>& text);
  void send_to(std::uint64_t client, std::string text);
  void on_open(const std::shared_ptr<WsSession>& s);
  void on_close(std::uint64_t client);
  void on_text(std::uint64_t client, const std::string& text);
  void take_command(std::uint64_t client, const ClientCommand& c);
  void set_controller(std::uint64_t client);
  void push_inbound(std::uint64_t client, const ClientCommand& c) {
    std::lock_guard<std::mutex> lock(mutex);
    inbound.push_back({client, c});
  }
  void zero_axes(std::uint64_t client) {
    ClientCommand c;
    c.kind = CommandKind::kAxes;
    push_inbound(client, c);
    controller_axes_s = -1;
  }
  void refuse(std::uint64_t client, const std::string& code, const std::string& message) {
    ++rejected;
    log::warn("ui: client {}: {}: {}", client, code, message);
    send_to(client, encode_reply(true, code, message));
  }
};

class UiServer::Impl::WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(Impl& impl, tcp::socket socket, std::uint64_t id) : impl_(impl), ws_(std::move(socket)), id_(id) {}

  void run(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(kReadLimitBytes);
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->impl_.on_open(self);
      self->read();
    });
  }

  void send(std::shared_ptr<const std::string> text) {
    if (closing_) return;
    queue_.push_back(std::move(text));
    if (queue_.size() > kMaxQueuedMessages) {
      log::warn("ui: client {} reads too slowly ({} messages queued): disconnected", id_, queue_.size());
      closing_ = true;
      beast::get_lowest_layer(ws_).cancel();
      return;
    }
    if (queue_.size() == 1) write();
  }

  std::uint64_t id() const { return id_; }
  bool idle() const { return queue_.empty() || closing_; }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->impl_.on_close(self->id_);
        return;
      }
      const std::string text = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      self->impl_.on_text(self->id_, text);
      self->read();
    });
  }

  void write() {
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
      if (ec) return;  // the read side reports the close
      ++self->impl_.messages_sent;
      self->impl_.bytes_sent += n;
      self->queue_.pop_front();
      if (!self->queue_.empty()) self->write();
    });
  }

  Impl& impl_;
  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  std::uint64_t id_;
  bool closing_ = false;
};

class UiServer::Impl::HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(Impl& impl, tcp::socket socket) : impl_(impl), stream_(std::move(socket)) {}

  void read() {
    request_ = {};
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, request_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (!ec) self->handle();
    });
  }

 private:
  void handle() {
    const std::string target(request_.target());
    const std::string cookie(request_[http::field::cookie]);
    if (!authorized(impl_.options.token, target, cookie)) {
      ++impl_.refused;
      log::warn("ui: refused {} {} (no or wrong token)", std::string(request_.method_string()), target);
      return respond(http::status::unauthorized, "text/plain", "this station needs its token (the URL it printed)\n");
    }
    if (websocket::is_upgrade(request_)) {
      if (path_of(target) != "/ws") return respond(http::status::not_found, "text/plain", "WebSocket at /ws only\n");
      stream_.expires_never();
      const std::uint64_t id = impl_.next_id++;
      std::make_shared<WsSession>(impl_, stream_.release_socket(), id)->run(std::move(request_));
      return;
    }
    if (request_.method() != http::verb::get) return respond(http::status::method_not_allowed, "text/plain", "GET only\n");
    std::string path(path_of(target));
    if (path == "/") path = "/index.html";
    if (path.find("..") != std::string::npos) return respond(http::status::forbidden, "text/plain", "no\n");
    std::ifstream file(impl_.options.assets_dir + path, std::ios::binary);
    if (!file) return respond(http::status::not_found, "text/plain", "not found: " + path + "\n");
    std::ostringstream body;
    body << file.rdbuf();
    respond(http::status::ok, content_type(path), body.str());
  }

  void respond(http::status status, const std::string& type, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, request_.version());
    res->set(http::field::server, "teleprog operator_station");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    if (!impl_.options.token.empty() && status == http::status::ok) {
      res->set(http::field::set_cookie, std::string(kTokenCookie) + "=" + impl_.options.token + "; Path=/; HttpOnly; SameSite=Strict");
    }
    res->body() = std::move(body);
    res->keep_alive(request_.keep_alive());
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (res->keep_alive()) {
        self->read();
      } else {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      }
    });
  }

  Impl& impl_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
};

void UiServer::Impl::listen() {
  beast::error_code ec;
  const auto address = net::ip::make_address(options.address == "localhost" ? "127.0.0.1" : options.address, ec);
  if (ec) throw std::invalid_argument("--ui-address: '" + options.address + "': " + ec.message());
  const tcp::endpoint at(address, options.port);
  const std::string where = options.address + ":" + std::to_string(options.port);
  acceptor.open(at.protocol(), ec);
  if (!ec) acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(at, ec);
  if (!ec) acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("the UI server cannot listen on " + where + ": " + ec.message());
}

void UiServer::Impl::accept() {
  acceptor.async_accept(ioc, [this](beast::error_code ec, tcp::socket socket) {
    if (ec) return;  // closed
    std::make_shared<HttpSession>(*this, std::move(socket))->read();
    accept();
  });
}

void UiServer::Impl::broadcast(const std::shared_ptr<const std::string>& text) {
  for (auto& [id, s] : sessions) s->send(text);
}

void UiServer::Impl::send_to(std::uint64_t client, std::string text) {
  const auto it = sessions.find(client);
  if (it != sessions.end()) it->second->send(std::make_shared<const std::string>(std::move(text)));
}

void UiServer::Impl::tick() {
  std::optional<world::Scene> new_scene;
  std::vector<DisplayFrame::Reply> new_replies;
  std::optional<std::pair<bool, std::string>> end;
  bool frame = false;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (has_frame) {
      std::swap(sending, pending);
      has_frame = false;
      frame = true;
    }
    new_scene.swap(scene);
    new_replies.swap(replies);
    end.swap(finished);
  }
  if (frame && !sessions.empty()) {
    last_t_s = sending.t_s;
    broadcast(std::make_shared<const std::string>(encode_frame(model, sending)));
    ++frames;
  }
  if (frame) sending.clear_events();
  if (new_scene) broadcast(std::make_shared<const std::string>(encode_scene(*new_scene)));
  for (auto& r : new_replies) send_to(r.client, encode_reply(r.error, r.code, r.message));
  if (end) {
    done_message = encode_done(end->first, end->second);
    broadcast(std::make_shared<const std::string>(done_message));
  }
  if (controller != 0 && controller_axes_s >= 0 && steady_s() - controller_axes_s > options.axes_timeout_s) {
    log::warn("ui: client {}'s axes are {:.1f} s old: zeroed", controller, steady_s() - controller_axes_s);
    zero_axes(controller);
  }
  timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options.frame_rate_hz)));
  timer.async_wait([this](beast::error_code ec) {
    if (!ec) tick();
  });
}

void UiServer::Impl::on_open(const std::shared_ptr<WsSession>& s) {
  sessions[s->id()] = s;
  ++connections;
  ClientCommand joined;  // the loop sends the command history with its next frame
  joined.kind = CommandKind::kHello;
  push_inbound(s->id(), joined);
  log::info("ui: client {} connected ({} now)", s->id(), sessions.size());
  send_to(s->id(), encode_hello(model, s->id(), controller));
  send_to(s->id(), encode_control(controller, s->id()));
  if (!done_message.empty()) send_to(s->id(), done_message);
}

void UiServer::Impl::on_close(std::uint64_t client) {
  sessions.erase(client);
  log::info("ui: client {} disconnected ({} left)", client, sessions.size());
  if (client == controller) {
    zero_axes(client);
    set_controller(0);
  }
}

void UiServer::Impl::set_controller(std::uint64_t client) {
  controller = client;
  for (auto& [id, s] : sessions) s->send(std::make_shared<const std::string>(encode_control(controller, id)));
}

void UiServer::Impl::on_text(std::uint64_t client, const std::string& text) {
  ClientCommand c;
  try {
    c = parse_client_message(text);
  } catch (const ProtocolError& e) {
    return refuse(client, e.code(), e.what());
  }
  take_command(client, c);
}

void UiServer::Impl::take_command(std::uint64_t client, const ClientCommand& c) {
  switch (c.kind) {
    case CommandKind::kHello: return;
    case CommandKind::kPing: return send_to(client, encode_pong(c.ping_id, c.client_time_ms, last_t_s.load()));
    case CommandKind::kTakeControl:
      if (model.operator_kind != "human") {
        return refuse(client, "spectator", "the scripted operator of the scenario's plan drives this session: watch only");
      }
      if (controller != 0 && controller != client) {
        return refuse(client, "controls_held", "client " + std::to_string(controller) + " holds the controls");
      }
      return set_controller(client);
    case CommandKind::kReleaseControl:
      if (controller == client) {
        zero_axes(client);
        set_controller(0);
      }
      return;
    default: break;
  }
  if (needs_control(c.kind) && controller != client) {
    return refuse(client, "not_controller", std::string(to_string(c.kind)) + ": take the controls first");
  }
  if (c.kind == CommandKind::kAxes) {
    bool zero = true;
    for (double a : c.axes.axes) zero = zero && a == 0.0;
    controller_axes_s = zero ? -1 : steady_s();
  }
  push_inbound(client, c);
}

UiServer::UiServer(DisplayModel model, ServerOptions options) {
  check_access_options(options.address, options.token);
  if (!(options.frame_rate_hz > 0) || !(options.axes_timeout_s > 0)) {
    throw std::invalid_argument("UI server: the frame rate and the axes timeout must be > 0");
  }
  impl_ = std::make_unique<Impl>(std::move(model), std::move(options));
  impl_->listen();
  impl_->accept();
  net::post(impl_->ioc, [this] { impl_->tick(); });
  impl_->thread = std::thread([this] { impl_->ioc.run(); });
}

UiServer::~UiServer() {
  net::post(impl_->ioc, [this] {
    beast::error_code ignored;
    impl_->acceptor.close(ignored);
    impl_->timer.cancel();
    impl_->sessions.clear();
    impl_->ioc.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
}

void UiServer::flush(double timeout_s) {
  const double until = steady_s() + timeout_s;
  net::post(impl_->ioc, [this] { impl_->tick(); });
  for (;;) {
    std::promise<bool> idle;
    auto f = idle.get_future();
    net::post(impl_->ioc, [&] {
      bool all = true;
      for (const auto& [id, session] : impl_->sessions) all = all && session->idle();
      idle.set_value(all);
    });
    if (f.wait_for(std::chrono::duration<double>(timeout_s)) != std::future_status::ready || f.get()) return;
    if (steady_s() > until) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::uint16_t UiServer::port() const { return impl_->acceptor.local_endpoint().port(); }

std::string UiServer::url() const {
  std::string u = "http://" + impl_->options.address + ":" + std::to_string(port()) + "/";
  if (!impl_->options.token.empty()) u += "?token=" + impl_->options.token;
  return u;
}

std::vector<Inbound> UiServer::take() {
  std::vector<Inbound> out;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  out.swap(impl_->inbound);
  return out;
}

void UiServer::publish(const session::SessionOutput& out, double t_s) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->pending.t_s = t_s;
  impl_->pending.add(out);
  impl_->has_frame = true;
}

void UiServer::publish_scene(const world::Scene& scene) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->scene = scene;
}

void UiServer::reply(std::uint64_t client, bool error, const std::string& code, const std::string& message) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->replies.push_back({client, error, code, message});
}

void UiServer::finish(bool success, const std::string& summary) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->finished = std::make_pair(success, summary);
}

UiServer::Counters UiServer::counters() const {
  Counters c;
  c.connections = impl_->connections;
  c.refused = impl_->refused;
  c.rejected = impl_->rejected;
  c.frames = impl_->frames;
  c.messages_sent = impl_->messages_sent;
  c.bytes_sent = impl_->bytes_sent;
  return c;
}

std::size_t UiServer::clients() const {
  std::promise<std::size_t> n;
  auto f = n.get_future();
  net::post(impl_->ioc, [&] { n.set_value(impl_->sessions.size()); });
  return f.get();
}

// ---- the test client ----

struct TestClient::Impl {
  net::io_context ioc;
  websocket::stream<tcp::socket> ws{ioc};
  std::thread reader;
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<std::string> received;
  std::atomic<bool> closed{false};
  std::atomic<std::uint64_t> bytes{0};
};

TestClient::TestClient(const std::string& host, std::uint16_t port, const std::string& target)
    : impl_(std::make_unique<Impl>()) {
  beast::error_code ec;
  tcp::resolver resolver(impl_->ioc);
  const auto endpoints = resolver.resolve(host, std::to_string(port), ec);
  if (!ec) net::connect(impl_->ws.next_layer(), endpoints, ec);
  if (ec) throw std::runtime_error("cannot connect to " + host + ":" + std::to_string(port) + ": " + ec.message());
  websocket::response_type response;
  impl_->ws.read_message_max(64 << 20);
  impl_->ws.handshake(response, host + ":" + std::to_string(port), target, ec);
  if (ec) {
    throw std::runtime_error("WebSocket handshake with " + host + ":" + std::to_string(port) + target +
                             " refused: HTTP " + std::to_string(response.result_int()) + " (" + ec.message() + ")");
  }
  impl_->reader = std::thread([impl = impl_.get()] {
    for (;;) {
      beast::flat_buffer buffer;
      beast::error_code e;
      impl->ws.read(buffer, e);
      if (e) break;
      impl->bytes += buffer.size();
      std::lock_guard<std::mutex> lock(impl->mutex);
      impl->received.push_back(beast::buffers_to_string(buffer.data()));
      impl->cv.notify_all();
    }
    impl->closed = true;
    impl->cv.notify_all();
  });
}

TestClient::~TestClient() {
  beast::error_code ignored;
  impl_->ws.next_layer().shutdown(tcp::socket::shutdown_both, ignored);
  impl_->ws.next_layer().close(ignored);
  if (impl_->reader.joinable()) impl_->reader.join();
}

void TestClient::send(const std::string& text) {
  impl_->ws.text(true);
  impl_->ws.write(net::buffer(text));
}

std::optional<std::string> TestClient::receive(double timeout_s) {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  impl_->cv.wait_for(lock, std::chrono::duration<double>(timeout_s),
                     [&] { return !impl_->received.empty() || impl_->closed; });
  if (impl_->received.empty()) return std::nullopt;
  std::string s = std::move(impl_->received.front());
  impl_->received.pop_front();
  return s;
}

std::optional<std::string> TestClient::receive_type(const std::string& type, double timeout_s) {
  const double until = steady_s() + timeout_s;
  const std::string key = "\"type\":\"" + type + "\"";
  while (steady_s() < until) {
    auto m = receive(until - steady_s());
    if (!m) return std::nullopt;
    if (m->find(key) != std::string::npos) return m;
  }
  return std::nullopt;
}

std::uint64_t TestClient::bytes_received() const { return impl_->bytes; }
bool TestClient::closed() const { return impl_->closed; }

std::pair<int, std::string> http_get(const std::string& host, std::uint16_t port, const std::string& target,
                                     const std::string& cookie) {
  net::io_context ioc;
  beast::tcp_stream stream(ioc);
  tcp::resolver resolver(ioc);
  beast::error_code ec;
  const auto endpoints = resolver.resolve(host, std::to_string(port), ec);
  if (!ec) stream.connect(endpoints, ec);
  if (ec) throw std::runtime_error("cannot connect to " + host + ":" + std::to_string(port) + ": " + ec.message());
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, host);
  if (!cookie.empty()) req.set(http::field::cookie, cookie);
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  return {res.result_int(), res.body()};
}

}  // namespace teleprog::ui
