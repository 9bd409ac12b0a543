// `rarl serve` as a user runs it, through real HTTP on loopback: a grid episode played through
// the service is the episode `rarl rollout` and `rarl eval` play; SIGTERM stops it cleanly;
// SIGKILL, at any moment of a load, loses nothing that was answered; a journal whose run is
// missing refuses the start and is kept; the token file's first line is the token.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <httplib.h>

#include "assembly_tasks.hpp"
#include "cli_runner.hpp"
#include "util/random.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::run_rarl;

// `rarl serve ARGS` in the background: its pid and the URL it printed.
std::pair<pid_t, std::string> start_serving(const fs::path& dir, const std::vector<std::string>& args) {
  const fs::path out = dir / "serve.out";
  std::vector<std::string> all = {"serve"};
  all.insert(all.end(), args.begin(), args.end());
  const pid_t pid = testing::spawn_rarl(all, out.string());
  std::string url;
  for (int i = 0; i < 200 && url.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream in(out);
    std::getline(in, url);
  }
  return {pid, url};
}

int stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

json post(httplib::Client& client, const std::string& path, const json& body, int expect = 200) {
  const auto r = client.Post(path, body.dump(), "application/json");
  if (!r) {
    ADD_FAILURE() << path << ": no answer";
    return json::object();
  }
  EXPECT_EQ(r->status, expect) << path << " " << body.dump() << " -> " << r->body;
  return json::parse(r->body);
}

json get(httplib::Client& client, const std::string& path) {
  const auto r = client.Get(path);
  if (!r) {
    ADD_FAILURE() << path << ": no answer";
    return json::object();
  }
  EXPECT_EQ(r->status, 200) << path << " -> " << r->body;
  return json::parse(r->body);
}

// The robot plays what `next` says, the human a script (then waits, as eval's scripted human
// does): the records are those `rarl rollout` prints for the letters played, and the returns and
// length those `rarl eval` reports for the robot against that scripted human.
TEST(ServeCli, AGridEpisodeThroughTheServiceIsTheOneRolloutAndEvalPlay) {
  const fs::path dir = testing::fresh_dir("rarl_servecli_grid");
  const std::string run = (dir / "workcell").string();
  ASSERT_EQ(run_rarl({"train", "--out", run, "--set", "train.total_steps=8192", "--set", "train.num_games=16", "--set",
                      "train.rollout_steps=32"}).exit_code, 0);
  auto [pid, url] = start_serving(dir, {run, "--port", "0"});
  ASSERT_FALSE(url.empty());
  httplib::Client client(url);
  const std::string script = "DRRDDDLLUWRR";
  const std::string id = post(client, "/v1/sessions", {{"policy", "workcell"}}, 201)["session"];
  const std::string actions = "/v1/sessions/" + id + "/actions";
  std::string played[2];  // robot, human
  std::vector<json> records;
  double returns[2] = {0, 0};
  int steps = 0;
  for (; steps < 1000; ++steps) {
    const json state = get(client, "/v1/sessions/" + id)["state"];
    if (state["terminated"] || state["truncated"]) break;
    json reply;
    if (state["agents"]["human"]["acts"]) {
      const std::string h(1, played[1].size() < script.size() ? script[played[1].size()] : 'W');
      played[1] += h;
      reply = post(client, actions, {{"agent", "human"}, {"action", h}});
    }
    if (state["agents"]["robot"]["acts"]) {
      const std::string r = get(client, "/v1/sessions/" + id + "/next")["action"];
      played[0] += r;
      reply = post(client, actions, {{"agent", "robot"}, {"action", r}});
    }
    ASSERT_TRUE(reply.contains("records")) << reply.dump();
    for (const json& rec : reply["records"]) {
      records.push_back(rec);
      returns[rec["agent"] == "robot" ? 0 : 1] += rec["reward"].get<double>();
    }
  }
  EXPECT_EQ(stop(pid), 0);
  ASSERT_GT(records.size(), 10u);

  const auto rollout = run_rarl({"rollout", "--mode", "multi", "--robot", played[0], "--human", played[1]});
  ASSERT_EQ(rollout.exit_code, 0) << rollout.err;
  std::vector<json> lines = rollout.json_lines();
  ASSERT_EQ(lines.size(), records.size() + 1);  // and the summary
  for (size_t i = 0; i < records.size(); ++i) {
    const json& want = lines[i];
    const json& got = records[i];
    EXPECT_EQ(got["step"], want["step"]) << i;
    EXPECT_EQ(got["agent"], want["agent"]) << i;
    EXPECT_EQ(got["action"], want["action"]) << i;
    EXPECT_EQ(got["to"], want["state"]) << i;
    EXPECT_EQ(got["events"], want["events"]) << i;
    EXPECT_EQ(got["reward"], want["reward"]) << i;
  }
  EXPECT_EQ(lines.back()["steps"], steps);
  EXPECT_DOUBLE_EQ(lines.back()["returns"]["robot"].get<double>(), returns[0]);

  const auto eval = run_rarl({"eval", run, "--greedy", "--human", "scripted:" + script, "--episodes", "1", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const json e = json::parse(eval.out);
  EXPECT_DOUBLE_EQ(e["robot"]["mean_return"].get<double>(), returns[0]);
  EXPECT_DOUBLE_EQ(e["human"]["mean_return"].get<double>(), returns[1]);
  EXPECT_EQ(e["robot"]["mean_length"], steps);
}

// `rarl serve` as a user starts it: it prints its URL, answers, and SIGTERM stops it with exit
// code 0; killed with SIGKILL and started again on its journal it has the session back; a folder
// that is not a run is exit code 2.
TEST(ServeCli, ServeAnswersStopsOnSigtermAndComesBackFromItsJournal) {
  const fs::path dir = testing::fresh_dir("rarl_servecli_journal");
  const std::string task = (dir / "pair.yaml").string(), run = (dir / "pair").string();
  std::ofstream(task) << testing::kRobotThenHuman;
  ASSERT_EQ(run_rarl({"train", "--task", task, "--out", run, "--set", "train.total_steps=2048", "--set", "train.num_games=16",
                      "--set", "train.rollout_steps=32"}).exit_code, 0);
  const std::string journal = (dir / "journal").string();
  auto [pid, url] = start_serving(dir, {run, "--port", "0", "--journal", journal});
  ASSERT_EQ(url.rfind("http://127.0.0.1:", 0), 0u) << url;
  std::string id, before;
  {
    httplib::Client client(url);
    const auto health = client.Get("/healthz");
    ASSERT_TRUE(health);
    EXPECT_EQ(health->status, 200);
    const auto created = client.Post("/v1/sessions", R"({"policy": "pair"})", "application/json");
    ASSERT_TRUE(created);
    EXPECT_EQ(created->status, 201);
    const auto session = nlohmann::json::parse(created->body);
    EXPECT_TRUE(session["next"]["action"].is_null());  // at t = 0 the human decides first
    id = session["session"];
    // The human has nothing it can do yet (b waits for a): it waits; then the robot starts a.
    const auto acted = client.Post("/v1/sessions/" + id + "/actions", R"({"agent": "human", "action": "wait"})", "application/json");
    ASSERT_TRUE(acted);
    EXPECT_EQ(acted->status, 200) << acted->body;
    EXPECT_EQ(nlohmann::json::parse(acted->body)["next"]["action"], "start:a");
    const auto robot = client.Post("/v1/sessions/" + id + "/actions", R"({"agent": "robot", "action": "start:a"})", "application/json");
    ASSERT_TRUE(robot);
    EXPECT_EQ(robot->status, 200);
    before = client.Get("/v1/sessions/" + id)->body;
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  auto [again, url2] = start_serving(dir, {run, "--port", "0", "--journal", journal});
  ASSERT_FALSE(url2.empty());
  {
    httplib::Client client(url2);
    const auto after = client.Get("/v1/sessions/" + id);
    ASSERT_TRUE(after);
    EXPECT_EQ(after->status, 200);
    EXPECT_EQ(after->body, before);
    EXPECT_NE(before.find("\"work\":\"start\""), std::string::npos) << before;  // the robot is on a
  }
  status = stop(again);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by a signal: " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(run_rarl({"serve", dir.string()}).exit_code, 2);
}

int env_or(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

// What the load's clients were told: for each session, the changes acknowledged and the state
// after the last of them; whether a change of it was in flight when the service died.
struct Told {
  uint64_t changes = 0;
  json state;
  bool in_flight = false, deleted = false, delete_in_flight = false;
};

// Eight clients play grid sessions (random letters; refused ones are not changes) as fast as
// the service answers, deleting each at its episode's end, until it is killed with SIGKILL at a
// random moment; started again on its journal (which snapshots often here), every session has
// every acknowledged change — at most one more, the one in flight — and is in the state last
// acknowledged unless it has that one more; every acknowledged delete holds. RARL_SERVE_KILLS,
// RARL_SERVE_LOAD_MS and RARL_SERVE_COMPACT make it the README's long run (20 kills, a journal
// past 50 MB, snapshots every 256 kB). Here a snapshot every 32 kB, so that the sanitizers'
// build (a hundredth of the changes a second) also restarts from snapshots.
TEST(ServeCli, KilledAtRandomMomentsOfALoadItLosesNothingAcknowledged) {
  const fs::path dir = testing::fresh_dir("rarl_servecli_kills");
  const std::string run = (dir / "workcell").string(), journal = (dir / "journal").string();
  ASSERT_EQ(run_rarl({"train", "--out", run, "--set", "train.total_steps=2048", "--set", "train.num_games=16", "--set",
                      "train.rollout_steps=32"}).exit_code, 0);
  const int kills = env_or("RARL_SERVE_KILLS", 4), load_ms = env_or("RARL_SERVE_LOAD_MS", 1500);
  const std::string compact = std::to_string(env_or("RARL_SERVE_COMPACT", 32768));
  const std::vector<std::string> args = {run, "--port", "0", "--journal", journal, "--journal-compact", compact};
  std::map<std::string, Told> told;
  std::mutex told_mutex;
  SplitMix64 rng(static_cast<uint64_t>(::testing::UnitTest::GetInstance()->random_seed()) + 7);
  std::atomic<uint64_t> acknowledged{0};
  double slowest_restart = 0;
  for (int round = 0; round <= kills; ++round) {
    const auto started = std::chrono::steady_clock::now();
    auto [pid, url] = start_serving(dir, args);
    ASSERT_FALSE(url.empty()) << "round " << round << ": the service did not start again";
    slowest_restart = std::max(slowest_restart, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    {
      // Everything told before is there.
      httplib::Client check(url);
      for (const auto& [id, t] : told) {
        const auto r = check.Get("/v1/sessions/" + id);
        ASSERT_TRUE(r);
        if (t.deleted) {
          EXPECT_EQ(r->status, 404) << id << ": an acknowledged delete was lost";
          continue;
        }
        if (r->status == 404 && t.delete_in_flight) continue;
        ASSERT_EQ(r->status, 200) << id << ": an acknowledged session was lost";
        const json got = json::parse(r->body);
        const uint64_t changes = got["changes"];
        EXPECT_TRUE(changes == t.changes || (t.in_flight && changes == t.changes + 1))
            << id << ": " << changes << " changes, " << t.changes << " acknowledged";
        if (changes == t.changes) {
          EXPECT_EQ(got["state"], t.state) << id;
        }
      }
    }
    for (auto& [id, t] : told) {  // what was in flight is settled now: it is what the service has
      if (t.deleted) continue;
      httplib::Client check(url);
      const auto r = check.Get("/v1/sessions/" + id);
      if (r && r->status == 404) t.deleted = true;
      else if (r) {
        const json j = json::parse(r->body);
        t.changes = j["changes"];
        t.state = j["state"];
      }
      t.in_flight = t.delete_in_flight = false;
    }
    if (round == kills) {
      EXPECT_EQ(stop(pid), 0);
      break;
    }
    std::atomic<bool> dead{false};
    std::vector<std::thread> clients;
    for (int c = 0; c < 8; ++c)
      clients.emplace_back([&, c] {
        httplib::Client client(url);
        SplitMix64 letters(static_cast<uint64_t>(round * 8 + c));
        std::string id;
        const auto tell = [&](const std::function<void(Told&)>& f) {
          std::lock_guard lock(told_mutex);
          f(told[id]);
        };
        while (!dead) {
          if (id.empty()) {
            const auto r = client.Post("/v1/sessions", R"({"policy": "workcell"})", "application/json");
            if (!r) break;  // killed: a create in flight is not told, and not checked
            ASSERT_EQ(r->status, 201) << r->body;
            const json j = json::parse(r->body);
            id = j["session"];
            tell([&](Told& t) { t.state = j["state"]; });
            ++acknowledged;
          }
          const json state = [&] {
            std::lock_guard lock(told_mutex);
            return told[id].state;
          }();
          if (state["terminated"] || state["truncated"]) {
            tell([](Told& t) { t.delete_in_flight = true; });
            const auto r = client.Delete("/v1/sessions/" + id);
            if (!r) break;
            ASSERT_EQ(r->status, 200) << r->body;
            tell([](Told& t) { t.deleted = true, t.delete_in_flight = false; });
            ++acknowledged;
            id.clear();
            continue;
          }
          const char* agent = state["agents"]["human"]["acts"] && !state["agents"]["human"]["reported"] ? "human" : "robot";
          const json body = {{"agent", agent}, {"action", std::string(1, "UDLRW"[letters.below(5)])}};
          tell([](Told& t) { t.in_flight = true; });
          const auto r = client.Post("/v1/sessions/" + id + "/actions", body.dump(), "application/json");
          if (!r) break;
          if (r->status == 200) {
            const json j = json::parse(r->body);
            tell([&](Told& t) { t.changes = j["changes"], t.state = j["state"], t.in_flight = false; });
            ++acknowledged;
          } else {
            ASSERT_EQ(r->status, 409) << r->body;
            tell([](Told& t) { t.in_flight = false; });
          }
        }
      });
    std::this_thread::sleep_for(std::chrono::milliseconds(load_ms / 4 + static_cast<int>(rng.below(static_cast<uint64_t>(load_ms)))));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    dead = true;
    for (auto& t : clients) t.join();
    ASSERT_FALSE(::testing::Test::HasFatalFailure());
  }
  uintmax_t bytes = 0;
  for (const auto& e : fs::directory_iterator(journal)) bytes += fs::file_size(e.path());
  // What the acknowledged changes wrote to the journal, all told (each record is about as long
  // as an action's: a 32-digit id, an agent, a letter).
  const size_t record = json{{"op", "action"}, {"session", std::string(32, '0')}, {"agent", "robot"}, {"action", "U"}}.dump().size() + 1;
  std::cout << fmt::format("{} kills, {} acknowledged changes (about {:.1f} MB of journal records), {} sessions; journal folder "
                           "now {} bytes; slowest restart (process start to URL) {:.2f} s\n",
                           kills, acknowledged.load(), acknowledged.load() * record / 1e6, told.size(), bytes, slowest_restart);
  EXPECT_GT(acknowledged.load(), 100u * static_cast<uint64_t>(kills));
  EXPECT_TRUE(fs::exists(fs::path(journal) / "snapshot.jsonl"));
}

// A journal with sessions of a run not passed this time: the service refuses to start (exit 2),
// naming the run, and the journal keeps every byte; with the run it starts and has them.
TEST(ServeCli, AJournalWhoseRunIsMissingRefusesTheStartAndIsKept) {
  const fs::path dir = testing::fresh_dir("rarl_servecli_missing");
  const std::string a = (dir / "a").string(), b = (dir / "b").string(), journal = (dir / "journal").string();
  for (const std::string& run : {a, b})
    ASSERT_EQ(run_rarl({"train", "--out", run, "--set", "train.total_steps=1024", "--set", "train.num_games=16", "--set",
                        "train.rollout_steps=32"}).exit_code, 0);
  {
    auto [pid, url] = start_serving(dir, {a, b, "--port", "0", "--journal", journal});
    ASSERT_FALSE(url.empty());
    httplib::Client client(url);
    for (const char* policy : {"a", "b", "b", "b"})
      ASSERT_EQ(client.Post("/v1/sessions", json{{"policy", policy}}.dump(), "application/json")->status, 201);
    EXPECT_EQ(stop(pid), 0);
  }
  const auto bytes = [&] {
    std::ifstream in(fs::path(journal) / "journal.jsonl");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string before = bytes();
  const auto refused = run_rarl({"serve", a, "--port", "0", "--journal", journal});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("of the run 'b', which is not served"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("journal.jsonl:2"), std::string::npos) << refused.err;
  EXPECT_EQ(bytes(), before);
  auto [pid, url] = start_serving(dir, {a, b, "--port", "0", "--journal", journal});
  ASSERT_FALSE(url.empty());
  httplib::Client client(url);
  EXPECT_EQ(json::parse(client.Get("/healthz")->body)["sessions"], 4);
  EXPECT_EQ(stop(pid), 0);
}

// The token is the token file's first line, trimmed; a second line does not make it unusable.
TEST(ServeCli, TheTokenFilesFirstLineIsTheToken) {
  const fs::path dir = testing::fresh_dir("rarl_servecli_token");
  const std::string run = (dir / "workcell").string(), token = (dir / "token").string();
  ASSERT_EQ(run_rarl({"train", "--out", run, "--set", "train.total_steps=1024", "--set", "train.num_games=16", "--set",
                      "train.rollout_steps=32"}).exit_code, 0);
  std::ofstream(token) << "  s3cret \nsecond line\n";
  auto [pid, url] = start_serving(dir, {run, "--port", "0", "--token-file", token});
  ASSERT_FALSE(url.empty());
  httplib::Client client(url);
  EXPECT_EQ(client.Get("/healthz")->status, 401);
  EXPECT_EQ(client.Get("/healthz", {{"Authorization", "Bearer s3cret"}})->status, 200);
  EXPECT_EQ(stop(pid), 0);
  std::ofstream(token) << "\n";
  EXPECT_EQ(run_rarl({"serve", run, "--token-file", token}).exit_code, 2);
}

// The no-token warning is for addresses other machines reach, not for loopback ones.
TEST(ServeCli, TheNoTokenWarningIsForAddressesOffLoopback) {
  const fs::path dir = testing::fresh_dir("rarl_servecli_warning");
  const std::string run = (dir / "workcell").string();
  ASSERT_EQ(run_rarl({"train", "--out", run, "--set", "train.total_steps=1024", "--set", "train.num_games=16", "--set",
                      "train.rollout_steps=32"}).exit_code, 0);
  // Both stop at binding (an address not of this machine; a port taken), after the warning.
  const auto away = run_rarl({"serve", run, "--host", "192.0.2.1", "--port", "0"});
  EXPECT_EQ(away.exit_code, 2) << away.err;
  EXPECT_NE(away.err.find("warning: listening on 192.0.2.1 without"), std::string::npos) << away.err;
  httplib::Server taken;
  const int port = taken.bind_to_any_port("127.0.0.1");
  const auto local = run_rarl({"serve", run, "--host", "127.0.0.1", "--port", std::to_string(port)});
  EXPECT_EQ(local.exit_code, 2) << local.err;
  EXPECT_NE(local.err.find("cannot listen on"), std::string::npos) << local.err;
  EXPECT_EQ(local.err.find("warning"), std::string::npos) << local.err;
}

}  // namespace
}  // namespace rarl
