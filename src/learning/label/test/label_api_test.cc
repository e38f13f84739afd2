// HandleLabelRequest without sockets: the answers of the API to good and hostile requests
// (integers out of range, deep or large bodies, unknown paths and methods, random bytes).
#include "foothold/learning/label/label_api.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "foothold/base/json_parse.h"
#include "foothold/learning/cost_learning.h"
#include "foothold/learning/label/label_training.h"
#include "foothold_testing/label_test_map.h"

namespace foothold {
namespace {

using label_test::TempPath;
using label_test::TestMap;

class LabelApi : public ::testing::Test {
 protected:
  void SetUp() override {
    labels_ = TempPath(
        "api_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
        ".jsonl");
    session_.reset();  // releases the label file's lock
    std::remove(labels_.c_str());
    LabelSessionOptions o;
    o.groups.seed = 3;
    o.map_path = "test.map";
    o.labels_path = labels_;
    session_ = std::make_unique<LabelSession>(RobotModel::Paper(), TestMap(), o);
  }
  LabelApiResponse Call(std::string_view method, std::string_view path, std::string_view body) {
    return HandleLabelRequest(*session_, view_, method, path, body);
  }
  // Expects `status` and, for an error, a one-line {"error"} naming every part; the message.
  std::string Expect(const LabelApiResponse& r, int status,
                     const std::vector<std::string>& parts = {}) {
    EXPECT_EQ(r.status, status) << r.body;
    const nlohmann::json j = nlohmann::json::parse(r.body);
    if (status < 400) return "";
    const std::string error = j.at("error").get<std::string>();
    for (const std::string& part : parts) {
      EXPECT_NE(error.find(part), std::string::npos) << error << " lacks " << part;
    }
    EXPECT_EQ(error.find('\n'), std::string::npos);
    EXPECT_LT(error.size(), 300u) << error;
    return error;
  }

  std::string labels_;
  GroupViewOptions view_;
  std::unique_ptr<LabelSession> session_;
};

TEST_F(LabelApi, AnswersTheRoutesOfTheApi) {
  const nlohmann::json state = nlohmann::json::parse(Call("GET", "/api/group", "").body);
  EXPECT_EQ(state["group"]["group_id"], 0);
  EXPECT_EQ(Call("HEAD", "/api/group", "").status, 200);
  Expect(Call("POST", "/api/order", R"({"group_id":0,"order":[2,0,3,1]})"), 200);
  const nlohmann::json skipped =
      nlohmann::json::parse(Call("POST", "/api/skip", R"({"group_id":1})").body);
  EXPECT_EQ(skipped["status"]["skipped"], 1);
  EXPECT_EQ(skipped["group"]["group_id"], 2);
  EXPECT_EQ(ReadLabelGroups(labels_).size(), 1u);
  Expect(Call("POST", "/api/finish", "anything"), 200);
  EXPECT_TRUE(session_->done());
  Expect(Call("POST", "/api/order", R"({"group_id":2,"order":[2,0,3,1]})"), 400,
         {"the labelling session has ended"});
}

// POST /api/train: its "model" field, training off without a weights path, and with one the file
// of the linear cost LearnCostModel learns from the label file (10 groups per leg ordered here).
TEST_F(LabelApi, TrainsTheModelOfTheRequestIntoTheWeightsPath) {
  Expect(Call("POST", "/api/train", R"({"model":"boosted"})"), 400,
         {"training is off: start foothold label with --weights-out FILE"});
  Expect(Call("POST", "/api/train", R"({"model":3})"), 400,
         {"POST /api/train: \"model\" must be linear or boosted, got 3"});
  Expect(Call("POST", "/api/train", R"({"model":"Linear"})"), 400, {"got \"Linear\""});
  Expect(Call("POST", "/api/train", "[1]"), 400, {"must be a JSON object"});
  Expect(Call("GET", "/api/train", ""), 405, {"/api/train takes POST only"});

  const std::string weights = TempPath("api_train_weights.json");
  std::remove(weights.c_str());
  LabelSessionOptions o = session_->options();
  o.weights_path = weights;
  session_.reset();
  session_ = std::make_unique<LabelSession>(RobotModel::Paper(), TestMap(), o);
  const nlohmann::json state = nlohmann::json::parse(Call("GET", "/api/group", "").body);
  EXPECT_EQ(state["status"]["weights_out"], weights);
  Expect(Call("POST", "/api/train", ""), 400, {"holds no groups yet"});
  for (int k = 0; k < 40; ++k) {
    const std::string order = k % 3 == 0 ? "[2,0,3,1]" : k % 3 == 1 ? "[0,1,2,3]" : "[3,1,0,2]";
    Expect(Call("POST", "/api/order",
                R"({"group_id":)" + std::to_string(k) + R"(,"order":)" + order + "}"),
           200);
  }
  const LabelApiResponse r = Call("POST", "/api/train", "");
  ASSERT_EQ(r.status, 200) << r.body;
  const nlohmann::json trained = nlohmann::json::parse(r.body)["trained"];
  EXPECT_EQ(trained["model"], "linear");
  EXPECT_EQ(trained["groups"], 40);
  const std::vector<LabelGroup> labels = ReadLabelGroups(labels_);
  const LearnedCostModel expected =
      LearnCostModel(labels, CommonFeatureSet(labels), CostLearningOptions{}, labels_);
  const CostWeights written = LoadWeights(weights);
  EXPECT_FALSE(written.is_boosted());
  for (const LegCostResult& leg : expected.legs) {
    EXPECT_EQ(written.ForLeg(leg.leg), expected.weights.ForLeg(leg.leg)) << LegName(leg.leg);
    EXPECT_EQ(trained["legs"][std::string(LegName(leg.leg))]["cv_accuracy"], leg.cv_accuracy);
  }
  EXPECT_EQ(written.source, "train:" + labels_);
  EXPECT_EQ(written.training["model"], "linear");
  std::remove(weights.c_str());
}

TEST_F(LabelApi, IntegersOutOfRangeAreRefusedNamingFieldAndValue) {
  const std::string order_route =
      "POST /api/order: \"group_id\" must be an integer from 0 to "
      "2147483647, got ";
  for (const std::string id :
       {"4294967296", "-1", "2147483648", "18446744073709551615", "-9223372036854775808", "1e3",
        "0.5", "\"0\"", "true", "null", "[0]", "99999999999999999999999"}) {
    Expect(Call("POST", "/api/order", R"({"group_id":)" + id + R"(,"order":[0,1,2,3]})"), 400,
           {order_route + QuoteForMessage(nlohmann::json::parse(id).dump())});
    Expect(Call("POST", "/api/skip", R"({"group_id":)" + id + "}"), 400,
           {"POST /api/skip: \"group_id\" must be an integer from 0 to 2147483647"});
  }
  Expect(Call("POST", "/api/order", R"({"group_id":2147483647,"order":[0,1,2,3]})"), 400,
         {"group_id 2147483647 is not the group on offer (0)"});
  for (const std::string entry : {"4294967296", "4", "-1", "-4294967293", "1.0", "\"1\""}) {
    Expect(Call("POST", "/api/order", R"({"group_id":0,"order":[0,1,2,)" + entry + "]}"), 400,
           {"POST /api/order: \"order\" entries must be candidate indices from 0 to 3, got " +
            nlohmann::json::parse(entry).dump()});
  }
  Expect(Call("POST", "/api/order", R"({"group_id":0,"order":[0,1,2]})"), 400,
         {"needs \"order\": the 4 candidate indices 0..3 from best to worst, got [0,1,2]"});
  Expect(Call("POST", "/api/order", R"({"group_id":0})"), 400, {"got none"});
  Expect(Call("POST", "/api/order", R"({"group_id":0,"order":[0,0,1,2]})"), 400,
         {"order must list the candidates 0, 1, 2, 3 once each"});
  Expect(Call("POST", "/api/skip", "{}"), 400, {"POST /api/skip needs \"group_id\""});
  EXPECT_FALSE(std::filesystem::exists(labels_));  // nothing saved, no file
  EXPECT_EQ(session_->current_id(), 0);
}

TEST_F(LabelApi, DeepLargeOrMalformedBodiesAreRefused) {
  const std::string deeper = "arrays and objects nest deeper than 64 levels";
  Expect(Call("POST", "/api/order", std::string(60000, '[')), 400,
         {"the body of POST /api/order: " + deeper});
  Expect(Call("POST", "/api/skip", "{\"group_id\":" + std::string(60000, '[')), 400, {deeper});
  std::string objects;
  for (int k = 0; k < 10000; ++k) objects += "{\"a\":";
  Expect(Call("POST", "/api/order", objects), 400, {deeper});
  Expect(Call("POST", "/api/order", std::string(kMaxLabelRequestBytes + 1, ' ')), 413,
         {"the body of POST /api/order is larger than the limit of 65536 bytes"});
  Expect(Call("POST", "/api/finish", std::string(100000, '[')), 413, {"65536 bytes"});
  EXPECT_FALSE(session_->done());
  Expect(Call("POST", "/api/order", "{\"group_id\":0,"), 400, {"not valid JSON"});
  std::string sevens = "[7";
  for (int k = 0; k < 20000; ++k) sevens += ",7";
  Expect(Call("POST", "/api/order", sevens + "]"), 400,
         {"the body of POST /api/order must be a JSON object, got [7,7,7", "..."});
  Expect(Call("POST", "/api/order", "\"" + std::string(60000, 'x') + "\""), 400, {"..."});
  Expect(Call("POST", "/api/order", "\"\xff\""), 400, {"not valid JSON"});
}

TEST_F(LabelApi, UnknownPathsAndMethodsAreRefused) {
  Expect(Call("GET", "/api/nothing", ""), 404, {"unknown API path in GET /api/nothing"});
  Expect(Call("POST", "/index.html", "{}"), 404, {"unknown API path"});
  Expect(Call("GET", "/api/order", ""), 405, {"GET /api/order: /api/order takes POST only"});
  Expect(Call("POST", "/api/group", "{}"), 405, {"/api/group takes GET only"});
  Expect(Call("DELETE", "/api/skip", ""), 405, {"/api/skip takes POST only"});
  const std::string long_path = "/api/" + std::string(100000, 'p');
  Expect(Call("GET", long_path, ""), 404, {"..."});
}

// A small deterministic fuzz: random methods, paths and bodies (bytes, mutated valid bodies)
// are each answered with a known status and a JSON body; no exception escapes, no 500.
TEST_F(LabelApi, RandomRequestsAreAnsweredWithoutInternalErrors) {
  std::mt19937_64 rng(12345);
  const std::vector<std::string> methods{"GET", "POST", "HEAD", "PUT", "", "post"};
  const std::vector<std::string> paths{"/api/group", "/api/order", "/api/skip",  "/api/finish",
                                       "/api/",      "/",          "/api/order/"};
  const std::vector<std::string> seeds{R"({"group_id":0,"order":[2,0,3,1]})", R"({"group_id":1})",
                                       "{}", "[[[[]]]]", ""};
  int answered = 0;
  for (int k = 0; k < 3000; ++k) {
    const std::string& method = methods[rng() % methods.size()];
    const std::string& path = paths[rng() % paths.size()];
    std::string body = seeds[rng() % seeds.size()];
    const int edits = static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = body.empty() ? 0 : rng() % (body.size() + 1);
      switch (rng() % 3) {
        case 0: body.insert(at, 1, static_cast<char>(rng() % 256)); break;
        case 1:
          if (!body.empty() && at < body.size()) body.erase(at, 1);
          break;
        default: body.insert(at, std::string(rng() % 100, "[{\"9-,:]}"[rng() % 8])); break;
      }
    }
    const LabelApiResponse r = Call(method, path, body);
    ASSERT_TRUE(r.status == 200 || r.status == 400 || r.status == 404 || r.status == 405 ||
                r.status == 413)
        << r.status << " " << r.body;
    const nlohmann::json j = nlohmann::json::parse(r.body);
    if (r.status >= 400) {
      EXPECT_TRUE(j.at("error").is_string());
    }
    ++answered;
    if (session_->done()) SetUp();  // a finished session answers 400 to everything
  }
  EXPECT_EQ(answered, 3000);
}

}  // namespace
}  // namespace foothold
