// `rarl serve` as a user runs it, through real HTTP on loopback: a grid episode played through
// the service is the episode `rarl rollout` and `rarl eval` play; SIGTERM stops it cleanly;
// SIGKILL loses nothing that was answered.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <httplib.h>

#include "assembly_tasks.hpp"
#include "cli_runner.hpp"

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

}  // namespace
}  // namespace rarl
