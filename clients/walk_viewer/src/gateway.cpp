#include "walk/viewer/gateway.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <pthread.h>
#include <time.h>

#include <deque>
#include <filesystem>
#include <mutex>
#include <random>
#include <stdexcept>

namespace walk::viewer {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace fs = std::filesystem;
using tcp = asio::ip::tcp;

std::string randomToken() {
  std::random_device rd;
  static const char* hex = "0123456789abcdef";
  std::string t;
  for (int i = 0; i < 4; ++i) {
    std::uint32_t v = rd();
    for (int k = 0; k < 8; ++k, v >>= 4) t.push_back(hex[v & 0xf]);
  }
  return t;
}

bool tokensEqual(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0 && !a.empty();
}

const char* contentType(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".jsonl") return "application/x-ndjson";
  if (ext == ".urdf" || ext == ".xml" || ext == ".xacro") return "application/xml";
  if (ext == ".dae") return "model/vnd.collada+xml";
  if (ext == ".stl" || ext == ".STL") return "model/stl";
  if (ext == ".obj") return "model/obj";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".yaml" || ext == ".yml") return "text/yaml; charset=utf-8";
  return "application/octet-stream";
}

std::string resolveUnder(const std::string& folder, const std::string& rel) {
  if (rel.find('\0') != std::string::npos) return {};
  fs::path p(rel);
  if (p.is_absolute()) return {};
  for (const auto& part : p)
    if (part == "..") return {};
  std::error_code ec;
  const fs::path full = fs::path(folder) / p;
  if (!fs::is_regular_file(full, ec)) return {};
  return full.string();
}

namespace {

// %XX and '+' decoding of a URL path or query value.
std::string urlDecode(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

std::string queryValue(std::string_view target, std::string_view key) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const std::size_t amp = rest.find('&');
    const std::string_view kv = rest.substr(0, amp);
    const std::size_t eq = kv.find('=');
    if (kv.substr(0, eq) == key) return eq == std::string_view::npos ? std::string() : urlDecode(kv.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return {};
}

struct Frame {
  std::shared_ptr<const std::string> text;
  bool droppable = false;
};

}  // namespace

struct Gateway::Impl {
  Gateway& owner;
  asio::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  std::uint64_t next_session = 1;
  struct WsSession;
  std::map<std::uint64_t, std::weak_ptr<WsSession>> sessions;  // io thread only
  mutable std::mutex counters_mutex;
  GatewayCounters counters;

  explicit Impl(Gateway& g) : owner(g) {}

  void count(std::uint64_t GatewayCounters::*field, std::uint64_t n = 1) {
    std::lock_guard<std::mutex> lock(counters_mutex);
    counters.*field += n;
  }

  struct WsSession : std::enable_shared_from_this<WsSession> {
    Impl& impl;
    websocket::stream<beast::tcp_stream> ws;
    std::uint64_t id;
    bool commander;
    beast::flat_buffer buffer;
    std::deque<Frame> queue;
    bool writing = false, open = false;

    WsSession(Impl& i, tcp::socket&& socket, std::uint64_t session_id, bool cmd)
        : impl(i), ws(std::move(socket)), id(session_id), commander(cmd) {}

    void accept(http::request<http::string_body> req) {
      ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws.read_message_max(64 * 1024);
      ws.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
        if (ec) return;
        self->open = true;
        self->impl.sessions[self->id] = self;
        self->impl.owner.clients_.fetch_add(1);
        self->impl.count(&GatewayCounters::ws_opened);
        if (self->impl.owner.on_open_) self->impl.owner.on_open_(self->id, self->commander);
        self->read();
        if (!self->queue.empty() && !self->writing) self->write();
      });
    }

    void read() {
      ws.async_read(buffer, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return self->close();
        ClientMessage m{self->id, self->commander, beast::buffers_to_string(self->buffer.data())};
        self->buffer.consume(self->buffer.size());
        if (self->impl.owner.on_message_) self->impl.owner.on_message_(m);
        self->read();
      });
    }

    void send(const Frame& f) {
      if (f.droppable) {
        std::size_t n = 0;
        for (const Frame& q : queue) n += q.droppable;
        if (n >= impl.owner.options_.max_queued_droppable) {
          // Drop the oldest droppable frame that is not being written.
          for (auto it = queue.begin() + (writing ? 1 : 0); it != queue.end(); ++it) {
            if (it->droppable) {
              queue.erase(it);
              impl.count(&GatewayCounters::frames_dropped);
              break;
            }
          }
        }
      }
      queue.push_back(f);
      impl.count(&GatewayCounters::frames_queued);
      if (open && !writing) write();
    }

    void write() {
      writing = true;
      ws.text(true);
      ws.async_write(asio::buffer(*queue.front().text), [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return self->close();
        self->impl.count(&GatewayCounters::frames_sent);
        self->queue.pop_front();
        if (!self->queue.empty()) {
          self->write();
        } else {
          self->writing = false;
        }
      });
    }

    void close() {
      if (!open) return;
      open = false;
      impl.sessions.erase(id);
      impl.owner.clients_.fetch_sub(1);
      impl.count(&GatewayCounters::ws_closed);
      queue.clear();
    }
  };

  struct HttpSession : std::enable_shared_from_this<HttpSession> {
    Impl& impl;
    beast::tcp_stream stream;
    beast::flat_buffer buffer;
    http::request<http::string_body> req;

    HttpSession(Impl& i, tcp::socket&& s) : impl(i), stream(std::move(s)) {}

    void read() {
      req = {};
      stream.expires_after(std::chrono::seconds(30));
      http::async_read(stream, buffer, req, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return;
        self->handle();
      });
    }

    template <class Response>
    void reply(Response&& res) {
      auto sp = std::make_shared<std::decay_t<Response>>(std::forward<Response>(res));
      http::async_write(stream, *sp, [self = shared_from_this(), sp](beast::error_code ec, std::size_t) {
        if (ec || sp->need_eof()) {
          beast::error_code ignored;
          self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        self->read();
      });
    }

    void error(http::status status, const std::string& why) {
      http::response<http::string_body> res{status, req.version()};
      res.set(http::field::content_type, "text/plain; charset=utf-8");
      res.keep_alive(req.keep_alive());
      res.body() = why + "\n";
      res.prepare_payload();
      reply(std::move(res));
    }

    void handle() {
      impl.count(&GatewayCounters::http_requests);
      const std::string target(req.target());
      const std::string path = urlDecode(std::string_view(target).substr(0, target.find('?')));
      if (websocket::is_upgrade(req)) {
        if (path != "/ws") return error(http::status::not_found, "no WebSocket at " + path + " (it is /ws)");
        const std::string token = queryValue(target, "token");
        const bool commander = tokensEqual(token, impl.owner.options_.token);
        if (!token.empty() && !commander) impl.count(&GatewayCounters::ws_refused_token);
        stream.expires_never();
        auto ws = std::make_shared<WsSession>(impl, stream.release_socket(), impl.next_session++, commander);
        ws->accept(std::move(req));
        return;
      }
      if (req.method() != http::verb::get && req.method() != http::verb::head)
        return error(http::status::method_not_allowed, "only GET and HEAD");
      std::string file;
      if (path == "/" || path == "/index.html") {
        file = resolveUnder(impl.owner.options_.web_dir, "index.html");
      } else if (auto it = impl.owner.options_.files.find(path); it != impl.owner.options_.files.end()) {
        file = it->second;
      } else {
        for (const auto& [prefix, folder] : impl.owner.options_.mounts) {
          if (path.rfind(prefix, 0) == 0) {
            file = resolveUnder(folder, path.substr(prefix.size()));
            break;
          }
        }
        if (file.empty() && path.rfind("/dist/", 0) == 0) file = resolveUnder(impl.owner.options_.web_dir, path.substr(1));
      }
      if (file.empty()) return error(http::status::not_found, "not found: " + path);
      beast::error_code ec;
      http::file_body::value_type body;
      body.open(file.c_str(), beast::file_mode::scan, ec);
      if (ec) return error(http::status::not_found, "cannot read " + path + ": " + ec.message());
      const auto size = body.size();
      if (req.method() == http::verb::head) {
        http::response<http::empty_body> res{http::status::ok, req.version()};
        res.set(http::field::content_type, contentType(file));
        res.content_length(size);
        res.keep_alive(req.keep_alive());
        return reply(std::move(res));
      }
      http::response<http::file_body> res{std::piecewise_construct, std::make_tuple(std::move(body)),
                                          std::make_tuple(http::status::ok, req.version())};
      res.set(http::field::content_type, contentType(file));
      res.set(http::field::cache_control, "no-cache");
      res.content_length(size);
      res.keep_alive(req.keep_alive());
      reply(std::move(res));
    }
  };

  void acceptLoop() {
    acceptor.async_accept(asio::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
      if (!acceptor.is_open()) return;
      if (!ec) std::make_shared<HttpSession>(*this, std::move(socket))->read();
      acceptLoop();
    });
  }
};

Gateway::Gateway(GatewayOptions options) : options_(std::move(options)), impl_(std::make_unique<Impl>(*this)) {
  if (options_.token.empty()) options_.token = randomToken();
}

Gateway::~Gateway() { stop(); }

void Gateway::start() {
  beast::error_code ec;
  const auto address = asio::ip::make_address(options_.address, ec);
  if (ec) throw std::runtime_error("walk-viewer: '" + options_.address + "' is not an IP address: " + ec.message());
  const tcp::endpoint endpoint(address, options_.port);
  auto& acc = impl_->acceptor;
  acc.open(endpoint.protocol(), ec);
  if (!ec) acc.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acc.bind(endpoint, ec);
  if (!ec) acc.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("walk-viewer: cannot listen on " + options_.address + ":" + std::to_string(options_.port) + ": " +
                             ec.message());
  port_ = acc.local_endpoint().port();
  impl_->acceptLoop();
  io_thread_ = std::thread([this] { impl_->ioc.run(); });
}

void Gateway::stop() {
  if (!io_thread_.joinable()) return;
  asio::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
    for (auto& [id, weak] : impl_->sessions)
      if (auto s = weak.lock()) s->ws.next_layer().socket().close(ec);
    impl_->ioc.stop();
  });
  io_thread_.join();
}

std::string Gateway::url() const {
  return "http://" + options_.address + ":" + std::to_string(port_) + "/?token=" + options_.token;
}

void Gateway::broadcast(std::string text, bool droppable) {
  Frame f{std::make_shared<const std::string>(std::move(text)), droppable};
  asio::post(impl_->ioc, [this, f] {
    for (auto& [id, weak] : impl_->sessions)
      if (auto s = weak.lock()) s->send(f);
  });
}

void Gateway::sendTo(std::uint64_t session, std::string text) {
  Frame f{std::make_shared<const std::string>(std::move(text)), false};
  asio::post(impl_->ioc, [this, session, f] {
    auto it = impl_->sessions.find(session);
    if (it != impl_->sessions.end())
      if (auto s = it->second.lock()) s->send(f);
  });
}

double Gateway::ioThreadCpuSeconds() const {
  if (!io_thread_.joinable()) return 0.0;
  clockid_t id;
  if (pthread_getcpuclockid(const_cast<std::thread&>(io_thread_).native_handle(), &id) != 0) return 0.0;
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

GatewayCounters Gateway::counters() const {
  std::lock_guard<std::mutex> lock(impl_->counters_mutex);
  return impl_->counters;
}

}  // namespace walk::viewer
