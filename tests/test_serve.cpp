// The decision service: every route and error status through DecisionService::handle, an
// assembly episode played through the service equal to the same episode played in the game,
// and the HTTP layer on loopback (limits, tokens).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "assembly_tasks.hpp"
#include "eval/assembly_eval.hpp"
#include "game/assembly/assembly_humans.hpp"
#include "rl/trainer.hpp"
#include "serve/http_server.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Two trained runs, shared by the tests of this file: a gearbox robot and a bandit robot.
class Serve : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = fs::path(::testing::TempDir()) / ("rarl_serve_" + std::to_string(getpid()));
    fs::remove_all(root);
    TrainConfig c;
    c.num_games = 16;
    c.rollout_steps = 32;
    c.total_steps = 4096;
    Trainer(c, testing::assembly_from(testing::kGearboxAssembly), root / "gearbox").run();
    Trainer(c, testing::task_from(testing::kBandit), root / "bandit").run();
  }
  void SetUp() override { service = std::make_unique<DecisionService>(std::vector<fs::path>{root / "gearbox", root / "bandit"}); }

  json call(const std::string& method, const std::string& path, const std::string& body = "", int expect = 200) {
    const ServiceReply r = service->handle(method, path, body);
    EXPECT_EQ(r.status, expect) << method << " " << path << " " << body << " -> " << r.body;
    return json::parse(r.body);
  }

  static inline fs::path root;
  std::unique_ptr<DecisionService> service;
};

TEST_F(Serve, HealthAndPolicies) {
  EXPECT_EQ(call("GET", "/healthz")["status"], "ok");
  const json p = call("GET", "/v1/policies")["policies"];
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0]["name"], "bandit");
  EXPECT_EQ(p[0]["kind"], "grid");
  EXPECT_EQ(p[1]["name"], "gearbox");
  EXPECT_EQ(p[1]["kind"], "assembly");
  EXPECT_EQ(p[1]["task"], "gearbox");
}

TEST_F(Serve, BadRequestsGetTheirStatusAndChangeNothing) {
  call("POST", "/v1/sessions", "{not json", 400);
  call("POST", "/v1/sessions", "[1, 2]", 400);
  call("POST", "/v1/sessions", R"({"policy": 3})", 400);
  call("POST", "/v1/sessions", R"({"policy": "nope"})", 404);
  call("GET", "/v1/sessions/0123", "", 404);
  call("GET", "/v1/nothing", "", 404);
  call("DELETE", "/healthz", "", 405);
  EXPECT_EQ(service->sessions(), 0u);
  const std::string id = call("POST", "/v1/sessions", R"({"policy": "gearbox"})", 201)["session"];
  const json before = call("GET", "/v1/sessions/" + id);
  const std::string actions = "/v1/sessions/" + id + "/actions";
  call("POST", actions, R"({"agent": "cat", "action": "wait"})", 400);
  call("POST", actions, R"({"agent": "human", "action": 7})", 400);
  call("POST", actions, R"({"agent": "human", "action": "start:nothing"})", 400);
  // At t = 0 under alternating turns the human decides first: the robot is out of turn, and the
  // human may not start the shaft (robot-only).
  EXPECT_NE(call("POST", actions, R"({"agent": "robot", "action": "start:housing"})", 409)["error"].get<std::string>().find("robot"),
            std::string::npos);
  call("POST", actions, R"({"agent": "human", "action": "start:shaft"})", 409);
  EXPECT_EQ(call("GET", "/v1/sessions/" + id), before);
  call("DELETE", "/v1/sessions/" + id);
  call("GET", "/v1/sessions/" + id, "", 404);
}

// Played through the service, decision by decision, the learned robot with the cooperative
// human ends where the same two end in the game itself.
TEST_F(Serve, AnAssemblyEpisodeThroughTheServiceEqualsTheGame) {
  AssemblyRun run = load_assembly_run(root / "gearbox");
  AssemblyGame mirror(run.task);
  const auto human = make_scripted_human("cooperative", run.task);
  SplitMix64 rng(1);
  json session = call("POST", "/v1/sessions", R"({"policy": "gearbox"})", 201);
  const std::string id = session["session"];
  int decisions = 0;
  while (!mirror.over()) {
    AssemblyAction r, h;
    if (mirror.decides(Agent::robot)) {
      r = action_at(run.robot->greedy_action(mirror.observation(Agent::robot), mirror.mask(Agent::robot)), run.task.size());
      const json next = call("GET", "/v1/sessions/" + id + "/next");
      ASSERT_EQ(next["action"], token_of(r, run.task));
      call("POST", "/v1/sessions/" + id + "/actions", json{{"agent", "robot"}, {"action", token_of(r, run.task)}}.dump());
    }
    if (mirror.decides(Agent::human)) {
      h = human->act({mirror.layout(), mirror.state(), mirror.view(), mirror.mask(Agent::human), r}, rng);
      call("POST", "/v1/sessions/" + id + "/actions", json{{"agent", "human"}, {"action", token_of(h, run.task)}}.dump());
    }
    mirror.step(r, h);
    ++decisions;
  }
  const json end = call("GET", "/v1/sessions/" + id)["state"];
  EXPECT_EQ(end["t"], mirror.state().t);
  EXPECT_EQ(end["terminated"], true);
  EXPECT_GT(decisions, 5);
  EXPECT_EQ(evaluate_assembly(run, "cooperative", 1, true, 1, 100000, "test").worst, mirror.state().t);
  call("POST", "/v1/sessions/" + id + "/actions", R"({"agent": "robot", "action": "wait"})", 409);  // over
}

TEST_F(Serve, AGridStepIsPlayedOnceEveryActingAgentHasReported) {
  const std::string id = call("POST", "/v1/sessions", R"({"policy": "bandit"})", 201)["session"];
  const std::string actions = "/v1/sessions/" + id + "/actions";
  EXPECT_EQ(call("POST", actions, R"({"agent": "human", "action": "W"})")["waiting_for"], "robot");
  call("POST", actions, R"({"agent": "human", "action": "W"})", 409);  // once per step
  call("POST", actions, R"({"agent": "robot", "action": "Q"})", 400);
  const json played = call("POST", actions, R"({"agent": "robot", "action": "W"})");
  ASSERT_EQ(played["records"].size(), 2u);
  EXPECT_EQ(played["state"]["step"], 1);
  const json next = call("GET", "/v1/sessions/" + id + "/next");
  EXPECT_EQ(next["probabilities"].size(), 5u);
}

// Every accepted change is journaled: a service started again on the journal has the sessions
// back in the same state, a pending grid report included; a damaged tail is cut off and
// reported, the sessions before it kept, and new changes append after it.
TEST_F(Serve, AJournalBringsEverySessionBack) {
  const fs::path journal = root / ("journal_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(journal);
  std::vector<fs::path> runs = {root / "gearbox", root / "bandit"};
  std::string a, b, gone;
  json state_a, state_b;
  {
    DecisionService first(runs, journal);
    auto post = [&](const std::string& path, const std::string& body, int expect) {
      const ServiceReply r = first.handle("POST", path, body);
      EXPECT_EQ(r.status, expect) << r.body;
      return json::parse(r.body);
    };
    a = post("/v1/sessions", R"({"policy": "gearbox"})", 201)["session"];
    b = post("/v1/sessions", R"({"policy": "bandit"})", 201)["session"];
    gone = post("/v1/sessions", R"({"policy": "bandit"})", 201)["session"];
    post("/v1/sessions/" + a + "/actions", R"({"agent": "human", "action": "start:housing"})", 200);
    post("/v1/sessions/" + a + "/actions", R"({"agent": "human", "action": "wait"})", 409);  // refused: not journaled
    post("/v1/sessions/" + b + "/actions", R"({"agent": "human", "action": "W"})", 200);      // pending
    EXPECT_EQ(first.handle("DELETE", "/v1/sessions/" + gone, "").status, 200);
    state_a = json::parse(first.handle("GET", "/v1/sessions/" + a, "").body);
    state_b = json::parse(first.handle("GET", "/v1/sessions/" + b, "").body);
  }
  {
    DecisionService again(runs, journal);
    EXPECT_EQ(again.restored(), 2u);
    EXPECT_TRUE(again.journal_damage().empty()) << again.journal_damage();
    EXPECT_EQ(json::parse(again.handle("GET", "/v1/sessions/" + a, "").body), state_a);
    EXPECT_EQ(json::parse(again.handle("GET", "/v1/sessions/" + b, "").body), state_b);
    EXPECT_EQ(again.handle("GET", "/v1/sessions/" + gone, "").status, 404);
    // The robot's report completes the pending grid step.
    EXPECT_EQ(json::parse(again.handle("POST", "/v1/sessions/" + b + "/actions", R"({"agent": "robot", "action": "W"})").body)
                  ["state"]["step"], 1);
  }
  // A write cut short at the end of the journal.
  { std::ofstream(journal / "journal.jsonl", std::ios::app) << R"({"op": "action", "session": ")"; }
  {
    DecisionService damaged(runs, journal);
    EXPECT_EQ(damaged.restored(), 2u);
    EXPECT_NE(damaged.journal_damage().find("does not end"), std::string::npos) << damaged.journal_damage();
    EXPECT_EQ(json::parse(damaged.handle("GET", "/v1/sessions/" + b, "").body)["state"]["step"], 1);
    EXPECT_EQ(damaged.handle("POST", "/v1/sessions", R"({"policy": "bandit"})").status, 201);
  }
  DecisionService clean(runs, journal);
  EXPECT_TRUE(clean.journal_damage().empty()) << clean.journal_damage();
  EXPECT_EQ(clean.restored(), 3u);
}

TEST_F(Serve, OverHttpWithLimitsAndAToken) {
  HttpOptions o;
  o.port = 0;
  o.token = "s3cret";
  o.max_body = 1000;
  HttpServer server(*service, o);
  const int port = server.bind();
  std::thread t([&] { server.serve(); });
  httplib::Client client("127.0.0.1", port);
  EXPECT_EQ(client.Get("/healthz")->status, 401);
  const httplib::Headers auth = {{"Authorization", "Bearer s3cret"}};
  const auto ok = client.Get("/healthz", auth);
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(json::parse(ok->body)["status"], "ok");
  const auto big = client.Post("/v1/sessions", auth, std::string(5000, ' '), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  const auto created = client.Post("/v1/sessions", auth, R"({"policy": "gearbox"})", "application/json");
  ASSERT_TRUE(created);
  EXPECT_EQ(created->status, 201);
  // Thousands of malformed bodies, and the server still answers.
  SplitMix64 rng(5);
  for (int i = 0; i < 2000; ++i) {
    std::string body(1 + rng.below(60), ' ');
    for (char& c : body) c = static_cast<char>(rng.below(256));
    const auto r = client.Post("/v1/sessions", auth, body, "application/json");
    ASSERT_TRUE(r);
    ASSERT_TRUE(r->status == 400 || r->status == 404) << r->status;
  }
  EXPECT_EQ(client.Get("/healthz", auth)->status, 200);
  server.stop();
  t.join();
}

}  // namespace
}  // namespace rarl
