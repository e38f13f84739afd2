#include "foothold/learning/label/label_server.h"

#include <httplib.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "foothold/base/error.h"
#include "foothold/base/json_parse.h"
#include "foothold/base/shipped_data.h"

#ifndef FOOTHOLD_WEB_DIR
#error "FOOTHOLD_WEB_DIR must name the web/ folder (set by src/learning/label/CMakeLists.txt)"
#endif

namespace foothold {
namespace {

using Clock = std::chrono::steady_clock;

// A connection that sends no byte is closed after this, so that stopping the server (which
// waits for its connections) takes at most about this long even with a browser tab open (a
// browser opens connections ahead of need).
constexpr auto kIdleTimeout = std::chrono::seconds(1);
// The longest one wait for a read or a write may take inside a deadline: cpp-httplib 0.11's
// CPPHTTPLIB_READ_TIMEOUT_SECOND and CPPHTTPLIB_WRITE_TIMEOUT_SECOND (5 s each).
constexpr auto kStallTimeout = std::chrono::seconds(5);
// After an answer the server stops sending and reads what the client still sends (the rest of
// a refused body) for at most this long and this many bytes before it closes, so that the
// client reads the answer instead of a reset connection.
constexpr auto kLingerTime = std::chrono::seconds(1);
constexpr std::size_t kLingerBytes = kMaxLabelRequestBytes;
// The listen backlog: the system's largest (the kernel caps it at net.core.somaxconn).
// cpp-httplib 0.11 listens with CPPHTTPLIB_LISTEN_BACKLOG = 5 (built into the Debian library),
// which dropped 64 of 200 simultaneous connections.
constexpr int kListenBacklog = SOMAXCONN;

// The placeholder of the token in web/page/index.html, filled in when the page is served.
constexpr std::string_view kTokenMeta = R"(<meta name="foothold-token" content=")";

void Send(httplib::Response& res, const LabelApiResponse& answer) {
  res.status = answer.status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(answer.body, "application/json");
}

std::string Seconds(std::chrono::milliseconds duration) {
  std::ostringstream out;
  out << static_cast<double>(duration.count()) / 1000.0 << " s";
  return out.str();
}

// One connection as cpp-httplib reads and writes it, with a deadline for each part of the
// request: the head (request line and headers), the body, and the answer. cpp-httplib 0.11's own
// stream has only a timeout per read, which a client sending one byte a second never meets.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(socket_t sock, const LabelServerOptions& options)
      : sock_(sock), options_(options) {}

  // Waits up to kIdleTimeout for the first byte; then the head's deadline starts.
  bool WaitForRequest() {
    if (!Wait(POLLIN, Clock::now() + kIdleTimeout)) return false;
    read_deadline_ = Clock::now() + options_.head_deadline;
    return true;
  }
  // The head has been read: the body's deadline starts.
  void StartBody() {
    in_body_ = true;
    read_deadline_ = Clock::now() + options_.body_deadline;
  }
  bool timed_out() const { return timed_out_; }
  bool answered() const { return answering_; }
  // The one sentence of a 408: which part did not arrive in time.
  std::string TimeoutMessage(const httplib::Request& req) const {
    const std::string stall =
        " (or paused for " +
        Seconds(std::chrono::duration_cast<std::chrono::milliseconds>(kStallTimeout)) + ")";
    if (!in_body_) {
      return "the request line and headers did not arrive within " +
             Seconds(options_.head_deadline) + stall;
    }
    return "the body of " + QuoteForMessage(req.method) + " " + QuoteForMessage(req.path) +
           " did not arrive within " + Seconds(options_.body_deadline) + stall;
  }
  // Stops sending and reads what the client still sends, up to kLingerBytes for kLingerTime,
  // until the client closes.
  void Linger() {
    ::shutdown(sock_, SHUT_WR);
    const auto end = Clock::now() + kLingerTime;
    std::size_t drained = 0;
    char buffer[4096];
    while (drained < kLingerBytes && Wait(POLLIN, end)) {
      const ssize_t n = ::recv(sock_, buffer, sizeof(buffer), 0);
      if (n <= 0) break;
      drained += static_cast<std::size_t>(n);
    }
  }

  bool is_readable() const override { return Wait(POLLIN, read_deadline_); }
  bool is_writable() const override {
    if (!answering_) {  // the first write (a "100 Continue" or the answer)
      answering_ = true;
      write_deadline_ = Clock::now() + options_.write_deadline;
    }
    return Wait(POLLOUT, write_deadline_);
  }
  ssize_t read(char* ptr, size_t size) override {
    if (buffer_begin_ < buffer_end_) {
      const std::size_t n = std::min(size, buffer_end_ - buffer_begin_);
      std::copy_n(buffer_.data() + buffer_begin_, n, ptr);
      buffer_begin_ += n;
      return static_cast<ssize_t>(n);
    }
    if (!is_readable()) return -1;
    // cpp-httplib reads the head one byte at a time: read ahead into the buffer.
    const bool small = size < buffer_.size();
    const ssize_t n = Retry([&] {
      return ::recv(sock_, small ? buffer_.data() : ptr, small ? buffer_.size() : size, 0);
    });
    if (n <= 0 || !small) return n;
    buffer_begin_ = 0;
    buffer_end_ = static_cast<std::size_t>(n);
    return read(ptr, size);
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (!is_writable()) return -1;
    return Retry([&] { return ::send(sock_, ptr, size, MSG_NOSIGNAL); });
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    Address(::getpeername, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    Address(::getsockname, ip, port);
  }
  socket_t socket() const override { return sock_; }

 private:
  template <class F>
  static ssize_t Retry(const F& call) {
    ssize_t n;
    do {
      n = call();
    } while (n < 0 && errno == EINTR);
    return n;
  }
  // Waits for `events` until `deadline`, each wait at most kStallTimeout; false (and
  // timed_out()) when the time ran out.
  bool Wait(short events, Clock::time_point deadline) const {
    const auto remaining = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    if (remaining.count() <= 0) {
      timed_out_ = true;
      return false;
    }
    const auto wait = std::min<std::chrono::milliseconds>(
        remaining, std::chrono::duration_cast<std::chrono::milliseconds>(kStallTimeout));
    pollfd fd{sock_, events, 0};
    int ready;
    do {
      ready = ::poll(&fd, 1, static_cast<int>(wait.count()));
    } while (ready < 0 && errno == EINTR);
    if (ready == 0) timed_out_ = true;
    return ready > 0;  // readable, writable, or an error that recv() or send() then reports
  }
  template <class Name>
  void Address(Name name, std::string& ip, int& port) const {
    sockaddr_storage address{};
    socklen_t length = sizeof(address);
    ip.clear();
    port = 0;
    if (name(sock_, reinterpret_cast<sockaddr*>(&address), &length) != 0) return;
    char host[NI_MAXHOST];
    char service[NI_MAXSERV];
    if (::getnameinfo(reinterpret_cast<sockaddr*>(&address), length, host, sizeof(host), service,
                      sizeof(service), NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
      ip = host;
      port = std::atoi(service);
    }
  }

  socket_t sock_;
  const LabelServerOptions& options_;
  bool in_body_{false};
  Clock::time_point read_deadline_{Clock::now()};
  mutable bool answering_{false};
  mutable Clock::time_point write_deadline_{Clock::now()};
  mutable bool timed_out_{false};
  std::array<char, 4096> buffer_{};
  std::size_t buffer_begin_{0};
  std::size_t buffer_end_{0};
};

// The connection the calling worker thread serves (the error handler and routes ask it whether
// a deadline passed).
thread_local ConnectionStream* t_connection = nullptr;

// cpp-httplib's server with ConnectionStream for every connection: one request per connection,
// with deadlines; Stop() also closes the connections still sending their head.
class GuardedServer final : public httplib::Server {
 public:
  explicit GuardedServer(const LabelServerOptions& options) : options_(options) {
    const int threads = std::max(1, options_.worker_threads);
    new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  }

  // Raises the backlog of the bound socket: a second listen() on a listening socket sets it
  // anew (Linux).
  bool RaiseBacklog() { return ::listen(svr_sock_, kListenBacklog) == 0; }

  void StopServing() {
    stop();
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    for (const socket_t sock : in_head_) ::shutdown(sock, SHUT_RDWR);
  }

 private:
  bool process_and_close_socket(socket_t sock) override {
    bool served = false;
    if (Enter(sock)) {
      ConnectionStream strm(sock, options_);
      t_connection = &strm;
      if (strm.WaitForRequest()) {
        bool closed = false;
        served = process_request(strm, /*close_connection=*/true, closed, [&](httplib::Request&) {
          Leave(sock);  // past its head: Stop() lets it finish
          strm.StartBody();
        });
      }
      t_connection = nullptr;
      Leave(sock);
      if (strm.answered() && !strm.timed_out() && !Stopping()) strm.Linger();
    }
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
    return served;
  }

  bool Enter(socket_t sock) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return false;
    in_head_.insert(sock);
    return true;
  }
  void Leave(socket_t sock) {
    std::lock_guard<std::mutex> lock(mutex_);
    in_head_.erase(sock);
  }
  bool Stopping() {
    std::lock_guard<std::mutex> lock(mutex_);
    return stopping_;
  }

  const LabelServerOptions& options_;
  std::mutex mutex_;  // guards in_head_ and stopping_
  std::set<socket_t> in_head_;
  bool stopping_{false};
};

// The body of a POST, read through `reader` with the limit kMaxLabelRequestBytes whatever its
// transfer encoding: cpp-httplib 0.11's payload limit covers only bodies with a Content-Length
// (it answers 413 without reading them); a chunked or compressed one it would read whole.
struct BoundedBody {
  std::string text;
  bool too_large{false};   // longer than the limit; reading stopped there
  bool unreadable{false};  // a broken chunk, an unknown encoding, a closed connection
};

BoundedBody ReadBoundedBody(const httplib::ContentReader& reader, const httplib::Response& res) {
  BoundedBody body;
  const bool read = reader([&](const char* data, std::size_t length) {
    if (body.text.size() + length > kMaxLabelRequestBytes) {
      body.too_large = true;
      return false;  // stop reading
    }
    body.text.append(data, length);
    return true;
  });
  if (res.status == 413) body.too_large = true;  // httplib's check of Content-Length
  body.unreadable = !read && !body.too_large;
  return body;
}

// The one sentence of an error cpp-httplib answers by itself (before any route).
std::string HttplibErrorMessage(const httplib::Request& req, int status) {
  const std::string request = QuoteForMessage(req.method) + " " + QuoteForMessage(req.path);
  switch (status) {
    case 400: return "the request line or a header is malformed";
    case 404:
      return "nothing is served at " + QuoteForMessage(req.path) +
             " (the page is at /, the API under /api/)";
    case 414:
      // CPPHTTPLIB_REQUEST_URI_MAX_LENGTH of cpp-httplib 0.11.
      return "the request line is longer than 8192 bytes";
    case 416: return "the Range header of " + request + " cannot be served";
    default: return request + " was refused (HTTP " + std::to_string(status) + ")";
  }
}

// web/page/index.html with the session's token in its foothold-token meta tag; nothing when the
// file cannot be read.
std::optional<std::string> PageWithToken(const std::string& web_dir, const std::string& token) {
  std::ifstream in(std::filesystem::path(web_dir) / "page/index.html", std::ios::binary);
  if (!in) return std::nullopt;
  std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t at = html.find(kTokenMeta);
  if (at != std::string::npos) html.insert(at + kTokenMeta.size(), token);
  return html;
}

}  // namespace

std::string DefaultWebDir() {
  // Found by its page; the folder is two levels above page/index.html.
  const std::string source_dir = FOOTHOLD_WEB_DIR;
  const std::string page = source_dir + "/page/index.html";
  const std::vector<ShippedDataPlace> places = ShippedDataPlaces("web/page/index.html", page);
  FOOTHOLD_CHECK(!places.empty(), "no place to look for the label page");
  const auto found = FindShippedData("web/page/index.html", page);
  const std::string& index = found ? found->path : places.front().path;
  return std::filesystem::path(index).parent_path().parent_path().string();
}

const std::array<std::string_view, 5>& RequiredWebFiles() {
  static const std::array<std::string_view, 5> files{
      "page/index.html", "page/label.js", "page/label.css",
      "node_modules/three/build/three.module.js",
      "node_modules/three/examples/jsm/controls/OrbitControls.js"};
  return files;
}

void RequireWebAssets(const std::string& web_dir) {
  for (const std::string_view file : RequiredWebFiles()) {
    const std::filesystem::path path = std::filesystem::path(web_dir) / file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      throw InputError("the label page's file '" + path.string() +
                       "' is missing: run scripts/setup.sh (it installs three.js with npm in "
                       "web/)");
    }
  }
}

struct LabelServer::Impl {
  explicit Impl(const LabelServerOptions& options) : server(options) {}
  GuardedServer server;
};

LabelServer::LabelServer(LabelServerOptions options) : options_(std::move(options)) {
  if (options_.port < 0 || options_.port > 65535) {
    throw InputError("--port: the port must be 0 (any free port) to 65535, got " +
                     std::to_string(options_.port));
  }
  impl_ = std::make_unique<Impl>(options_);
  guard_.token = MakeLabelToken();
  guard_.hosts = {options_.host, "localhost", "127.0.0.1", "::1"};
  SetConnectionOptions();
  MountPage();
  SetErrorHandlers();
  SetRequestGuard();
  SetApiRoutes();
  Listen();
}

// The socket options, the limit of a body and the MIME type of the page's modules.
void LabelServer::SetConnectionOptions() {
  GuardedServer& server = impl_->server;
  // httplib's default sets SO_REUSEPORT, which lets a second server bind a port already being
  // listened on; SO_REUSEADDR alone reuses a port in TIME_WAIT but refuses one in use.
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  // One request per connection (GuardedServer serves one and closes), so that the unread rest
  // of a refused body (too large, or a method not served) is never read as the next request.
  server.set_payload_max_length(kMaxLabelRequestBytes);
  server.set_file_extension_and_mimetype_mapping("js", "text/javascript");
  server.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
}

void LabelServer::MountPage() {
  GuardedServer& server = impl_->server;
  // The page and the two folders of the three package it imports; nothing else of web/ (the
  // package files, the tests) is served. A missing folder is simply not mounted (the CLI checks
  // RequireWebAssets first; the API works without the page).
  const std::filesystem::path web(options_.web_dir);
  server.set_mount_point("/", (web / "page").string());
  server.set_mount_point("/vendor/three/build", (web / "node_modules/three/build").string());
  server.set_mount_point("/vendor/three/jsm", (web / "node_modules/three/examples/jsm").string());
}

// Exceptions of a route, cpp-httplib's own refusals and the deadlines as JSON errors.
void LabelServer::SetErrorHandlers() {
  GuardedServer& server = impl_->server;
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
        try {
          std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          Send(res, LabelApiError(std::string("internal error: ") + e.what(), 500));
        } catch (...) {
          Send(res, LabelApiError("internal error", 500));
        }
      });
  // cpp-httplib's own refusals (a malformed head, a missing file) and the deadlines' as one
  // JSON sentence; the answers of the routes (with a body) pass unchanged.
  server.set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        if (t_connection != nullptr && t_connection->timed_out()) {
          Send(res, LabelApiError(t_connection->TimeoutMessage(req), 408));
        } else {
          Send(res, LabelApiError(HttplibErrorMessage(req, res.status), res.status));
        }
        return httplib::Server::HandlerResponse::Handled;
      }));
}

void LabelServer::SetRequestGuard() {
  GuardedServer& server = impl_->server;
  // Before any body is read: the checks of CheckLabelRequestHead, then the page with the token.
  server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    LabelRequestHead head;
    head.method = req.method;
    head.path = req.path;
    head.local_address = req.local_addr;
    head.headers.reserve(req.headers.size());
    for (const auto& [name, value] : req.headers) head.headers.emplace_back(name, value);
    if (const auto refusal = CheckLabelRequestHead(head, guard_)) {
      Send(res, *refusal);
      return httplib::Server::HandlerResponse::Handled;
    }
    if ((req.method == "GET" || req.method == "HEAD") &&
        (req.path == "/" || req.path == "/index.html")) {
      if (const auto page = PageWithToken(options_.web_dir, guard_.token)) {
        res.status = 200;
        res.set_header("Cache-Control", "no-store");  // the token is this session's
        res.set_content(*page, "text/html");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
}

void LabelServer::SetApiRoutes() {
  GuardedServer& server = impl_->server;
  // GET of the API (page files are served by the mount points first).
  server.Get(R"(/api/.*)", [this](const httplib::Request& req, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    Send(res, HandleLabelRequest(session(), options_.view, req.method, req.path, ""));
  });
  // Every POST, API or not, reads its body with the limit (an unmatched POST would be read
  // whole by httplib).
  server.Post(R"(.*)", [this](const httplib::Request& req, httplib::Response& res,
                              const httplib::ContentReader& reader) {
    const BoundedBody body = ReadBoundedBody(reader, res);
    if (body.too_large) {
      Send(res, BodyTooLargeResponse(req.method, req.path));
      return;
    }
    if (body.unreadable) {
      if (t_connection != nullptr && t_connection->timed_out()) {
        Send(res, LabelApiError(t_connection->TimeoutMessage(req), 408));
      } else {
        Send(res, LabelApiError("the body of POST " + QuoteForMessage(req.path) +
                                    " could not be read (a broken chunk, an unknown "
                                    "Content-Encoding, or the connection closed early)",
                                res.status >= 400 ? res.status : 400));
      }
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Send(res, HandleLabelRequest(session(), options_.view, req.method, req.path, body.text));
    }
    Notify();
  });
}

// Binds the port (any free one for port 0) and listens.
void LabelServer::Listen() {
  GuardedServer& server = impl_->server;
  bool bound = false;
  if (options_.port == 0) {
    port_ = server.bind_to_any_port(options_.host);
    bound = port_ > 0;
  } else {
    bound = server.bind_to_port(options_.host, options_.port);
    port_ = options_.port;
  }
  if (!bound) {
    throw InputError("--port: cannot listen on " + options_.host + ":" +
                     std::to_string(options_.port) +
                     " (the port is in use, or --host is not an address of this machine)");
  }
  guard_.port = port_;
  FOOTHOLD_CHECK(server.RaiseBacklog(),
                 "listen() with a backlog of " << kListenBacklog << " failed: errno " << errno);
}

LabelServer::~LabelServer() = default;

LabelSession& LabelServer::session() {
  FOOTHOLD_CHECK(session_ != nullptr, "a request arrived before Run()");
  return *session_;
}

std::string LabelServer::url() const {
  return "http://" + options_.host + ":" + std::to_string(port_) + "/";
}

void LabelServer::Notify() {
  { std::lock_guard<std::mutex> lock(mutex_); }
  changed_.notify_all();
}

void LabelServer::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_requested_ = true;
  }
  changed_.notify_all();
}

void LabelServer::Run(LabelSession& session, const std::function<bool()>& should_stop) {
  GuardedServer& server = impl_->server;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    FOOTHOLD_CHECK(session_ == nullptr, "LabelServer::Run called twice");
    session_ = &session;
  }
  std::atomic<bool> listener_done{false};
  std::thread listener([&] {
    server.listen_after_bind();
    listener_done = true;
  });
  {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!session.done() && !stop_requested_ && !(should_stop && should_stop())) {
      changed_.wait_for(lock, std::chrono::milliseconds(50));
    }
    session.Stop();  // no effect when the session ended by itself
  }
  // httplib's stop() acts only once the accept loop runs; wait for it to start.
  while (!server.is_running() && !listener_done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  server.StopServing();
  listener.join();
}

}  // namespace foothold
