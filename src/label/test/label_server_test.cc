// LabelServer over HTTP (httplib::Client on an ephemeral loopback port): the JSON API of
// docs/LABEL.md, the label line it writes, its 400 answers, and the served page files.
#include "foothold/label/label_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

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

  // A good order: the file gains exactly one line in the DESIGN.md 5 format.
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
    ASSERT_EQ(line["features"][k].size(), 11u);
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
