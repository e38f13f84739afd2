// LabelServer over HTTP (httplib::Client on an ephemeral loopback port): the JSON API of
// docs/LABEL.md, the label line it writes, its 400 answers, and the served page files.
#include "foothold/learning/label/label_server.h"

#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "foothold/base/error.h"
#include "foothold/planning/feature_vector.h"
#include "foothold_testing/label_test_map.h"

namespace foothold {
namespace {

using label_test::Slurp;
using label_test::TempPath;
using label_test::TestMap;
using label_test::TokenInPage;

constexpr std::uint64_t kSeed = 11;

LabelSessionOptions Options(const std::string& labels) {
  LabelSessionOptions o;
  o.groups.seed = kSeed;
  o.map_path = "test.map";
  o.labels_path = labels;
  o.expert_name = "Ada.L";
  return o;
}

// A session and its server running in a thread, on a free loopback port.
class ServerFixture : public ::testing::Test {
 protected:
  void Start(const LabelSessionOptions& options, LabelServerOptions server_options = {}) {
    session_ = std::make_unique<LabelSession>(RobotModel::Paper(), TestMap(), options);
    server_options.port = 0;
    server_ = std::make_unique<LabelServer>(server_options);
    ASSERT_GT(server_->port(), 0);
    thread_ = std::thread([this] { server_->Run(*session_); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_read_timeout(30, 0);
    client_->set_default_headers({{"X-Foothold-Token", server_->token()}});
  }
  // "Host: 127.0.0.1:PORT" and the token: the head lines a request needs besides its own.
  std::string Allowed() const {
    return "Host: 127.0.0.1:" + std::to_string(server_->port()) +
           "\r\nX-Foothold-Token: " + server_->token() + "\r\n";
  }
  void TearDown() override {
    if (server_) server_->Stop();
    if (thread_.joinable()) thread_.join();
  }
  nlohmann::json Get(const std::string& path, int expected_status = 200) {
    const auto res = client_->Get(path.c_str());
    EXPECT_TRUE(res) << path;
    if (!res) return {};
    EXPECT_EQ(res->status, expected_status) << path << ": " << res->body;
    return nlohmann::json::parse(res->body);
  }
  nlohmann::json Post(const std::string& path, const std::string& body, int expected_status) {
    const auto res = client_->Post(path.c_str(), body, "application/json");
    EXPECT_TRUE(res) << path;
    if (!res) return {};
    EXPECT_EQ(res->status, expected_status) << path << " " << body << ": " << res->body;
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json");
    return nlohmann::json::parse(res->body);
  }

  std::unique_ptr<LabelSession> session_;
  std::unique_ptr<LabelServer> server_;
  std::unique_ptr<httplib::Client> client_;
  std::thread thread_;
};

TEST_F(ServerFixture, GroupOrderAndFinishOverHttp) {
  const std::string out = TempPath("server.jsonl");
  std::remove(out.c_str());
  Start(Options(out));

  TrainingGroupOptions sampler;
  sampler.seed = kSeed;
  sampler.groups_per_leg = 2;
  const auto expected = GenerateTrainingGroups(RobotModel::Paper(), TestMap(), sampler).groups;

  // GET /api/group: the sampler's group 0.
  const nlohmann::json state = Get("/api/group");
  EXPECT_EQ(state["status"]["saved"], 0);
  EXPECT_TRUE(state["status"]["target"].is_null());
  EXPECT_EQ(state["status"]["source"], "human:Ada.L");
  EXPECT_FALSE(state["status"]["done"].get<bool>());
  const nlohmann::json& g = state["group"];
  const TrainingGroup& g0 = expected[0];
  EXPECT_EQ(g["group_id"], 0);
  EXPECT_EQ(g["leg"], std::string(LegName(g0.leg)));
  EXPECT_NEAR(g["center"][0].get<double>(), g0.pose.p_W_center.x(), 1e-12);
  EXPECT_NEAR(g["center"][1].get<double>(), g0.pose.p_W_center.y(), 1e-12);
  EXPECT_NEAR(g["heading_deg"].get<double>(), RadToDeg(g0.pose.heading_rad), 1e-12);
  EXPECT_NEAR(g["default"][0].get<double>(), g0.p_W_default.x(), 1e-12);
  EXPECT_NEAR(g["default"][1].get<double>(), g0.p_W_default.y(), 1e-12);
  EXPECT_NEAR(g["body_z"].get<double>(), g0.body_z_W, 1e-12);
  ASSERT_EQ(g["candidates"].size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& c = g["candidates"][k];
    EXPECT_NEAR(c["position"][0].get<double>(), g0.p_W_candidates[k].x(), 1e-12);
    EXPECT_NEAR(c["position"][1].get<double>(), g0.p_W_candidates[k].y(), 1e-12);
    EXPECT_NEAR(c["position"][2].get<double>(), *TestMap().elevation(g0.cells[k]), 1e-12);
    EXPECT_EQ(c["cell"][0].get<int>(), g0.cells[k].i);
    EXPECT_EQ(c["cell"][1].get<int>(), g0.cells[k].j);
    EXPECT_TRUE(c["segments"].is_object());
  }
  EXPECT_GT(g["patch"]["heights"].size(), 1000u);

  // A bad order: 400 with one sentence, and nothing written.
  const std::string empty = Slurp(out);
  EXPECT_EQ(empty, "");
  const auto bad = Post("/api/order", R"({"group_id":0,"order":[0,1,1,3]})", 400);
  EXPECT_NE(bad["error"].get<std::string>().find("once each"), std::string::npos) << bad;
  Post("/api/order", R"({"group_id":5,"order":[0,1,2,3]})", 400);
  Post("/api/order", R"({"group_id":0})", 400);
  Post("/api/order", R"({"group_id":"0","order":[0,1,2,3]})", 400);
  Post("/api/order", R"({"group_id":0,"order":[0,1,2,"3"]})", 400);
  const auto not_json = Post("/api/order", "{group_id:0", 400);
  EXPECT_NE(not_json["error"].get<std::string>().find("not valid JSON"), std::string::npos);
  EXPECT_EQ(Slurp(out), empty);

  // A good order: the file gains exactly one line in the docs/LEARNING.md format.
  const auto saved = Post("/api/order", R"({"group_id":0,"order":[1,3,0,2]})", 200);
  EXPECT_EQ(saved["status"]["saved"], 1);
  EXPECT_EQ(saved["group"]["group_id"], 1);
  const std::string text = Slurp(out);
  ASSERT_EQ(std::count(text.begin(), text.end(), '\n'), 1);
  const auto line = nlohmann::json::parse(text);
  EXPECT_EQ(line["leg"], std::string(LegName(g0.leg)));
  EXPECT_EQ(line["order"], nlohmann::json::array({1, 3, 0, 2}));
  EXPECT_EQ(line["source"], "human:Ada.L");
  EXPECT_EQ(line["map"], "test.map");
  EXPECT_EQ(line["seed"], kSeed);
  EXPECT_EQ(saved["saved_label"], line);
  const Eigen::Vector2d p_d(line["default"][0].get<double>(), line["default"][1].get<double>());
  const double heading_rad = DegToRad(line["heading_deg"].get<double>());
  for (std::size_t k = 0; k < 4; ++k) {
    const Eigen::Vector2d p(line["candidates"][k][0].get<double>(),
                            line["candidates"][k][1].get<double>());
    const auto xi =
        ComputeFeatureVector(TestMap(), *TestMap().geometry().CellAt(p), p_d, heading_rad);
    ASSERT_TRUE(xi.has_value());
    ASSERT_EQ(line["feature_set"], "extended");
    ASSERT_EQ(line["features"][k].size(), 16u);  // the 11 of Eq. 20 first
    for (int f = 0; f < kFeatureCount; ++f) {
      EXPECT_NEAR(line["features"][k][static_cast<std::size_t>(f)].get<double>(), (*xi)[f], 1e-12);
    }
  }
  // The file reads back with the library's reader (what train/evaluate use).
  ASSERT_EQ(ReadLabelGroups(out).size(), 1u);

  // Skip, then finish: the server stops by itself.
  const auto skipped = Post("/api/skip", R"({"group_id":1})", 200);
  EXPECT_EQ(skipped["group"]["group_id"], 2);
  EXPECT_EQ(skipped["status"]["skipped"], 1);
  const auto finished = Post("/api/finish", "", 200);
  EXPECT_TRUE(finished["status"]["done"].get<bool>());
  EXPECT_EQ(finished["status"]["stop_reason"], "finish");
  EXPECT_TRUE(finished["group"].is_null());
  thread_.join();  // Run() returns without Stop()
  EXPECT_EQ(session_->summary().stop_reason, LabelStopReason::kFinish);
  EXPECT_EQ(ReadLabelGroups(out).size(), 1u);
}

TEST_F(ServerFixture, TargetStopsTheServer) {
  const std::string out = TempPath("server_target.jsonl");
  std::remove(out.c_str());
  LabelSessionOptions o = Options(out);
  o.target_groups = 1;
  o.leg = Leg::kRB;
  Start(o);
  const auto state = Get("/api/group");
  EXPECT_EQ(state["status"]["target"], 1);
  EXPECT_EQ(state["group"]["leg"], "RB");
  EXPECT_EQ(state["group"]["group_id"], 3);
  const auto done = Post("/api/order", R"({"group_id":3,"order":[3,2,1,0]})", 200);
  EXPECT_TRUE(done["status"]["done"].get<bool>());
  EXPECT_EQ(done["status"]["stop_reason"], "target");
  thread_.join();
  const auto labels = ReadLabelGroups(out);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0].leg, Leg::kRB);
}

TEST_F(ServerFixture, ResumesFromAnExistingFile) {
  const std::string out = TempPath("server_resume.jsonl");
  std::remove(out.c_str());
  {
    LabelSession first(RobotModel::Paper(), TestMap(), Options(out));
    first.Submit(0, {0, 1, 2, 3});
    first.Submit(1, {0, 1, 2, 3});
  }
  const std::string before = Slurp(out);
  Start(Options(out));
  const auto state = Get("/api/group");
  EXPECT_EQ(state["status"]["existing"], 2);
  EXPECT_EQ(state["status"]["existing_matched"], 2);
  EXPECT_EQ(state["group"]["group_id"], 2);
  Post("/api/order", R"({"group_id":2,"order":[0,2,1,3]})", 200);
  const std::string after = Slurp(out);
  EXPECT_EQ(after.substr(0, before.size()), before);
  EXPECT_EQ(ReadLabelGroups(out).size(), 3u);
}

TEST_F(ServerFixture, ServesThePageAndThreeFromTheNpmPackage) {
  const std::string out = TempPath("server_page.jsonl");
  std::remove(out.c_str());
  try {
    RequireWebAssets(DefaultWebDir());
  } catch (const InputError& e) {
    GTEST_SKIP() << e.what();
  }
  Start(Options(out));
  const auto page = client_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("/vendor/three/build/three.module.js"), std::string::npos);
  // The page carries this session's token, and no cache keeps it.
  EXPECT_EQ(TokenInPage(page->body), server_->token());
  EXPECT_EQ(page->get_header_value("Cache-Control"), "no-store");
  const auto index = client_->Get("/index.html");
  ASSERT_TRUE(index);
  EXPECT_EQ(TokenInPage(index->body), server_->token());
  for (const char* path : {"/label.js", "/vendor/three/build/three.module.js",
                           "/vendor/three/jsm/controls/OrbitControls.js"}) {
    const auto res = client_->Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 200) << path;
    EXPECT_EQ(res->get_header_value("Content-Type").rfind("text/javascript", 0), 0u) << path;
  }
  // Only the page and three's folders are served, not the package files.
  const auto package = client_->Get("/package.json");
  ASSERT_TRUE(package);
  EXPECT_EQ(package->status, 404);
  const auto traversal = client_->Get("/vendor/three/build/../package.json");
  ASSERT_TRUE(traversal);
  EXPECT_NE(traversal->status, 200);
}

// Sends `head` then up to `body_bytes` of chunked body (64 KiB chunks) on a raw connection to
// the server, stopping when the server closes; returns all it answered.
std::string RawChunkedPost(int port, const std::string& head, std::size_t body_bytes) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  EXPECT_GE(fd, 0);
  timeval timeout{5, 0};  // a server that stops reading without closing cannot hang the test
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)), 0);
  const auto send_all = [&](const std::string& data) {
    for (std::size_t sent = 0; sent < data.size();) {
      const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  };
  const std::string chunk = "10000\r\n" + std::string(0x10000, '[') + "\r\n";
  bool open = send_all(head);
  for (std::size_t sent = 0; open && sent < body_bytes; sent += 0x10000) open = send_all(chunk);
  if (open) send_all("0\r\n\r\n");
  std::string answer;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof(buffer), 0)) > 0;) answer.append(buffer, n);
  ::close(fd);
  return answer;
}

long PeakRssKiB() {
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

TEST_F(ServerFixture, BodiesOverTheLimitAreRefusedWhateverTheirEncoding) {
  const std::string out = TempPath("server_limits.jsonl");
  std::remove(out.c_str());
  Start(Options(out));
  const long rss_before = PeakRssKiB();
  // 64 MiB chunked: the server stops reading at 64 KiB, answers 413 and closes the connection.
  const std::string chunked =
      RawChunkedPost(server_->port(),
                     "POST /api/order HTTP/1.1\r\n" + Allowed() +
                         "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n",
                     64u << 20);
  EXPECT_EQ(chunked.rfind("HTTP/1.1 413", 0), 0u) << chunked.substr(0, 300);
  EXPECT_NE(chunked.find(R"({"error":"the body of POST /api/order is larger than the limit of )"
                         R"(65536 bytes"})"),
            std::string::npos)
      << chunked.substr(0, 300);
  EXPECT_LT(PeakRssKiB() - rss_before, 16 * 1024) << "the server held the body";
  // The same to a path that is not the API's, and to a method the server does not take.
  const std::string other = RawChunkedPost(server_->port(),
                                           "POST /elsewhere HTTP/1.1\r\n" + Allowed() +
                                               "Content-Type: application/json\r\n"
                                               "Transfer-Encoding: chunked\r\n\r\n",
                                           1u << 20);
  EXPECT_EQ(other.rfind("HTTP/1.1 413", 0), 0u) << other.substr(0, 300);
  const std::string put = RawChunkedPost(
      server_->port(), "PUT /api/order HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n", 1u << 20);
  EXPECT_EQ(put.rfind("HTTP/1.1 405", 0), 0u) << put.substr(0, 300);
  EXPECT_NE(put.find(R"js({"error":"method PUT is not served (GET and POST only)"})js"),
            std::string::npos)
      << put.substr(0, 300);
  EXPECT_LT(PeakRssKiB() - rss_before, 16 * 1024) << "the server held a body";

  // With a Content-Length over the limit, and a small chunked body within it.
  const auto large =
      client_->Post("/api/order", std::string(kMaxLabelRequestBytes + 1, ' '), "application/json");
  ASSERT_TRUE(large);
  EXPECT_EQ(large->status, 413);
  EXPECT_NE(large->body.find("larger than the limit of 65536 bytes"), std::string::npos);
  const std::string small = RawChunkedPost(server_->port(),
                                           "POST /api/skip HTTP/1.1\r\n" + Allowed() +
                                               "Content-Type: application/json\r\n"
                                               "Transfer-Encoding: chunked\r\n\r\n",
                                           0);
  EXPECT_EQ(small.rfind("HTTP/1.1 400", 0), 0u) << small;  // an empty body: no group_id
  EXPECT_NE(small.find("needs \\\"group_id\\\""), std::string::npos) << small;

  // The session is untouched and still serves.
  const auto state = Get("/api/group");
  EXPECT_EQ(state["status"]["saved"], 0);
  EXPECT_EQ(state["group"]["group_id"], 0);
  EXPECT_EQ(Slurp(out), "");
}

TEST_F(ServerFixture, IntegersOutOfRangeAreRefusedOverHttp) {
  const std::string out = TempPath("server_integers.jsonl");
  std::remove(out.c_str());
  Start(Options(out));
  const auto id = Post("/api/order", R"({"group_id":4294967296,"order":[0,1,2,3]})", 400);
  EXPECT_EQ(id["error"],
            "POST /api/order: \"group_id\" must be an integer from 0 to 2147483647, "
            "got 4294967296");
  const auto entry = Post("/api/order", R"({"group_id":0,"order":[0,1,2,4294967299]})", 400);
  EXPECT_EQ(entry["error"],
            "POST /api/order: \"order\" entries must be candidate indices from 0 "
            "to 3, got 4294967299");
  const auto deep = Post("/api/skip", std::string(50000, '['), 400);
  EXPECT_NE(deep["error"].get<std::string>().find("deeper than 64 levels"), std::string::npos);
  EXPECT_EQ(Slurp(out), "");
}

// A loopback connection to `port` (blocking unless `nonblocking`), with 10 s send and receive
// timeouts so that a server that stops answering cannot hang the test.
int ConnectLoopback(int port, bool nonblocking = false) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | (nonblocking ? SOCK_NONBLOCK : 0), 0);
  EXPECT_GE(fd, 0);
  timeval timeout{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof(timeout));
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const int r = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  EXPECT_TRUE(r == 0 || (nonblocking && errno == EINPROGRESS)) << std::strerror(errno);
  return fd;
}

// Sends `request` whole on a new connection; all the server answers until it closes.
std::string RawExchange(int port, const std::string& request) {
  const int fd = ConnectLoopback(port);
  for (std::size_t sent = 0; sent < request.size();) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  std::string answer;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof(buffer), 0)) > 0;) answer.append(buffer, n);
  ::close(fd);
  return answer;
}

// The status of a raw answer ("HTTP/1.1 403 Forbidden..." gives 403), 0 if there is none.
int StatusOf(const std::string& answer) {
  if (answer.rfind("HTTP/1.1 ", 0) != 0 || answer.size() < 12) return 0;
  return std::atoi(answer.substr(9, 3).c_str());
}

// The JSON body of a raw answer (null when there is none).
nlohmann::json BodyOf(const std::string& answer) {
  const std::size_t end = answer.find("\r\n\r\n");
  if (end == std::string::npos) return nullptr;
  return nlohmann::json::parse(answer.substr(end + 4), nullptr, /*allow_exceptions=*/false);
}

// `count` connections that each send `prefix` and then one byte of `filler` every `interval`
// until the server answers or closes, or Close() is called: slow clients.
class Tricklers {
 public:
  Tricklers(int port, int count, const std::string& prefix, char filler,
            std::chrono::milliseconds interval)
      : answers_(static_cast<std::size_t>(count)) {
    for (int k = 0; k < count; ++k) {
      const int fd = ConnectLoopback(port);
      EXPECT_EQ(::send(fd, prefix.data(), prefix.size(), MSG_NOSIGNAL),
                static_cast<ssize_t>(prefix.size()));
      fds_.push_back(fd);
    }
    thread_ = std::thread([this, filler, interval] {
      while (!stop_) {
        bool any_open = false;
        for (std::size_t k = 0; k < fds_.size(); ++k) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (fds_[k] < 0) continue;
          pollfd p{fds_[k], POLLIN, 0};
          bool open = true;
          if (::poll(&p, 1, 0) > 0) {
            char buffer[4096];
            const ssize_t n = ::recv(fds_[k], buffer, sizeof(buffer), 0);
            if (n > 0) answers_[k].append(buffer, static_cast<std::size_t>(n));
            open = n > 0;
          } else {
            open = ::send(fds_[k], &filler, 1, MSG_NOSIGNAL) == 1;
          }
          if (!open) {
            ::close(fds_[k]);
            fds_[k] = -1;
          }
          any_open = any_open || open;
        }
        if (!any_open) break;
        std::this_thread::sleep_for(interval);
      }
    });
  }
  ~Tricklers() { Close(); }
  // Stops sending and closes the connections still open.
  void Close() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    for (int& fd : fds_) {
      if (fd >= 0) ::close(fd);
      fd = -1;
    }
  }
  // What the server answered on each connection, once all are closed by the server or after
  // `limit` (a guard against a hang, not a measurement).
  std::vector<std::string> WaitForAnswers(std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (thread_.joinable() && std::chrono::steady_clock::now() < end) {
      bool open = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const int fd : fds_) open = open || fd >= 0;
      }
      if (!open) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    Close();
    return answers_;
  }

 private:
  std::vector<int> fds_;
  std::vector<std::string> answers_;
  std::mutex mutex_;  // guards answers_ and fds_ against WaitForAnswers
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST_F(ServerFixture, CrossSiteRequestsAreRefused) {
  const std::string out = TempPath("server_cross_site.jsonl");
  std::remove(out.c_str());
  Start(Options(out));
  const int port = server_->port();
  const std::string p = std::to_string(port);
  const std::string skip = R"({"group_id":0})";
  const std::string length = "Content-Length: " + std::to_string(skip.size()) + "\r\n\r\n";
  const std::string token = "X-Foothold-Token: " + server_->token() + "\r\n";
  const std::string json = "Content-Type: application/json\r\n";

  // The probe: any web page the expert visits can post a form-like ("simple") request.
  const std::string probe =
      RawExchange(port,
                  "POST /api/skip HTTP/1.1\r\nHost: evil.com\r\nOrigin: http://evil.com\r\n"
                  "Content-Type: text/plain\r\n" +
                      length + skip);
  EXPECT_EQ(StatusOf(probe), 403) << probe;
  EXPECT_EQ(BodyOf(probe)["error"],
            "Host \"evil.com\" is not this server (127.0.0.1:" + p + " or localhost:" + p + ")");

  // Each check alone, the others passing.
  struct Case {
    std::string head;  // the head's lines after the request line
    int status;
    std::string error;
  };
  const std::string host = "Host: 127.0.0.1:" + p + "\r\n";
  const std::vector<Case> cases{
      // DNS rebinding: another name for this machine, the right port.
      {"Host: attacker.example:" + p + "\r\n" + token + json, 403,
       "Host \"attacker.example:" + p + "\" is not this server (127.0.0.1:" + p +
           " or localhost:" + p + ")"},
      {"Host: 127.0.0.1:1\r\n" + token + json, 403,
       "Host \"127.0.0.1:1\" is not this server (127.0.0.1:" + p + " or localhost:" + p + ")"},
      {host + "Origin: http://evil.com\r\n" + token + json, 403,
       "Origin \"http://evil.com\" is not the page's own origin http://127.0.0.1:" + p +
           ": the label server answers its own page only"},
      {host + "Origin: null\r\n" + token + json, 403,
       "Origin \"null\" is not the page's own origin http://127.0.0.1:" + p +
           ": the label server answers its own page only"},
      {host + json, 403,
       "POST /api/skip needs the header X-Foothold-Token: the session's token, which the page "
       "served at / carries"},
      {host + "X-Foothold-Token: 0123456789abcdef0123456789abcdef\r\n" + json, 403,
       "X-Foothold-Token \"0123456789abcdef0123456789abcdef\" is not this session's token "
       "(reload the page served at /)"},
      {host + token + "Content-Type: text/plain\r\n", 415,
       "POST /api/skip needs Content-Type: application/json, got \"text/plain\""},
      {host + token, 415, "POST /api/skip needs Content-Type: application/json, got none"},
      {token + json, 400, "the request has no Host header"},
  };
  for (const Case& c : cases) {
    const std::string answer =
        RawExchange(port, "POST /api/skip HTTP/1.1\r\n" + c.head + length + skip);
    EXPECT_EQ(StatusOf(answer), c.status) << c.head << answer;
    EXPECT_EQ(BodyOf(answer)["error"], c.error) << c.head;
  }
  // Reading the state needs the token as well.
  const std::string read = RawExchange(port, "GET /api/group HTTP/1.1\r\n" + host + "\r\n");
  EXPECT_EQ(StatusOf(read), 403) << read;
  EXPECT_EQ(BodyOf(read)["error"],
            "GET /api/group needs the header X-Foothold-Token: the session's token, which the page "
            "served at / carries");

  // None of them acted.
  const auto before = Get("/api/group");
  EXPECT_EQ(before["status"]["skipped"], 0);
  EXPECT_EQ(before["group"]["group_id"], 0);

  // The page's own requests: localhost or 127.0.0.1 with the port, its origin, JSON with a
  // charset.
  const std::string own =
      RawExchange(port, "POST /api/skip HTTP/1.1\r\nHost: localhost:" + p +
                            "\r\nOrigin: http://localhost:" + p + "\r\n" + token +
                            "Content-Type: application/json; charset=utf-8\r\n" + length + skip);
  EXPECT_EQ(StatusOf(own), 200) << own.substr(0, 300);
  EXPECT_EQ(BodyOf(own)["status"]["skipped"], 1);
  EXPECT_EQ(BodyOf(own)["group"]["group_id"], 1);

  // Each server has its own token of 32 hexadecimal digits.
  EXPECT_EQ(server_->token().size(), 32u);
  EXPECT_EQ(server_->token().find_first_not_of("0123456789abcdef"), std::string::npos);
  LabelServerOptions other_options;
  other_options.port = 0;
  const LabelServer other(other_options);
  EXPECT_NE(other.token(), server_->token());
  EXPECT_EQ(Slurp(out), "");
}

TEST_F(ServerFixture, ContentLengthMustBeOnePlainDecimalNumber) {
  const std::string out = TempPath("server_content_length.jsonl");
  std::remove(out.c_str());
  Start(Options(out));
  const int port = server_->port();
  const std::string head =
      "POST /api/skip HTTP/1.1\r\n" + Allowed() + "Content-Type: application/json\r\n";
  const std::string skip = R"({"group_id":0})";  // 14 bytes
  struct Case {
    std::string framing;  // the framing lines
    int status;
    std::string error;
  };
  const std::vector<Case> cases{
      {"Content-Length: 0x20\r\n", 400,
       "Content-Length must be a decimal number of bytes, got \"0x20\""},
      {"Content-Length: -5\r\n", 400,
       "Content-Length must be a decimal number of bytes, got \"-5\""},
      {"Content-Length: +14\r\n", 400,
       "Content-Length must be a decimal number of bytes, got \"+14\""},
      {"Content-Length: 1 4\r\n", 400,
       "Content-Length must be a decimal number of bytes, got \"1 4\""},
      {"Content-Length: 14\r\nContent-Length: 14\r\n", 400,
       "Content-Length is given 2 times; a request takes one"},
      {"Content-Length: 14\r\nContent-Length: 0\r\n", 400,
       "Content-Length is given 2 times; a request takes one"},
      {"Content-Length: 14\r\nTransfer-Encoding: chunked\r\n", 400,
       "a request takes Content-Length or Transfer-Encoding, not both (got Content-Length "
       "\"14\" and Transfer-Encoding \"chunked\")"},
      {"Transfer-Encoding: gzip\r\n", 400, "Transfer-Encoding must be \"chunked\", got \"gzip\""},
      {"", 411, "POST /api/skip needs a Content-Length (or Transfer-Encoding: chunked)"},
  };
  for (const Case& c : cases) {
    const std::string answer = RawExchange(port, head + c.framing + "\r\n" + skip);
    EXPECT_EQ(StatusOf(answer), c.status) << c.framing << answer;
    EXPECT_EQ(BodyOf(answer)["error"], c.error) << c.framing;
  }
  const auto state = Get("/api/group");
  EXPECT_EQ(state["status"]["skipped"], 0);
  // A plain number, leading zeros included (RFC 9110: 1*DIGIT), is read.
  const std::string good = RawExchange(port, head + "Content-Length: 0014\r\n\r\n" + skip);
  EXPECT_EQ(StatusOf(good), 200) << good.substr(0, 300);
  EXPECT_EQ(BodyOf(good)["status"]["skipped"], 1);
}

TEST_F(ServerFixture, SlowClientsDoNotHoldTheServer) {
  const std::string out = TempPath("server_slow.jsonl");
  std::remove(out.c_str());
  LabelServerOptions o;
  o.head_deadline = std::chrono::seconds(120);  // only the workers can keep the server free
  o.body_deadline = std::chrono::seconds(120);
  Start(Options(out), o);
  const int port = server_->port();
  // 8 heads and 8 bodies arriving a byte every half second: more than cpp-httplib's default 8
  // workers; each byte comes well within the 5 s a read may wait.
  Tricklers heads(port, 8, "GET /api/group HTTP/1.1\r\n" + Allowed() + "X-Slow: ", 'a',
                  std::chrono::milliseconds(500));
  Tricklers bodies(port, 8,
                   "POST /api/skip HTTP/1.1\r\n" + Allowed() +
                       "Content-Type: application/json\r\nContent-Length: 1000\r\n\r\n",
                   ' ', std::chrono::milliseconds(500));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the server takes them up
  httplib::Client probe("127.0.0.1", port);
  probe.set_default_headers({{"X-Foothold-Token", server_->token()}});
  probe.set_connection_timeout(10, 0);
  probe.set_read_timeout(10, 0);  // a generous bound: a served request takes milliseconds
  for (int k = 0; k < 4; ++k) {
    const auto res = probe.Get("/api/group");
    ASSERT_TRUE(res) << "request " << k << " not answered within 10 s beside 16 slow clients";
    EXPECT_EQ(res->status, 200);
    EXPECT_EQ(nlohmann::json::parse(res->body)["group"]["group_id"], 0);
  }
  heads.Close();
  bodies.Close();
}

TEST_F(ServerFixture, DeadlinesEndSlowRequests) {
  const std::string out = TempPath("server_deadlines.jsonl");
  std::remove(out.c_str());
  LabelServerOptions o;
  o.head_deadline = std::chrono::seconds(1);
  o.body_deadline = std::chrono::seconds(1);
  o.worker_threads = 2;  // fewer workers than slow clients: only the deadlines free them
  Start(Options(out), o);
  const int port = server_->port();
  // A byte every 100 ms: no read waits long, only the total time runs out.
  Tricklers heads(port, 3, "GET /api/group HTTP/1.1\r\n" + Allowed() + "X-Slow: ", 'a',
                  std::chrono::milliseconds(100));
  Tricklers bodies(port, 3,
                   "POST /api/skip HTTP/1.1\r\n" + Allowed() +
                       "Content-Type: application/json\r\nContent-Length: 1000\r\n\r\n",
                   ' ', std::chrono::milliseconds(100));
  for (const std::string& answer : heads.WaitForAnswers(std::chrono::seconds(60))) {
    EXPECT_EQ(StatusOf(answer), 408) << answer;
    EXPECT_EQ(BodyOf(answer)["error"],
              "the request line and headers did not arrive within 1 s (or paused for 5 s)");
  }
  for (const std::string& answer : bodies.WaitForAnswers(std::chrono::seconds(60))) {
    EXPECT_EQ(StatusOf(answer), 408) << answer;
    EXPECT_EQ(BodyOf(answer)["error"],
              "the body of POST /api/skip did not arrive within 1 s (or paused for 5 s)");
  }
  // The session is untouched and serves.
  const auto state = Get("/api/group");
  EXPECT_EQ(state["status"]["skipped"], 0);
  EXPECT_EQ(state["group"]["group_id"], 0);
}

TEST_F(ServerFixture, StopClosesConnectionsStillSendingTheirHead) {
  const std::string out = TempPath("server_stop_slow.jsonl");
  std::remove(out.c_str());
  LabelServerOptions o;
  o.head_deadline = std::chrono::seconds(120);
  Start(Options(out), o);
  Tricklers heads(server_->port(), 4, "GET /api/group HTTP/1.1\r\n" + Allowed() + "X-Slow: ", 'a',
                  std::chrono::milliseconds(200));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the server takes them up
  server_->Stop();
  thread_.join();  // without the close, this would wait for the 120 s deadline
  for (const std::string& answer : heads.WaitForAnswers(std::chrono::seconds(60))) {
    EXPECT_EQ(answer, "");  // closed unanswered: the request had not arrived
  }
}

// The listening socket of this process on `port` (found among its open files), or -1.
int ListeningSocket(int port) {
  DIR* dir = ::opendir("/proc/self/fd");
  if (dir == nullptr) return -1;
  int found = -1;
  while (const dirent* entry = ::readdir(dir)) {
    const int fd = std::atoi(entry->d_name);
    int listening = 0;
    socklen_t size = sizeof(listening);
    sockaddr_in address{};
    socklen_t length = sizeof(address);
    if (::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &size) == 0 && listening == 1 &&
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0 &&
        address.sin_family == AF_INET && ntohs(address.sin_port) == port) {
      found = fd;
    }
  }
  ::closedir(dir);
  return found;
}

TEST_F(ServerFixture, ManySimultaneousConnectionsAreAllAnswered) {
  const std::string out = TempPath("server_backlog.jsonl");
  std::remove(out.c_str());
  Start(Options(out));
  const int port = server_->port();
  // The backlog: Linux reports a listening socket's in tcpi_sacked of TCP_INFO; it is SOMAXCONN
  // capped by net.core.somaxconn (cpp-httplib 0.11 listens with 5).
  const int listener = ListeningSocket(port);
  ASSERT_GE(listener, 0);
  tcp_info info{};
  socklen_t size = sizeof(info);
  ASSERT_EQ(::getsockopt(listener, IPPROTO_TCP, TCP_INFO, &info, &size), 0);
  int somaxconn = SOMAXCONN;
  std::ifstream("/proc/sys/net/core/somaxconn") >> somaxconn;
  EXPECT_EQ(info.tcpi_sacked, static_cast<unsigned>(std::min(SOMAXCONN, somaxconn)));

  // 200 connections opened at once, then a request on each: every one is answered.
  constexpr std::size_t kConnections = 200;
  std::vector<int> fds;
  for (std::size_t k = 0; k < kConnections; ++k) fds.push_back(ConnectLoopback(port, true));
  const std::string request = "GET /api/group HTTP/1.1\r\n" + Allowed() + "\r\n";
  std::vector<std::string> answers(kConnections);
  std::vector<bool> sent(kConnections, false), done(kConnections, false);
  const auto finish = [&](std::size_t k) {  // closed as soon as answered, as a browser does
    ::close(fds[k]);
    done[k] = true;
  };
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);  // hang guard
  while (std::find(done.begin(), done.end(), false) != done.end() &&
         std::chrono::steady_clock::now() < end) {
    std::vector<pollfd> polls;
    std::vector<std::size_t> index;
    for (std::size_t k = 0; k < kConnections; ++k) {
      if (done[k]) continue;
      polls.push_back({fds[k], static_cast<short>(sent[k] ? POLLIN : POLLOUT), 0});
      index.push_back(k);
    }
    ASSERT_GE(::poll(polls.data(), polls.size(), 1000), 0);
    for (std::size_t q = 0; q < polls.size(); ++q) {
      if (polls[q].revents == 0) continue;
      const std::size_t k = index[q];
      if (!sent[k]) {
        sent[k] = ::send(fds[k], request.data(), request.size(), MSG_NOSIGNAL) ==
                  static_cast<ssize_t>(request.size());
        if (!sent[k]) finish(k);
        continue;
      }
      char buffer[65536];
      const ssize_t n = ::recv(fds[k], buffer, sizeof(buffer), 0);
      if (n > 0) {
        answers[k].append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EAGAIN) {
        finish(k);
      }
    }
  }
  int answered = 0;
  for (std::size_t k = 0; k < kConnections; ++k) {
    if (!done[k]) ::close(fds[k]);
    answered += StatusOf(answers[k]) == 200 ? 1 : 0;
  }
  EXPECT_EQ(answered, static_cast<int>(kConnections));
}

TEST(LabelServer, PortInUseIsOneClearError) {
  httplib::Server blocker;
  const int port = blocker.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  LabelServerOptions o;
  o.port = port;
  try {
    LabelServer server(o);
    ADD_FAILURE() << "bound a port in use";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("--port: cannot listen on 127.0.0.1:" + std::to_string(port)),
        std::string::npos)
        << e.what();
  }
  o.port = 70000;
  EXPECT_THROW(LabelServer{o}, InputError);
}

TEST(LabelServer, MissingAssetsSayToRunSetup) {
  try {
    RequireWebAssets("/nonexistent-web-dir");
    ADD_FAILURE() << "accepted a missing web folder";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-web-dir/page/index.html"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("run scripts/setup.sh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace foothold
