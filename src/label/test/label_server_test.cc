// LabelServer over HTTP (httplib::Client on an ephemeral loopback port): the JSON API of
// docs/LABEL.md, the label line it writes, its 400 answers, and the served page files.
#include "foothold/label/label_server.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "foothold/core/error.h"
#include "foothold/features/feature_vector.h"
#include "label_test_map.h"

namespace foothold {
namespace {

using label_test::Slurp;
using label_test::TempPath;
using label_test::TestMap;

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
  void Start(const LabelSessionOptions& options) {
    session_ = std::make_unique<LabelSession>(RobotModel::Paper(), TestMap(), options);
    LabelServerOptions server_options;
    server_options.port = 0;
    server_ = std::make_unique<LabelServer>(server_options);
    ASSERT_GT(server_->port(), 0);
    thread_ = std::thread([this] { server_->Run(*session_); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_read_timeout(30, 0);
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
                     "POST /api/order HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                     "Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n",
                     64u << 20);
  EXPECT_EQ(chunked.rfind("HTTP/1.1 413", 0), 0u) << chunked.substr(0, 300);
  EXPECT_NE(chunked.find(R"({"error":"the body of POST /api/order is larger than the limit of )"
                         R"(65536 bytes"})"),
            std::string::npos)
      << chunked.substr(0, 300);
  EXPECT_LT(PeakRssKiB() - rss_before, 16 * 1024) << "the server held the body";
  // The same to a path that is not the API's, and to a method the server does not take.
  const std::string other = RawChunkedPost(
      server_->port(), "POST /elsewhere HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n", 1u << 20);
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
  const std::string small = RawChunkedPost(
      server_->port(), "POST /api/skip HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n", 0);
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
