#pragma once
// The web gateway of walk-viewer (docs/VIEWER.md): an HTTP server for the bundled page and the
// robot's files, and a WebSocket (/ws) that streams JSON messages to every page and passes the
// pages' commands on. Boost.Beast over one io thread; bound to 127.0.0.1 by default.
//
// A page commands only when it opened /ws?token=<token> with the token printed at start; a page
// without it (or with another) only watches: ClientMessage::commander is false for it.
// Messages to the pages are shared (one encoding for every page). A page that reads slower than
// the stream gets at most max_queued_droppable frames queued: older droppable frames (the state)
// are dropped for it, never the others (terrain, status, replies).
#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>

namespace walk::viewer {

struct GatewayOptions {
  std::string address = "127.0.0.1";
  unsigned short port = 8080;         // 0: a free port (port() tells which)
  std::string web_dir;                // index.html, dist/viewer.js
  std::string token;                  // empty: a random 128-bit token (hex)
  // URL prefix ("/robot/") -> folder served below it (read only, no listing).
  std::map<std::string, std::string> mounts;
  // URL path -> one file.
  std::map<std::string, std::string> files;
  std::size_t max_queued_droppable = 4;
};

struct ClientMessage {
  std::uint64_t session = 0;
  bool commander = false;  // opened with the right token
  std::string text;
};

struct GatewayCounters {
  std::uint64_t frames_queued = 0, frames_sent = 0, frames_dropped = 0;
  std::uint64_t http_requests = 0, ws_opened = 0, ws_closed = 0, ws_refused_token = 0;
};

class Gateway {
 public:
  explicit Gateway(GatewayOptions options);
  ~Gateway();
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;

  // Callbacks run on the io thread; set them before start().
  void onMessage(std::function<void(const ClientMessage&)> f) { on_message_ = std::move(f); }
  void onOpen(std::function<void(std::uint64_t session, bool commander)> f) { on_open_ = std::move(f); }

  // Binds and listens (throws std::runtime_error naming the address when it cannot) and starts
  // the io thread.
  void start();
  void stop();

  unsigned short port() const { return port_; }
  const std::string& token() const { return options_.token; }
  std::string url() const;  // http://address:port/?token=...

  // Thread safe. droppable: a frame a slow page may miss (the state).
  void broadcast(std::string text, bool droppable);
  void sendTo(std::uint64_t session, std::string text);

  std::size_t clients() const { return clients_.load(); }
  // CPU time the io thread (HTTP, WebSocket framing and writes to every page) has used [s].
  double ioThreadCpuSeconds() const;
  GatewayCounters counters() const;

  struct Impl;

 private:
  GatewayOptions options_;
  std::function<void(const ClientMessage&)> on_message_;
  std::function<void(std::uint64_t, bool)> on_open_;
  std::unique_ptr<Impl> impl_;
  std::thread io_thread_;
  unsigned short port_ = 0;
  std::atomic<std::size_t> clients_{0};
};

// A random 128-bit token, 32 hex digits (std::random_device).
std::string randomToken();
// Equal without an early exit on the first differing character.
bool tokensEqual(const std::string& a, const std::string& b);
// MIME type from a file name's extension.
const char* contentType(const std::string& path);
// A URL path below a mount resolved to a file in folder; empty when it leaves the folder
// ("..", absolute parts) or is not a regular file.
std::string resolveUnder(const std::string& folder, const std::string& relative_url_path);

}  // namespace walk::viewer
