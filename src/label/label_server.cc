#include "foothold/label/label_server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "foothold/core/error.h"
#include "foothold/core/json_parse.h"

#ifndef FOOTHOLD_WEB_DIR
#error "FOOTHOLD_WEB_DIR must name the web/ folder (set by src/label/CMakeLists.txt)"
#endif

#ifndef FOOTHOLD_INSTALLED_WEB_DIR
#define FOOTHOLD_INSTALLED_WEB_DIR ""
#endif

namespace foothold {
namespace {

// A connection that sends no request is closed after this [s], so that stopping the server
// (which waits for its connections) takes at most about this long even with a browser tab open.
constexpr time_t kKeepAliveTimeout_s = 1;

// Methods the server answers; any other is refused before its body is read (cpp-httplib
// 0.11 would read the body of PUT, PATCH, DELETE or PRI whole, whatever its size).
bool AnsweredMethod(const std::string& method) {
  return method == "GET" || method == "HEAD" || method == "POST";
}

void Send(httplib::Response& res, const LabelApiResponse& answer) {
  res.status = answer.status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(answer.body, "application/json");
}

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

}  // namespace

std::string DefaultWebDir() {
  // The source tree's web/ when it has the page (a build tree), else the installed copy.
  const std::string source_dir = FOOTHOLD_WEB_DIR;
  const std::string installed_dir = FOOTHOLD_INSTALLED_WEB_DIR;
  std::error_code ec;
  if (std::filesystem::is_regular_file(std::filesystem::path(source_dir) / "page/index.html", ec))
    return source_dir;
  if (!installed_dir.empty() && std::filesystem::is_regular_file(
                                    std::filesystem::path(installed_dir) / "page/index.html", ec))
    return installed_dir;
  return source_dir;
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
  httplib::Server server;
};

LabelServer::LabelServer(LabelServerOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (options_.port < 0 || options_.port > 65535) {
    throw InputError("--port: the port must be 0 (any free port) to 65535, got " +
                     std::to_string(options_.port));
  }
  httplib::Server& server = impl_->server;
  // httplib's default sets SO_REUSEPORT, which lets a second server bind a port already being
  // listened on; SO_REUSEADDR alone reuses a port in TIME_WAIT but refuses one in use.
  server.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  server.set_keep_alive_timeout(kKeepAliveTimeout_s);
  // One request per connection: the server closes it after the answer, so that the unread rest
  // of a refused body (too large, or a method not served) is never read as the next request.
  server.set_keep_alive_max_count(1);
  server.set_payload_max_length(kMaxLabelRequestBytes);
  server.set_file_extension_and_mimetype_mapping("js", "text/javascript");
  server.set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
  // The page and the two folders of the three package it imports; nothing else of web/ (the
  // package files, the tests) is served. A missing folder is simply not mounted (the CLI checks
  // RequireWebAssets first; the API works without the page).
  const std::filesystem::path web(options_.web_dir);
  server.set_mount_point("/", (web / "page").string());
  server.set_mount_point("/vendor/three/build", (web / "node_modules/three/build").string());
  server.set_mount_point("/vendor/three/jsm", (web / "node_modules/three/examples/jsm").string());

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
  // Before any body is read: refuse the methods the API does not take.
  server.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (AnsweredMethod(req.method)) return httplib::Server::HandlerResponse::Unhandled;
    Send(res,
         LabelApiError(
             "method " + QuoteForMessage(req.method) + " is not served (GET and POST only)", 405));
    return httplib::Server::HandlerResponse::Handled;
  });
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
    if (body.too_large || body.unreadable) {
      Send(res, body.too_large ? BodyTooLargeResponse(req.method, req.path)
                               : LabelApiError("the body of POST " + QuoteForMessage(req.path) +
                                                   " could not be read",
                                               res.status >= 400 ? res.status : 400));
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Send(res, HandleLabelRequest(session(), options_.view, req.method, req.path, body.text));
    }
    Notify();
  });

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
  httplib::Server& server = impl_->server;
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
  server.stop();
  listener.join();
}

}  // namespace foothold
