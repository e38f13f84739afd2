#include "foothold/label/label_server.h"

#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "foothold/core/error.h"

#ifndef FOOTHOLD_WEB_DIR
#error "FOOTHOLD_WEB_DIR must name the web/ folder (set by src/label/CMakeLists.txt)"
#endif

#ifndef FOOTHOLD_INSTALLED_WEB_DIR
#define FOOTHOLD_INSTALLED_WEB_DIR ""
#endif

namespace foothold {
namespace {

// Idle keep-alive connections are closed after this [s], so that stopping the server (which
// waits for its connections) takes at most about this long even with a browser tab open.
constexpr time_t kKeepAliveTimeout_s = 1;
// Largest request body accepted [bytes]: an order is a few dozen bytes.
constexpr std::size_t kMaxRequestBytes = 64 * 1024;

void SendJson(httplib::Response& res, const nlohmann::ordered_json& j, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(j.dump(), "application/json");
}

void SendError(httplib::Response& res, const std::string& message, int status = 400) {
  nlohmann::ordered_json j;
  j["error"] = message;
  SendJson(res, j, status);
}

// The request body as a JSON object; InputError otherwise.
nlohmann::json ParseBody(const httplib::Request& req, std::string_view route) {
  if (req.body.empty()) return nlohmann::json::object();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(req.body);
  } catch (const nlohmann::json::parse_error&) {
    throw InputError("the body of " + std::string(route) + " is not valid JSON");
  }
  if (!j.is_object()) {
    throw InputError("the body of " + std::string(route) + " must be a JSON object");
  }
  return j;
}

int GroupIdOf(const nlohmann::json& body, std::string_view route) {
  const auto it = body.find("group_id");
  if (it == body.end() || !it->is_number_integer()) {
    throw InputError(std::string(route) + " needs an integer \"group_id\" (the group on offer)");
  }
  return it->get<int>();
}

std::vector<int> OrderOf(const nlohmann::json& body) {
  const auto it = body.find("order");
  if (it == body.end() || !it->is_array()) {
    throw InputError(
        "POST /api/order needs \"order\": an array of the candidate indices 0..3 "
        "from best to worst");
  }
  std::vector<int> order;
  for (const auto& v : *it) {
    if (!v.is_number_integer()) {
      throw InputError("\"order\" must hold integers (candidate indices 0..3), got " + v.dump());
    }
    order.push_back(v.get<int>());
  }
  return order;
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

nlohmann::ordered_json SessionStateToJson(LabelSession& session, const GroupViewOptions& view) {
  const LabelSessionSummary& s = session.summary();
  const LabelSessionOptions& o = session.options();
  nlohmann::ordered_json status;
  status["saved"] = s.saved;
  status["target"] = o.target_groups ? nlohmann::ordered_json(*o.target_groups) : nullptr;
  status["existing"] = s.existing;
  status["existing_matched"] = s.existing_matched;
  status["skipped"] = s.skipped;
  status["done"] = session.done();
  status["stop_reason"] = LabelStopReasonName(s.stop_reason);
  status["source"] = session.source();
  status["map"] = o.map_path;
  status["labels"] = o.labels_path;
  status["seed"] = o.groups.seed;
  status["leg"] = o.leg ? std::string(LegName(*o.leg)) : std::string("all");
  status["pool"] = CandidatePoolName(o.groups.pool);
  status["cells_invalid_skipped"] = s.sampling.cells_invalid;
  nlohmann::ordered_json j;
  j["status"] = std::move(status);
  if (session.done()) {
    j["group"] = nullptr;
  } else {
    j["group"] = GroupViewToJson(session.model(), session.map(), session.current(),
                                 session.current_id(), o.groups.selection, view);
  }
  return j;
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
  server.set_payload_max_length(kMaxRequestBytes);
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
        } catch (const InputError& e) {
          SendError(res, e.what(), 400);
        } catch (const std::exception& e) {
          SendError(res, std::string("internal error: ") + e.what(), 500);
        } catch (...) {
          SendError(res, "internal error", 500);
        }
      });

  server.Get("/api/group", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    SendJson(res, SessionStateToJson(session(), options_.view));
  });
  server.Post("/api/order", [this](const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = ParseBody(req, "POST /api/order");
    const int group_id = GroupIdOf(body, "POST /api/order");
    const std::vector<int> order = OrderOf(body);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const LabelGroup label = session().Submit(group_id, order);
      nlohmann::ordered_json j = SessionStateToJson(session(), options_.view);
      j["saved_label"] = LabelGroupToJson(label);
      SendJson(res, j);
    }
    Notify();
  });
  server.Post("/api/skip", [this](const httplib::Request& req, httplib::Response& res) {
    const nlohmann::json body = ParseBody(req, "POST /api/skip");
    const int group_id = GroupIdOf(body, "POST /api/skip");
    {
      std::lock_guard<std::mutex> lock(mutex_);
      session().Skip(group_id);
      SendJson(res, SessionStateToJson(session(), options_.view));
    }
    Notify();
  });
  server.Post("/api/finish", [this](const httplib::Request&, httplib::Response& res) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      session().Finish();
      SendJson(res, SessionStateToJson(session(), options_.view));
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
