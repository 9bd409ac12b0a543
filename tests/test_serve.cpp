// The decision service: every route and error status through DecisionService::handle, an
// assembly episode played through the service equal to the same episode played in the game,
// and the HTTP layer on loopback (limits, tokens).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "assembly_tasks.hpp"
#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"
#include "serve/http_server.hpp"
#include "serving.hpp"
#include "temp_folder.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

// An assembly episode played through the service: the robot plays what `next` says, the human
// what `human` chooses in a mirror of the game. Every state and `next` on the way is kept, so
// /v1/decide can be asked the same, and the game's end compared.
using Call = std::function<json(const std::string& method, const std::string& path, const std::string& body, int expect)>;
using HumanChoice = std::function<AssemblyAction(const AssemblyGame& mirror, AssemblyAction robot_now)>;
struct Played {
  int t = 0;
  bool terminated = false;
  std::vector<json> states, nexts;  // before every robot or human decision
};
Played play_assembly(const Call& call, const std::string& policy, const AssemblyTask& task, const HumanChoice& human) {
  AssemblyGame mirror(task);
  const std::string id = call("POST", "/v1/sessions", json{{"policy", policy}}.dump(), 201)["session"];
  const std::string actions = "/v1/sessions/" + id + "/actions";
  Played p;
  while (!mirror.over() && p.states.size() < 500) {
    p.states.push_back(call("GET", "/v1/sessions/" + id, "", 200)["state"]);
    p.nexts.push_back(call("GET", "/v1/sessions/" + id + "/next", "", 200));
    AssemblyAction r, h;
    if (mirror.decides(Agent::robot)) {
      const json& next = p.nexts.back();
      if (!next["action"].is_string()) break;
      r = parse_assembly_actions(next["action"].get<std::string>(), task, "next").front().action;
      call("POST", actions, json{{"agent", "robot"}, {"action", token_of(r, task)}}.dump(), 200);
    }
    if (mirror.decides(Agent::human)) {
      h = human(mirror, r);
      call("POST", actions, json{{"agent", "human"}, {"action", token_of(h, task)}}.dump(), 200);
    }
    mirror.step(r, h);
  }
  const json end = call("GET", "/v1/sessions/" + id, "", 200)["state"];
  EXPECT_EQ(end["t"], mirror.state().t);
  p.t = mirror.state().t;
  p.terminated = end["terminated"];
  return p;
}

HumanChoice scripted(const std::string& spec, const AssemblyTask& task, uint64_t seed) {
  auto h = std::shared_ptr<ScriptedHuman>(make_scripted_human(spec, task));
  auto rng = std::make_shared<SplitMix64>(seed);
  return [h, rng](const AssemblyGame& g, AssemblyAction robot_now) {
    return h->act({g.layout(), g.state(), g.view(), g.mask(Agent::human), robot_now}, *rng);
  };
}

using testing::Serving;

// Three trained runs, shared by the tests of this file: a gearbox robot, a bandit robot (grid) and
// a robot of a task where every robot is bounded.
class Serve : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root = testing::temp_root() / "rarl_serve";
    fs::remove_all(root);
    TrainConfig c;
    c.num_games = 16;
    c.rollout_steps = 32;
    c.total_steps = 4096;
    Trainer(c, testing::file_of(testing::assembly_from(testing::kGearboxAssembly)), root / "gearbox").run();
    Trainer(c, testing::file_of(testing::task_from(testing::kBandit)), root / "bandit").run();
    Trainer(c, testing::file_of(testing::assembly_from(kLine)), root / "line").run();
  }
  void SetUp() override {
    service = std::make_unique<DecisionService>(std::vector<fs::path>{root / "gearbox", root / "bandit", root / "line"});
  }

  // Every operation is the human's to do too, there is no delay budget and the robot cannot
  // hold: the human keeps working, so every robot, trained or not, has a finite worst case.
  static constexpr const char* kLine = R"(
kind: assembly
name: line
operations:
  - {id: a, robot: 2, human: 3}
  - {id: b, after: [a], robot: 3, human: 2}
  - {id: c, robot: 2, human: 2}
  - {id: d, after: [b, c], robot: 1, human: 2, rework: 1}
human: {mistakes: 1, delay: 0}
rules: {turns: alternating, robot_hold: false}
)";

  Call caller() {
    return [this](const std::string& method, const std::string& path, const std::string& body, int expect) {
      return call(method, path, body, expect);
    };
  }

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
  ASSERT_EQ(p.size(), 3u);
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
  call("POST", actions, R"({"agent": "human", "action": "start:housing "})", 400);  // one action, no spaces
  call("POST", actions, R"({"agent": "human", "action": ""})", 400);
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
// human ends where the same two end in the game itself, and `next` is the learner's greedy
// action at every robot decision.
TEST_F(Serve, AnAssemblyEpisodeThroughTheServiceEqualsTheGame) {
  TrainedRun run = load_trained_run(root / "gearbox");
  const Played p = play_assembly(caller(), "gearbox", assembly_task(run), scripted("cooperative", assembly_task(run), 1));
  EXPECT_TRUE(p.terminated);
  EXPECT_EQ(evaluate_assembly(run, "cooperative", 1, true, 1, 100000, "test").worst, p.t);
  // Replayed in a game with the learner deciding, every `next` is its greedy action.
  AssemblyGame mirror(assembly_task(run));
  int robot_decisions = 0;
  for (size_t i = 0; i < p.states.size(); ++i) {
    if (!mirror.decides(Agent::robot)) {
      EXPECT_TRUE(p.nexts[i]["action"].is_null());
    } else {
      ++robot_decisions;
      EXPECT_EQ(p.nexts[i]["action"],
                token_of(action_at(run.robot->greedy_action(mirror.observation(Agent::robot), mirror.mask(Agent::robot)),
                                   assembly_task(run).size()), assembly_task(run)));
    }
    AssemblyAction r = mirror.decides(Agent::robot)
                           ? parse_assembly_actions(p.nexts[i]["action"].get<std::string>(), assembly_task(run), "next").front().action
                           : AssemblyAction{};
    AssemblyAction h;
    if (mirror.decides(Agent::human)) h = scripted("cooperative", assembly_task(run), 1)(mirror, r);  // stateless: same choice
    mirror.step(r, h);
  }
  EXPECT_GT(robot_decisions, 2);
  EXPECT_EQ(mirror.state().t, p.t);
}

// /v1/decide, given the states a session went through, answers in one batch what `next`
// answered at each (a state out of the robot's turn: null with the reason).
TEST_F(Serve, DecideAnswersWhatNextAnsweredFromTheSameStates) {
  TrainedRun run = load_trained_run(root / "gearbox");
  for (const char* human : {"cooperative", "random", "sloppy"}) {
    const Played p = play_assembly(caller(), "gearbox", assembly_task(run), scripted(human, assembly_task(run), 7));
    const json d = call("POST", "/v1/decide", json{{"policy", "gearbox"}, {"states", p.states}}.dump())["decisions"];
    ASSERT_EQ(d.size(), p.states.size());
    for (size_t i = 0; i < d.size(); ++i) {
      EXPECT_EQ(d[i]["action"], p.nexts[i]["action"]) << human << " state " << i << ": " << p.states[i].dump();
      if (d[i]["action"].is_string()) {
        EXPECT_NEAR(d[i]["value"].get<double>(), p.nexts[i]["value"].get<double>(), 1e-5);
      }
    }
  }
  // The grid: random letters for the human, the robot as `next` says; its states carry the history.
  const std::string id = call("POST", "/v1/sessions", R"({"policy": "bandit"})", 201)["session"];
  SplitMix64 rng(3);
  json states = json::array();
  std::vector<json> nexts;
  for (int step = 0; step < 40; ++step) {
    const json st = call("GET", "/v1/sessions/" + id)["state"];
    states.push_back(st);
    nexts.push_back(call("GET", "/v1/sessions/" + id + "/next"));
    if (st["terminated"] || st["truncated"]) break;
    const std::string actions = "/v1/sessions/" + id + "/actions";
    if (st["agents"]["human"]["acts"])
      call("POST", actions, json{{"agent", "human"}, {"action", std::string(1, "UDLRW"[rng.below(5)])}}.dump());
    if (st["agents"]["robot"]["acts"]) call("POST", actions, json{{"agent", "robot"}, {"action", nexts.back()["action"]}}.dump());
  }
  const json d = call("POST", "/v1/decide", json{{"policy", "bandit"}, {"states", states}}.dump())["decisions"];
  ASSERT_EQ(d.size(), states.size());
  for (size_t i = 0; i < d.size(); ++i) EXPECT_EQ(d[i]["action"], nexts[i]["action"]) << states[i].dump();
  EXPECT_GT(states.size(), 3u);
}

TEST_F(Serve, DecideRefusesAStateItCannotReadAndNamesIt) {
  const json start = call("POST", "/v1/sessions", R"({"policy": "gearbox"})", 201)["state"];
  const auto refused = [&](const std::string& policy, const json& states, const std::string& says) {
    const json e = call("POST", "/v1/decide", json{{"policy", policy}, {"states", states}}.dump(), 400);
    EXPECT_NE(e["error"].get<std::string>().find(says), std::string::npos) << e["error"] << " should say " << says;
  };
  const auto changed = [&](const std::function<void(json&)>& f) {
    json s = start;
    f(s);
    return json::array({start, s});
  };
  refused("gearbox", json::object(), "expected an array");
  refused("gearbox", json::array({5}), "states[0]");
  refused("gearbox", changed([](json& s) { s["kind"] = "grid"; }), "states[1].kind");
  refused("gearbox", changed([](json& s) { s.erase("operations"); }), "\"operations\"");
  refused("gearbox", changed([](json& s) { s["operations"][0]["id"] = "bolt"; }), "no operation 'bolt'");
  refused("gearbox", changed([](json& s) { s["operations"][1]["id"] = "housing"; }), "given twice");
  refused("gearbox", changed([](json& s) { s["operations"][0]["status"] = "broken"; }), "states[1].operations[0].status");
  refused("gearbox", changed([](json& s) { s["mistakes_left"] = 1.5; }), "integer");
  refused("gearbox", changed([](json& s) { s["delay_left"] = json::parse("123456789012345678901"); }), "delay_left");
  refused("gearbox", changed([](json& s) { s["operations"][0]["status"] = "active"; }), "no agent works on it");
  refused("gearbox", changed([](json& s) { s["agents"]["human"] = {{"work", "start"}, {"operation", "housing"}, {"remaining", 3}}; }),
          "while it is todo");
  refused("gearbox", changed([](json& s) {
            s["operations"][0]["status"] = "active";
            s["agents"]["human"] = {{"work", "start"}, {"operation", "housing"}, {"remaining", 99}};
          }),
          "remaining");
  refused("gearbox", changed([](json& s) {
            s["operations"][2]["status"] = "active";
            s["agents"]["human"] = {{"work", "start"}, {"operation", "shaft"}, {"remaining", 1}};
          }),
          "cannot do 'shaft'");
  refused("bandit", json::array({{{"history", {{"robot", "RX"}}}}}), "character 2 is 'X'");
  refused("bandit", json::array({{{"history", "RR"}}}), "states[0].history");
  call("POST", "/v1/decide", R"({"policy": "nope", "states": []})", 404);
  call("POST", "/v1/decide", R"({"policy": "gearbox"})", 400);
  EXPECT_EQ(call("POST", "/v1/decide", R"({"policy": "gearbox", "states": []})")["decisions"], json::array());
  // A state the rules can reach but in which the robot does not decide: null and why.
  const json d = call("POST", "/v1/decide", json{{"policy", "gearbox"}, {"states", {start}}}.dump())["decisions"];
  EXPECT_TRUE(d[0]["action"].is_null());
  EXPECT_NE(d[0]["why"].get<std::string>().find("human's turn"), std::string::npos);
}

// The bound `next` gives is the exact worst case of the served robot from the live state: it
// starts at the T_worst `rarl eval --certify` reports, the worst human keeps it (finish_by does
// not move and the episode ends there), and no other human ends later than any bound given.
TEST_F(Serve, TheBoundInNextHoldsAgainstEveryHuman) {
  TrainedRun run = load_trained_run(root / "line");
  const WorstCase worst = learned_worst_case(run, assembly_task(run).human, 1'000'000);
  ASSERT_TRUE(worst.value) << worst.why_not;
  const json policies = call("GET", "/v1/policies")["policies"];
  EXPECT_EQ(policies[2]["name"], "line");
  EXPECT_EQ(policies[2]["worst_case"]["makespan"], *worst.value);

  const ObservedPolicy robot = learned_policy(*run.robot);
  SolveRequest r;
  r.objective = Objective::worst_case;
  r.budget = assembly_task(run).human;
  r.policy = &robot;
  ExactSolver solver(assembly_task(run), r);
  const auto worst_human = [&](const AssemblyGame& g, AssemblyAction robot_now) { return solver.best_human(g, robot_now); };
  const Played against_worst = play_assembly(caller(), "line", assembly_task(run), worst_human);
  ASSERT_TRUE(against_worst.terminated);
  EXPECT_EQ(against_worst.t, *worst.value);
  for (const json& n : against_worst.nexts) EXPECT_EQ(n["bound"]["finish_by"], *worst.value) << n.dump();

  for (const char* human : {"cooperative", "random", "sloppy", "slow"})
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const Played p = play_assembly(caller(), "line", assembly_task(run), scripted(human, assembly_task(run), seed));
      ASSERT_TRUE(p.terminated);
      int last = INT_MAX;
      for (const json& n : p.nexts) {
        ASSERT_TRUE(n["bound"]["finish_by"].is_number()) << n.dump();
        const int b = n["bound"]["finish_by"];
        EXPECT_LE(b, last) << human << ": a bound never grows";
        EXPECT_GE(b, p.t) << human;
        last = b;
      }
    }
  // Without bounds (--max-states 0) next says why.
  ServiceOptions no_bounds;
  no_bounds.runs.max_states = 0;
  DecisionService plain({root / "line"}, no_bounds);
  const json s = json::parse(plain.handle("POST", "/v1/sessions", R"({"policy": "line"})").body);
  EXPECT_NE(s["next"]["bound"]["why"].get<std::string>().find("off"), std::string::npos) << s.dump();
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
    DecisionService first(runs, {journal});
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
    DecisionService again(runs, {journal});
    EXPECT_EQ(again.restored(), 2u);
    EXPECT_EQ(again.journal_stats().torn_bytes, 0u);
    EXPECT_EQ(json::parse(again.handle("GET", "/v1/sessions/" + a, "").body), state_a);
    EXPECT_EQ(json::parse(again.handle("GET", "/v1/sessions/" + b, "").body), state_b);
    EXPECT_EQ(again.handle("GET", "/v1/sessions/" + gone, "").status, 404);
    // The robot's report completes the pending grid step.
    EXPECT_EQ(json::parse(again.handle("POST", "/v1/sessions/" + b + "/actions", R"({"agent": "robot", "action": "W"})").body)
                  ["state"]["step"], 1);
  }
  // A write cut short at the end of the journal.
  const std::string torn = R"({"op": "action", "session": ")";
  { std::ofstream(journal / "journal.jsonl", std::ios::app) << torn; }
  {
    DecisionService damaged(runs, {journal});
    EXPECT_EQ(damaged.restored(), 2u);
    EXPECT_EQ(damaged.journal_stats().torn_bytes, torn.size());
    EXPECT_EQ(json::parse(damaged.handle("GET", "/v1/sessions/" + b, "").body)["state"]["step"], 1);
    EXPECT_EQ(damaged.handle("POST", "/v1/sessions", R"({"policy": "bandit"})").status, 201);
  }
  DecisionService clean(runs, {journal});
  EXPECT_EQ(clean.journal_stats().torn_bytes, 0u);
  EXPECT_EQ(clean.restored(), 3u);
  // Started without a run its sessions use, the service refuses to start, naming the run, and
  // the journal keeps every byte (the reported failure: a restart with one run fewer cut it).
  const std::string bytes = [&] {
    std::ifstream in(journal / "journal.jsonl");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  try {
    DecisionService fewer({root / "gearbox"}, {journal});
    ADD_FAILURE() << "started without the bandit run";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("'bandit', which is not served"), std::string::npos) << e.problem();
  }
  std::ifstream in(journal / "journal.jsonl");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), bytes);
}

// --task: a graph policy trained on a two-operation product serves the gearbox, an episode
// through the service ending as in the game; the journal records the product of each session,
// so a restart on another product (its own task here) refuses to start, naming it, with every
// byte kept; the same product again brings the session back. An MLP cannot serve another size.
TEST_F(Serve, AGraphPolicyServesAnotherProductAndTheJournalKeepsWhichOne) {
  TrainConfig c;
  c.num_games = 8;
  c.rollout_steps = 32;
  c.total_steps = 1024;
  c.network = "graph";
  const fs::path run = root / "pair-graph";
  Trainer(c, testing::file_of(testing::assembly_from(testing::kRobotThenHuman)), run).run();
  const AssemblyTask gearbox = testing::assembly_from(testing::kGearboxAssembly);
  ServiceOptions on_gearbox;
  on_gearbox.journal_dir = root / ("journal_product_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(on_gearbox.journal_dir);
  on_gearbox.product = std::make_shared<const TaskFile>(testing::file_of(gearbox));
  std::string id;
  {
    DecisionService s({run}, on_gearbox);
    const json policies = json::parse(s.policies_json());
    ASSERT_EQ(policies.size(), 1u);
    EXPECT_EQ(policies[0]["task"], gearbox.name);
    EXPECT_EQ(policies[0]["product"].get<std::string>().rfind(gearbox.name + "#", 0), 0u) << policies[0];
    const Call call = [&](const std::string& method, const std::string& path, const std::string& body, int expect) {
      const ServiceReply r = s.handle(method, path, body);
      EXPECT_EQ(r.status, expect) << method << " " << path << " " << body << " -> " << r.body;
      return json::parse(r.body);
    };
    const Played p = play_assembly(call, "pair-graph", gearbox, scripted("cooperative", gearbox, 1));
    EXPECT_TRUE(p.terminated);
    id = call("POST", "/v1/sessions", R"({"policy": "pair-graph"})", 201)["session"];
    call("POST", "/v1/sessions/" + id + "/actions", R"({"agent": "human", "action": "start:housing"})", 200);
  }
  const auto journal_bytes = [&] {
    std::string all;
    for (const auto& f : fs::directory_iterator(on_gearbox.journal_dir)) {
      std::ifstream in(f.path());
      all += f.path().filename().string() + ":" + std::string(std::istreambuf_iterator<char>(in), {});
    }
    return all;
  };
  const std::string before = journal_bytes();
  ServiceOptions own = on_gearbox;
  own.product = nullptr;
  try {
    DecisionService s({run}, own);
    ADD_FAILURE() << "replayed gearbox moves on the run's own task";
  } catch (const InputError& e) {
    EXPECT_NE(e.problem().find("opened on the product " + gearbox.name + "#"), std::string::npos) << e.problem();
  }
  EXPECT_EQ(journal_bytes(), before);
  DecisionService again({run}, on_gearbox);
  EXPECT_EQ(again.restored(), 2u);
  EXPECT_EQ(again.handle("GET", "/v1/sessions/" + id, "").status, 200);
  ServiceOptions mlp_on_line;
  mlp_on_line.product = std::make_shared<const TaskFile>(testing::file_of(testing::assembly_from(kLine)));
  EXPECT_THROW(DecisionService({root / "gearbox"}, mlp_on_line), InputError);
}

// A change the disk refuses (here: the file size limit, which fails a write as a full disk does)
// is 503 and changes nothing in memory: the same request succeeds once the disk takes writes,
// where a change applied before its record would answer 409 "already acted". A restart has
// every acknowledged change, and the refused ones are not there.
TEST_F(Serve, AChangeTheDiskRefusesIs503AndChangesNothing) {
  const fs::path journal = root / "journal_full";
  fs::remove_all(journal);
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  const auto previous = signal(SIGXFSZ, SIG_IGN);
  std::string a;
  json acknowledged;
  {
    DecisionService first({root / "bandit"}, {journal});
    a = json::parse(first.handle("POST", "/v1/sessions", R"({"policy": "bandit"})").body)["session"];
    const std::string actions = "/v1/sessions/" + a + "/actions";
    const json before = json::parse(first.handle("GET", "/v1/sessions/" + a, "").body);
    rlimit tight = old;
    tight.rlim_cur = fs::file_size(journal / "journal.jsonl") + 5;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &tight), 0);
    const ServiceReply refused = first.handle("POST", actions, R"({"agent": "human", "action": "W"})");
    const ServiceReply create = first.handle("POST", "/v1/sessions", R"({"policy": "bandit"})");
    const ServiceReply remove = first.handle("DELETE", "/v1/sessions/" + a, "");
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
    EXPECT_EQ(refused.status, 503) << refused.body;
    EXPECT_NE(refused.body.find("nothing was changed"), std::string::npos) << refused.body;
    EXPECT_EQ(create.status, 503);
    EXPECT_EQ(remove.status, 503);
    EXPECT_EQ(first.sessions(), 1u);
    EXPECT_EQ(json::parse(first.handle("GET", "/v1/sessions/" + a, "").body), before);
    EXPECT_EQ(first.handle("POST", actions, R"({"agent": "human", "action": "W"})").status, 200);
    acknowledged = json::parse(first.handle("GET", "/v1/sessions/" + a, "").body);
  }
  signal(SIGXFSZ, previous);
  DecisionService again({root / "bandit"}, {journal});
  EXPECT_EQ(again.sessions(), 1u);
  EXPECT_EQ(json::parse(again.handle("GET", "/v1/sessions/" + a, "").body), acknowledged);
}

// Sessions are capped (429 when full, room again once one is closed) and idle ones expire; both
// settings and the expiries are in /metrics.
TEST_F(Serve, SessionsAreCappedAndIdleOnesExpire) {
  ServiceOptions o;
  o.max_sessions = 3;
  o.session_idle_seconds = 0.3;
  DecisionService capped({root / "bandit"}, o);
  const auto open = [&] { return capped.handle("POST", "/v1/sessions", R"({"policy": "bandit"})"); };
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) ids.push_back(json::parse(open().body)["session"]);
  const ServiceReply full = open();
  EXPECT_EQ(full.status, 429) << full.body;
  EXPECT_EQ(capped.handle("DELETE", "/v1/sessions/" + ids[2], "").status, 200);
  ids[2] = json::parse(open().body)["session"];
  // ids[0] is used every 50 ms; the others are left alone and expire.
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(capped.handle("GET", "/v1/sessions/" + ids[0], "").status, 200);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(capped.handle("GET", "/v1/sessions/" + ids[1], "").status, 404);
  EXPECT_EQ(capped.handle("GET", "/v1/sessions/" + ids[2], "").status, 404);
  EXPECT_EQ(capped.sessions(), 1u);
  const std::string m = capped.handle("GET", "/metrics", "").body;
  EXPECT_NE(m.find("rarl_sessions_limit 3\n"), std::string::npos) << m;
  EXPECT_NE(m.find("rarl_session_idle_limit_seconds 0.3\n"), std::string::npos) << m;
  EXPECT_NE(m.find("rarl_sessions_expired_total 2\n"), std::string::npos) << m;
  EXPECT_EQ(open().status, 201);
}

// A /v1/decide past its cap is 413 with the cap named; at the cap it is served.
TEST_F(Serve, ADecidePastItsCapIs413) {
  ServiceOptions o;
  o.max_decide_states = 4;
  DecisionService capped({root / "bandit"}, o);
  const json state = json::parse(capped.handle("POST", "/v1/sessions", R"({"policy": "bandit"})").body)["state"];
  json body = {{"policy", "bandit"}, {"states", json::array({state, state, state, state})}};
  EXPECT_EQ(capped.handle("POST", "/v1/decide", body.dump()).status, 200);
  body["states"].push_back(state);
  const ServiceReply r = capped.handle("POST", "/v1/decide", body.dump());
  EXPECT_EQ(r.status, 413);
  EXPECT_NE(r.body.find("at most 4"), std::string::npos) << r.body;
}

// A session belongs to the token that opened it: to another it does not exist (404, as an id
// never given), and ids are 128 bits, none seen twice.
TEST_F(Serve, ASessionBelongsToItsTokenAndIdsAre128Bits) {
  const ServiceReply r = service->handle("POST", "/v1/sessions", R"({"policy": "bandit"})", "cell1");
  ASSERT_EQ(r.status, 201);
  const std::string id = json::parse(r.body)["session"];
  EXPECT_EQ(service->handle("GET", "/v1/sessions/" + id, "", "cell1").status, 200);
  EXPECT_EQ(service->handle("GET", "/v1/sessions/" + id, "", "cell2").status, 404);
  EXPECT_EQ(service->handle("DELETE", "/v1/sessions/" + id, "", "cell2").status, 404);
  EXPECT_EQ(service->handle("POST", "/v1/sessions/" + id + "/actions", R"({"agent": "human", "action": "W"})", "cell2").status, 404);
  EXPECT_EQ(service->handle("GET", "/v1/sessions/" + id, "").status, 404);
  std::set<std::string> ids;
  for (int i = 0; i < 200; ++i) {
    const std::string next = json::parse(service->handle("POST", "/v1/sessions", R"({"policy": "bandit"})").body)["session"];
    EXPECT_EQ(next.size(), 32u) << next;
    EXPECT_EQ(next.find_first_not_of("0123456789abcdef"), std::string::npos) << next;
    ids.insert(next);
  }
  EXPECT_EQ(ids.size(), 200u);
}

// /healthz and another session's requests do not wait behind a large /v1/decide: sent while it
// is being served, they are answered before it is.
TEST_F(Serve, HealthAndOtherSessionsDoNotWaitBehindADecide) {
  HttpOptions o;
  o.max_body = 64 << 20;
  Serving serving(*service, o);
  httplib::Client setup("127.0.0.1", serving.port);
  const json created = json::parse(setup.Post("/v1/sessions", R"({"policy": "gearbox"})", "application/json")->body);
  const std::string other = json::parse(setup.Post("/v1/sessions", R"({"policy": "bandit"})", "application/json")->body)["session"];
  json states = json::array();
  for (int i = 0; i < 10000; ++i) states.push_back(created["state"]);
  const std::string body = json{{"policy", "gearbox"}, {"states", states}}.dump();
  std::atomic<int64_t> decided_at{0};
  std::thread big([&] {
    httplib::Client client("127.0.0.1", serving.port);
    client.set_read_timeout(60, 0);
    const auto r = client.Post("/v1/decide", body, "application/json");
    EXPECT_TRUE(r && r->status == 200);
    decided_at = Clock::now().time_since_epoch().count();
  });
  // Until the decide is answered: /healthz and the other session, each answered before it.
  httplib::Client client("127.0.0.1", serving.port);
  int answered_first = 0;
  while (decided_at == 0) {
    const auto h = client.Get("/healthz");
    const auto s = client.Get("/v1/sessions/" + other);
    ASSERT_TRUE(h && s);
    EXPECT_EQ(h->status, 200);
    EXPECT_EQ(s->status, 200);
    if (decided_at == 0) ++answered_first;
  }
  big.join();
  EXPECT_GT(answered_first, 2);
}

TEST_F(Serve, OverHttpWithLimitsAndAToken) {
  HttpOptions o;
  o.tokens = {{"cell", "s3cret"}};
  o.max_body = 1000;
  Serving serving(*service, o);
  httplib::Client client("127.0.0.1", serving.port);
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
}

// Thousands of malformed requests — random bytes, wrong types, deep nesting, huge numbers,
// invalid UTF-8 in bodies and paths — each answered with a JSON error, and the server still
// answers /healthz afterwards.
TEST_F(Serve, MalformedRequestsAreRefusedAndTheServerGoesOn) {
  Serving serving(*service, {});
  const int port = serving.port;
  httplib::Client client("127.0.0.1", port);
  const std::string id = json::parse(client.Post("/v1/sessions", R"({"policy": "gearbox"})", "application/json")->body)["session"];
  const std::vector<std::string> paths = {"/v1/sessions", "/v1/decide", "/v1/sessions/" + id + "/actions"};
  std::vector<std::string> bodies = {
      "", "null", "[]", "\"policy\"", R"({"policy": null})", R"({"policy": ["gearbox"]})", R"({"policy": {"a": 1}})",
      R"({"policy": 1e999999})", R"({"policy": 123456789012345678901234567890})", R"({"policy": -0.0})",
      R"({"policy": "gearbox", "states": [{"t": 1e400}]})", R"({"policy": "gearbox", "states": "all"})",
      R"({"policy": "gearbox", "states": [{"mistakes_left": -1, "delay_left": 99999999999}]})",
      R"({"policy": "bandit", "states": [{"history": {"robot": 5}}]})", R"({"agent": "robot", "action": ["wait"]})",
      R"({"agent": 0, "action": "wait"})", R"({"agent": "human", "action": "start:)" "\xff\xfe" R"("})",
      "{\"policy\": \"\xc3\x28\"}", "{\"policy\": \"\\ud800\"}", std::string("{\"policy\": \"a\0b\"}", 17),
      std::string(100000, '[') + std::string(100000, ']'), std::string(100000, '{'), "{\"a\":" + std::string(50000, '[')};
  SplitMix64 rng(5);
  for (int i = 0; i < 2000; ++i) {
    std::string body(1 + rng.below(60), ' ');
    for (char& c : body) c = static_cast<char>(rng.below(256));
    bodies.push_back(body);
  }
  int answered = 0;
  for (const std::string& body : bodies)
    for (const std::string& path : paths) {
      const auto r = client.Post(path, body, "application/json");
      ASSERT_TRUE(r) << body.substr(0, 80);
      // (201: a body that, for all its oddities, names a policy.)
      ASSERT_TRUE(r->status == 201 || r->status == 400 || r->status == 404 || r->status == 409)
          << r->status << " " << body.substr(0, 80);
      EXPECT_TRUE(r->status == 201 || json::parse(r->body).contains("error")) << r->body;
      ++answered;
    }
  for (const char* path : {"/v1/sessions/\xff\xfe", "/v1/sessions/%ff/next", "/\xc3\x28", "/v1/policies/../../etc"}) {
    const auto r = client.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_TRUE(json::accept(r->body)) << r->body;
  }
  EXPECT_GT(answered, 6000);
  EXPECT_EQ(client.Get("/healthz")->status, 200);
}

// Clients at once over HTTP, each with its own session and connection: every episode ends as
// the same episode played alone ends; /metrics counts every request.
TEST_F(Serve, ManyClientsAtOnceEachGetTheirOwnEpisode) {
  Serving serving(*service, {});
  const int port = serving.port;
  const AssemblyTask task = assembly_task(load_trained_run(root / "gearbox"));
  const auto over_http = [](httplib::Client& client) -> Call {
    return [&client](const std::string& method, const std::string& path, const std::string& body, int expect) {
      const auto r = method == "GET" ? client.Get(path) : client.Post(path, body, "application/json");
      if (!r) {
        ADD_FAILURE() << method << " " << path << ": no answer";
        return json::object();
      }
      EXPECT_EQ(r->status, expect) << method << " " << path << " " << r->body;
      return json::parse(r->body);
    };
  };
  httplib::Client alone_client("127.0.0.1", port);
  const Played alone = play_assembly(over_http(alone_client), "gearbox", task, scripted("random", task, 11));
  constexpr int kClients = 8;
  std::vector<Played> played(kClients);
  std::vector<std::thread> clients;
  for (int i = 0; i < kClients; ++i)
    clients.emplace_back([&, i] {
      httplib::Client client("127.0.0.1", port);
      played[i] = play_assembly(over_http(client), "gearbox", task, scripted("random", task, 11));
    });
  for (auto& c : clients) c.join();
  for (const Played& p : played) {
    EXPECT_EQ(p.t, alone.t);
    EXPECT_EQ(p.states, alone.states);
  }
  EXPECT_EQ(service->sessions(), kClients + 1u);
  const auto metrics = alone_client.Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(metrics->get_header_value("Content-Type").rfind("text/plain", 0), 0u);
  const std::string m = metrics->body;
  EXPECT_NE(m.find(fmt::format("rarl_requests_total{{route=\"/v1/sessions\",status=\"201\"}} {}", kClients + 1)), std::string::npos) << m;
  EXPECT_NE(m.find(fmt::format("rarl_sessions {}", kClients + 1)), std::string::npos) << m;
  const size_t gets = (kClients + 1) * alone.states.size();
  EXPECT_NE(m.find(fmt::format("rarl_request_duration_seconds_count{{route=\"/v1/sessions/{{id}}/next\"}} {}", gets)),
            std::string::npos) << m;
  EXPECT_NE(m.find("rarl_errors_total{kind=\"server\"} 0"), std::string::npos) << m;
}

}  // namespace
}  // namespace rarl
