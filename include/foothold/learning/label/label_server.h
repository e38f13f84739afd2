#pragma once
/// @file
/// The local web server of `foothold label` (cpp-httplib): serves the page (web/page), three.js
/// from the npm-installed package (web/node_modules/three) and the JSON API of docs/LABEL.md
/// (GET /api/group, POST /api/order, /api/skip, /api/finish; HandleLabelRequest answers them)
/// over a LabelSession. Requests are serialised on the session; the server stops when the
/// session ends or Stop() is called. Every body is read with the limit kMaxLabelRequestBytes
/// whatever its transfer encoding (413 beyond it).
///
/// Before a body is read or a request routed, its head passes CheckLabelRequestHead
/// (label_guard.h): the method, the Content-Length framing, a Host naming this server, no
/// foreign Origin, the session's token (served inside the page's index.html) on API requests
/// and JSON POSTs. Each connection has deadlines for its head, its body and its answer, and
/// LabelServerOptions::worker_threads workers serve the connections, so slow clients cannot
/// hold the server (docs/LABEL.md, "Security").

#include <array>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "foothold/learning/label/group_view.h"
#include "foothold/learning/label/label_api.h"
#include "foothold/learning/label/label_guard.h"
#include "foothold/learning/label/label_session.h"

namespace foothold {

/// Folder of the page and its npm packages: the first "web" folder of ShippedDataPlaces that has
/// page/index.html (shipped_data.h: the source tree's web/ for a program of the build tree, else
/// <prefix>/share/foothold/web found at run time); else the first place searched, so that
/// RequireWebAssets names a path.
std::string DefaultWebDir();

/// Files the page needs below `web_dir`, relative to it: page/index.html, page/label.js,
/// page/label.css, node_modules/three/build/three.module.js,
/// node_modules/three/examples/jsm/controls/OrbitControls.js.
const std::array<std::string_view, 5>& RequiredWebFiles();

/// Throws InputError naming the first missing file of RequiredWebFiles() and saying to run
/// scripts/setup.sh (which installs three.js with npm).
void RequireWebAssets(const std::string& web_dir);

/// Where the server listens, what it serves, and the bounds of one connection (docs/LABEL.md,
/// "Security").
struct LabelServerOptions {
  std::string host{"127.0.0.1"};         ///< Address to bind; loopback by default.
  int port{8000};                        ///< TCP port; 0 picks a free one.
  std::string web_dir{DefaultWebDir()};  ///< See DefaultWebDir().
  GroupViewOptions view;                 ///< Patch of GET /api/group.
  /// Threads serving connections, one connection each: up to worker_threads - 1 stalled
  /// connections leave a worker for the page. cpp-httplib 0.11's own default is
  /// max(8, cores - 1), which 8 slow connections filled.
  int worker_threads{64};
  /// The request line and headers must arrive within this of the first byte [ms]: a browser
  /// sends them in one write; the deadline bounds how long a trickling client holds a worker.
  std::chrono::milliseconds head_deadline{10000};
  /// The body must arrive within this of the end of the headers [ms] (a body is at most
  /// kMaxLabelRequestBytes).
  std::chrono::milliseconds body_deadline{10000};
  /// The answer must be taken within this of its first byte [ms]; the largest file the page
  /// loads, three.core.js of three 0.187, is 1.5 MB.
  std::chrono::milliseconds write_deadline{30000};
};

/// The HTTP server. Construction binds the socket, so "port in use" is reported before a
/// label file is read or written; Run() then serves a session.
class LabelServer {
 public:
  /// Binds options.host:options.port.
  /// @throws InputError naming --host/--port when the address cannot be bound, or a bad port.
  explicit LabelServer(LabelServerOptions options);
  ~LabelServer();

  LabelServer(const LabelServer&) = delete;
  LabelServer& operator=(const LabelServer&) = delete;

  /// The bound port (the chosen one when options.port was 0).
  int port() const { return port_; }
  /// "http://HOST:PORT/".
  std::string url() const;
  /// The session's token (MakeLabelToken): API requests carry it in kLabelTokenHeader. The page
  /// gets it inside index.html (`<meta name="foothold-token">`), which only a page of this
  /// server's origin can read.
  const std::string& token() const { return guard_.token; }

  /// Serves `session` until it ends (target, finish), Stop() is called, or `should_stop`
  /// (polled every 50 ms, may be empty) returns true; then stops the server and returns. In
  /// the last two cases the session is Stop()ped. Call once; `session` must outlive the call.
  void Run(LabelSession& session, const std::function<bool()>& should_stop = {});
  /// Asks Run() to return (thread-safe, also before Run() started).
  void Stop();

 private:
  struct Impl;
  // The steps of the constructor (label_server.cc).
  void SetConnectionOptions();
  void MountPage();
  void SetErrorHandlers();
  void SetRequestGuard();
  void SetApiRoutes();
  void Listen();
  void Notify();
  LabelSession& session();

  LabelServerOptions options_;
  LabelGuardOptions guard_;
  std::unique_ptr<Impl> impl_;
  int port_{0};
  std::mutex mutex_;  // guards session_ and stop_requested_
  std::condition_variable changed_;
  LabelSession* session_{nullptr};
  bool stop_requested_{false};
};

}  // namespace foothold
