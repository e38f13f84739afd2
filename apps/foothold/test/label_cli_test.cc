// `foothold label` run as a user runs it: the built CLI in a child process, driven over HTTP.
// GCC 12 with the sanitizers warns of uninitialised members inside std::regex that are
// initialised (a known false positive of sanitized builds); the release build keeps the warning.
#if defined(__SANITIZE_ADDRESS__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "foothold/learning/label_group.h"
#include "foothold/planning/cost_weights.h"
#include "foothold_testing/label_test_map.h"

// After the Eigen users: httplib pulls in <resolv.h>, whose _res macro breaks Eigen's headers.
#include <httplib.h>

namespace foothold {
namespace {

using label_test::Slurp;
using label_test::TempPath;
using label_test::TestMapPath;

// `client` with the token of the page its server serves at / (the API refuses requests without
// it); false when the page did not come.
bool TakeToken(httplib::Client& client) {
  const auto page = client.Get("/");
  if (!page || page->status != 200) return false;
  const std::string token = label_test::TokenInPage(page->body);
  client.set_default_headers({{"X-Foothold-Token", token}});
  return token.size() == 32;
}

// The CLI running in a child process with stdout and stderr in files.
class CliProcess {
 public:
  explicit CliProcess(const std::vector<std::string>& args, const std::string& tag)
      : out_(TempPath(tag + ".out")), err_(TempPath(tag + ".err")) {
    pid_ = fork();
    if (pid_ == 0) {
      const int out = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(out, 1);
      dup2(err, 2);
      std::vector<char*> argv;
      std::string cli = FOOTHOLD_CLI;
      argv.push_back(cli.data());
      std::vector<std::string> copy = args;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(cli.c_str(), argv.data());
      _exit(127);
    }
  }
  ~CliProcess() {
    if (pid_ > 0 && status_ < -1) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  // The URL the CLI prints once it serves (stderr with --json), or "" after `seconds`.
  std::string WaitForUrl(double seconds = 60.0) {
    const std::regex url("http://127\\.0\\.0\\.1:([0-9]+)/");
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      std::smatch m;
      const std::string text = Slurp(err_) + Slurp(out_);
      if (std::regex_search(text, m, url)) {
        port_ = std::stoi(m[1]);
        return m[0];
      }
      if (Exited()) return "";
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return "";
  }
  // Waits for the exit; the exit status, or -1 when it did not exit normally.
  // A process still running after `seconds` is killed (status -1), so a test cannot hang.
  int Wait(double seconds = 60.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!Exited()) {
      if (std::chrono::steady_clock::now() > end) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        status_ = -1;
        ADD_FAILURE() << "foothold label still running after " << seconds << " s: " << err();
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return status_;
  }
  bool Exited() {
    if (status_ >= -1) return true;
    int raw = 0;
    if (waitpid(pid_, &raw, WNOHANG) == pid_) {
      status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
      return true;
    }
    return false;
  }
  pid_t pid() const { return pid_; }
  int port() const { return port_; }
  std::string out() const { return Slurp(out_); }
  std::string err() const { return Slurp(err_); }

 private:
  std::string out_, err_;
  pid_t pid_{-1};
  int status_{-2};
  int port_{0};
};

TEST(LabelCli, LabelsTheTargetCountAndPrintsOneJsonSummary) {
  const std::string out = TempPath("cli.jsonl");
  std::remove(out.c_str());
  CliProcess cli({"label", TestMapPath(), "-o", out, "--port", "0", "--groups", "2", "--seed", "4",
                  "--name", "cli", "--json"},
                 "cli_target");
  ASSERT_NE(cli.WaitForUrl(), "") << cli.err();
  httplib::Client client("127.0.0.1", cli.port());
  ASSERT_TRUE(TakeToken(client));
  for (int k = 0; k < 2; ++k) {
    const auto state = client.Get("/api/group");
    ASSERT_TRUE(state);
    ASSERT_EQ(state->status, 200);
    const int id = nlohmann::json::parse(state->body)["group"]["group_id"];
    const auto res =
        client.Post("/api/order", R"({"group_id":)" + std::to_string(id) + R"(,"order":[0,1,2,3]})",
                    "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
  }
  ASSERT_EQ(cli.Wait(), 0) << cli.err();
  const auto j = nlohmann::json::parse(cli.out());  // exactly one JSON object
  EXPECT_EQ(j["saved"], 2);
  EXPECT_EQ(j["existing"], 0);
  EXPECT_EQ(j["total"], 2);
  EXPECT_EQ(j["stopped_by"], "target");
  EXPECT_EQ(j["source"], "human:cli");
  EXPECT_EQ(j["output"], out);
  const auto labels = ReadLabelGroups(out);
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].seed.value_or(0), 4u);
  EXPECT_EQ(labels[0].map_path.value_or(""), TestMapPath());

  // Again on the same file: resumes after the two groups, and SIGTERM stops it cleanly.
  CliProcess again(
      {"label", TestMapPath(), "-o", out, "--port", "0", "--seed", "4", "--name", "cli", "--json"},
      "cli_resume");
  ASSERT_NE(again.WaitForUrl(), "") << again.err();
  httplib::Client client2("127.0.0.1", again.port());
  ASSERT_TRUE(TakeToken(client2));
  const auto state = client2.Get("/api/group");
  ASSERT_TRUE(state);
  const auto s = nlohmann::json::parse(state->body);
  EXPECT_EQ(s["status"]["existing"], 2);
  EXPECT_EQ(s["group"]["group_id"], 2);
  kill(again.pid(), SIGTERM);
  ASSERT_EQ(again.Wait(), 0) << again.err();
  const auto j2 = nlohmann::json::parse(again.out());
  EXPECT_EQ(j2["stopped_by"], "interrupted");
  EXPECT_EQ(j2["existing"], 2);
  EXPECT_EQ(j2["existing_matched"], 2);
  EXPECT_EQ(j2["resumed_at_group"], 2);
  EXPECT_EQ(j2["saved"], 0);
  EXPECT_EQ(ReadLabelGroups(out).size(), 2u);
}

TEST(LabelCli, ASecondLabelOnOneFileFailsAtOnceAndAKilledOneLeavesItFree) {
  const std::string out = TempPath("cli_lock.jsonl");
  std::remove(out.c_str());
  std::remove((out + ".lock").c_str());
  CliProcess first({"label", TestMapPath(), "-o", out, "--port", "0", "--json"}, "cli_lock_1");
  ASSERT_NE(first.WaitForUrl(), "") << first.err();
  CliProcess second({"label", TestMapPath(), "-o", out, "--port", "0", "--json"}, "cli_lock_2");
  EXPECT_EQ(second.Wait(), 1);
  EXPECT_EQ(second.err(), "foothold: error: label file '" + out +
                              "' is in use by another foothold label (it holds '" + out +
                              ".lock'); stop that one or choose another -o\n");
  EXPECT_EQ(second.out(), "");
  // Killed: the kernel drops its lock (the lock file stays); the next one starts.
  kill(first.pid(), SIGKILL);
  EXPECT_EQ(first.Wait(), -1);
  CliProcess third({"label", TestMapPath(), "-o", out, "--port", "0", "--json"}, "cli_lock_3");
  ASSERT_NE(third.WaitForUrl(), "") << third.err();
  httplib::Client client("127.0.0.1", third.port());
  ASSERT_TRUE(TakeToken(client));
  const auto finished = client.Post("/api/finish", "", "application/json");
  ASSERT_TRUE(finished);
  EXPECT_EQ(finished->status, 200);
  EXPECT_EQ(third.Wait(), 0) << third.err();
}

// POST /api/train with `body` on the running server; the answer's status and body.
std::pair<int, nlohmann::json> Train(httplib::Client& client, const std::string& body) {
  // Training runs inside the request: a boosted model takes a few seconds (more under the
  // sanitizers) before the answer starts, past httplib's default read timeout of 5 s.
  client.set_read_timeout(std::chrono::seconds(120));
  const auto res = client.Post("/api/train", body, "application/json");
  if (!res) return {-1, nullptr};
  return {res->status, nlohmann::json::parse(res->body)};
}

// The order of a group by a simple rule of the page's own numbers: the candidate nearest the
// default foothold first.
std::string OrderNearestFirst(const nlohmann::json& group) {
  std::vector<int> order{0, 1, 2, 3};
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return group["candidates"][a]["distance_m"].get<double>() <
           group["candidates"][b]["distance_m"].get<double>();
  });
  return nlohmann::json(order).dump();
}

// The page's training: 10 groups per leg ordered on the page, POST /api/train with the boosted
// model writes a boosted weights file that `foothold select --weights` reads and on which
// `foothold evaluate` finds the training accuracy the answer reported.
TEST(LabelCli, TrainsTheBoostedModelFromThePagesLabels) {
  const std::string out = TempPath("cli_train.jsonl");
  const std::string weights = TempPath("cli_train_weights.json");
  std::remove(out.c_str());
  std::remove(weights.c_str());
  CliProcess cli({"label", TestMapPath(), "-o", out, "--port", "0", "--seed", "4", "--name",
                  "trainer", "--weights-out", weights, "--json"},
                 "cli_train");
  ASSERT_NE(cli.WaitForUrl(), "") << cli.err();
  httplib::Client client("127.0.0.1", cli.port());
  ASSERT_TRUE(TakeToken(client));
  auto [status, early] = Train(client, R"({"model":"boosted"})");
  EXPECT_EQ(status, 400);
  EXPECT_EQ(early["error"], "label file '" + out + "' holds no groups yet; nothing to train");
  std::tie(status, early) = Train(client, R"({"model":"forest"})");
  EXPECT_EQ(status, 400);
  EXPECT_EQ(early["error"], "POST /api/train: \"model\" must be linear or boosted, got \"forest\"");
  for (int k = 0; k < 40; ++k) {  // LF, RF, LB, RB of each pose in turn
    const auto state = client.Get("/api/group");
    ASSERT_TRUE(state);
    const auto group = nlohmann::json::parse(state->body)["group"];
    const auto res = client.Post("/api/order",
                                 R"({"group_id":)" + std::to_string(group["group_id"].get<int>()) +
                                     R"(,"order":)" + OrderNearestFirst(group) + "}",
                                 "application/json");
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
  }
  EXPECT_FALSE(std::ifstream(weights).good()) << "nothing is written before a training request";
  const auto [trained_status, answer] = Train(client, R"({"model":"boosted"})");
  ASSERT_EQ(trained_status, 200) << answer.dump();
  const auto& trained = answer["trained"];
  EXPECT_EQ(trained["model"], "boosted");
  EXPECT_EQ(trained["weights"], weights);
  EXPECT_EQ(trained["groups"], 40);
  EXPECT_EQ(trained["feature_set"], "extended");
  EXPECT_EQ(answer["status"]["saved"], 40);  // the state comes along, as with every POST
  const CostWeights loaded = LoadWeights(weights);
  EXPECT_TRUE(loaded.is_boosted());
  EXPECT_EQ(loaded.feature_set().name(), "extended");

  CliProcess select({"select", TestMapPath(), "--center", "1.1,1.1", "--heading", "0", "--weights",
                     weights, "--json"},
                    "cli_train_select");
  ASSERT_EQ(select.Wait(), 0) << select.err();
  EXPECT_EQ(nlohmann::json::parse(select.out())["legs"].size(), 4u);
  CliProcess evaluate({"evaluate", out, "--weights", weights, "--json"}, "cli_train_evaluate");
  ASSERT_EQ(evaluate.Wait(), 0) << evaluate.err();
  const auto e = nlohmann::json::parse(evaluate.out());
  for (const char* leg : {"LF", "RF", "LB", "RB"}) {
    EXPECT_EQ(trained["legs"][leg]["groups"], 10) << leg;
    EXPECT_EQ(e["legs"][leg]["accuracy"], trained["legs"][leg]["train_accuracy"]) << leg;
    EXPECT_GT(trained["legs"][leg]["train_accuracy"].get<double>(), 0.5) << leg;
  }
  // The linear model by default (no "model"): the file is replaced by linear weights.
  const auto [linear_status, linear] = Train(client, "{}");
  ASSERT_EQ(linear_status, 200) << linear.dump();
  EXPECT_EQ(linear["trained"]["model"], "linear");
  EXPECT_FALSE(LoadWeights(weights).is_boosted());
  ASSERT_TRUE(client.Post("/api/finish", "", "application/json"));
  EXPECT_EQ(cli.Wait(), 0) << cli.err();
}

TEST(LabelCli, TrainingIsOffWithoutWeightsOut) {
  const std::string out = TempPath("cli_no_train.jsonl");
  std::remove(out.c_str());
  CliProcess cli({"label", TestMapPath(), "-o", out, "--port", "0"}, "cli_no_train");
  ASSERT_NE(cli.WaitForUrl(), "") << cli.err();
  httplib::Client client("127.0.0.1", cli.port());
  ASSERT_TRUE(TakeToken(client));
  const auto [status, answer] = Train(client, R"({"model":"boosted"})");
  EXPECT_EQ(status, 400);
  EXPECT_EQ(answer["error"], "training is off: start foothold label with --weights-out FILE");
  ASSERT_TRUE(client.Post("/api/finish", "", "application/json"));
  EXPECT_EQ(cli.Wait(), 0) << cli.err();
}

TEST(LabelCli, ADeepLabelFileIsOneLineNamingIt) {
  const std::string deep = TempPath("cli_deep.jsonl");
  const std::string text = "\n" + std::string(60000, '[') + "\n";
  label_test::WriteText(deep, text);
  CliProcess cli({"label", TestMapPath(), "-o", deep, "--port", "0"}, "cli_deep");
  EXPECT_EQ(cli.Wait(), 1);
  EXPECT_EQ(cli.err(), "foothold: error: label file '" + deep +
                           "' line 2: arrays and objects nest deeper than 64 levels, the limit "
                           "of foothold's JSON readers\n");
  EXPECT_EQ(Slurp(deep), text);
}

TEST(LabelCli, BadInputsAreOneClearErrorAndWriteNothing) {
  const std::string out = TempPath("cli_bad.jsonl");
  std::remove(out.c_str());
  struct Case {
    std::vector<std::string> args;
    std::string message;
    int status;  // 2: a bad option value; 1: a missing file or the port in use
  };
  httplib::Server blocker;
  const int port = blocker.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  const std::string missing_map = TempPath("no_such.map");
  const std::vector<Case> cases = {
      {{"label", missing_map, "-o", out}, missing_map, 1},
      {{"label", TestMapPath(), "-o", out, "--groups", "0"}, "--groups", 2},
      {{"label", TestMapPath(), "-o", out, "--leg", "XX"}, "--leg", 2},
      {{"label", TestMapPath(), "-o", out, "--name", "a b"}, "--name", 2},
      {{"label", TestMapPath(), "-o", out, "--web-dir", "/nonexistent"}, "run scripts/setup.sh", 1},
      {{"label", TestMapPath(), "-o", out, "--weights-out", out}, "--weights-out", 2},
      {{"label", TestMapPath(), "-o", out, "--port", std::to_string(port)},
       "--port: cannot listen on 127.0.0.1:" + std::to_string(port),
       1},
  };
  int k = 0;
  for (const Case& c : cases) {
    CliProcess cli(c.args, "cli_bad_" + std::to_string(k++));
    EXPECT_EQ(cli.Wait(), c.status) << c.message;
    const std::string err = cli.err();
    EXPECT_NE(err.find("foothold: error:"), std::string::npos) << err;
    EXPECT_NE(err.find(c.message), std::string::npos) << err;
    EXPECT_EQ(cli.out(), "");
  }
  // None of them got as far as writing the output.
  std::ifstream never(out);
  EXPECT_FALSE(never.good()) << out;
  const std::string malformed = TempPath("cli_malformed.jsonl");
  label_test::WriteText(malformed, "not json\n");
  CliProcess cli({"label", TestMapPath(), "-o", malformed}, "cli_malformed");
  EXPECT_EQ(cli.Wait(), 1);
  EXPECT_NE(cli.err().find(malformed), std::string::npos) << cli.err();
  EXPECT_EQ(Slurp(malformed), "not json\n");
}

}  // namespace
}  // namespace foothold
