#pragma once
/// @file
/// The local web server of `foothold label` (cpp-httplib): serves the page (web/page), three.js
/// from the npm-installed package (web/node_modules/three) and the JSON API of docs/LABEL.md
/// (GET /api/group, POST /api/order, /api/skip, /api/finish; HandleLabelRequest answers them)
/// over a LabelSession. Requests are serialised on the session; the server stops when the
/// session ends or Stop() is called. Every body is read with the limit kMaxLabelRequestBytes
/// whatever its transfer encoding (413 beyond it); methods other than GET, HEAD and POST get 405
/// before their body is read.

#include <array>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "foothold/label/group_view.h"
#include "foothold/label/label_api.h"
#include "foothold/label/label_session.h"

namespace foothold {

/// Folder of the page and its npm packages, found at configure time (the source tree's web/).
std::string DefaultWebDir();

/// Files the page needs below `web_dir`, relative to it: page/index.html, page/label.js,
/// page/label.css, node_modules/three/build/three.module.js,
/// node_modules/three/examples/jsm/controls/OrbitControls.js.
const std::array<std::string_view, 5>& RequiredWebFiles();

/// Throws InputError naming the first missing file of RequiredWebFiles() and saying to run
/// scripts/setup.sh (which installs three.js with npm).
void RequireWebAssets(const std::string& web_dir);

/// Where the server listens and what it serves.
struct LabelServerOptions {
  std::string host{"127.0.0.1"};         ///< Address to bind; loopback by default.
  int port{8000};                        ///< TCP port; 0 picks a free one.
  std::string web_dir{DefaultWebDir()};  ///< See DefaultWebDir().
  GroupViewOptions view;                 ///< Patch of GET /api/group.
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

  /// Serves `session` until it ends (target, finish), Stop() is called, or `should_stop`
  /// (polled every 50 ms, may be empty) returns true; then stops the server and returns. In
  /// the last two cases the session is Stop()ped. Call once; `session` must outlive the call.
  void Run(LabelSession& session, const std::function<bool()>& should_stop = {});
  /// Asks Run() to return (thread-safe, also before Run() started).
  void Stop();

 private:
  struct Impl;
  void Notify();
  LabelSession& session();

  LabelServerOptions options_;
  std::unique_ptr<Impl> impl_;
  int port_{0};
  std::mutex mutex_;  // guards session_ and stop_requested_
  std::condition_variable changed_;
  LabelSession* session_{nullptr};
  bool stop_requested_{false};
};

}  // namespace foothold
