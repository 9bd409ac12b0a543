// Learning on assemblies as a user runs it: `rarl train --task ASSEMBLY` then `rarl eval
// --certify`, checked against values worked out by hand; and `--resume` after SIGKILL at
// random moments, the first seconds included, ending exactly where the uninterrupted run ends.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <httplib.h>

#include "cli_runner.hpp"

extern char** environ;

namespace rarl {
namespace {

namespace fs = std::filesystem;
using testing::run_rarl;

fs::path fresh_dir(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) / ("rarl_asmcli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// The robot must start `a` (only it can), then the human does `b` (only it can). By hand:
// T_nom = 2 + 3 = 5; with one unit of delay the human waits once when b opens: T_rob(0, 1) = 6.
// Every robot that starts a at once has these values, the baselines and the learned one alike.
const char* kPair = R"(
kind: assembly
name: pair
operations:
  - {id: a, robot: 2}
  - {id: b, after: [a], human: 3}
human: {mistakes: 0, delay: 1}
rules: {turns: alternating, robot_hold: false}
)";

TEST(AssemblyTrainCli, TheCertificationTableOfATinyTaskIsTheHandComputedOne) {
  const fs::path dir = fresh_dir("certify");
  const std::string task = (dir / "pair.yaml").string(), run = (dir / "run").string();
  std::ofstream(task) << kPair;
  const auto t = run_rarl({"train", "--task", task, "--out", run, "--set", "train.total_steps=4096", "--set",
                           "train.num_games=16", "--set", "train.rollout_steps=32"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.err.find("the robot with the cooperative human"), std::string::npos) << t.err;
  const auto r = run_rarl({"eval", run, "--certify", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  for (const char* k : {"nominal", "robust", "exact", "learned", "baselines"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  EXPECT_EQ(j["nominal"], 5);
  EXPECT_EQ(j["robust"], 6);
  EXPECT_EQ(j["exact"], true);
  EXPECT_EQ(j["learned"]["nominal"], 5);
  EXPECT_EQ(j["learned"]["worst"], 6);
  EXPECT_EQ(j["learned"]["worst_exact"], true);
  for (const char* b : {"critical-path", "nominal-plan"}) {
    EXPECT_EQ(j["baselines"][b]["nominal"], 5) << b;
    EXPECT_EQ(j["baselines"][b]["worst"], 6) << b;
  }
  // The same as a table, and the worst-case human's episode.
  const auto text = run_rarl({"eval", run, "--certify"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("  learned               5             6"), std::string::npos) << text.out;
  const auto worst = run_rarl({"eval", run, "--human", "worst-case"});
  ASSERT_EQ(worst.exit_code, 0) << worst.err;
  EXPECT_NE(worst.out.find("K = 0, D = 1: 6"), std::string::npos) << worst.out;
  EXPECT_NE(worst.out.find("human  delay"), std::string::npos) << worst.out;
  // Bad input: located errors, exit code 2.
  EXPECT_EQ(run_rarl({"eval", run, "--human", "lazy"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"eval", run, "--human", "trained"}).exit_code, 2);  // no trained human in a single run
  const auto bad = run_rarl({"train", "--task", task, "--out", (dir / "bad").string(), "--set", "train.human=sloppy:2"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("train.human"), std::string::npos) << bad.err;
}

// `rarl train ARGS` in the background, its output thrown away.
pid_t spawn_rarl(const std::vector<std::string>& args) {
  std::vector<std::string> all = {RARL_BIN};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  posix_spawn(&pid, RARL_BIN, &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  return pid;
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The episodes of metrics.jsonl: every line but the updates' wall-clock figures.
std::string episodes(const fs::path& run) {
  std::ifstream in(run / "metrics.jsonl");
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("\"episode\"") != std::string::npos) out += line + "\n";
  return out;
}

void kill_and_resume(const std::string& name, const std::vector<std::string>& train_args, int kills, double longest) {
  const fs::path dir = fresh_dir(name);
  const std::string whole = (dir / "whole").string();
  std::vector<std::string> args = train_args;
  args.insert(args.end(), {"--out", whole});
  ASSERT_EQ(run_rarl(args).exit_code, 0);
  const std::string expected = file_bytes(fs::path(whole) / "policy.ckpt");
  ASSERT_FALSE(expected.empty());
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> when(0.0, longest);
  for (int k = 0; k < kills; ++k) {
    const fs::path run = dir / ("killed" + std::to_string(k));
    std::vector<std::string> a = train_args;
    a.insert(a.end(), {"--out", run.string()});
    const double seconds = when(rng);
    const pid_t pid = spawn_rarl(a);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    SCOPED_TRACE("killed after " + std::to_string(seconds) + " s");
    if (!fs::exists(run / "config.yaml")) {
      // Killed before the run existed (the process was still starting): nothing to resume,
      // and the folder takes a new run.
      EXPECT_EQ(run_rarl({"train", "--resume", run.string()}).exit_code, 2);
      ASSERT_EQ(run_rarl(a).exit_code, 0);
    } else {
      const auto r = run_rarl({"train", "--resume", run.string()});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    EXPECT_EQ(file_bytes(run / "policy.ckpt"), expected);
    EXPECT_EQ(episodes(run), episodes(whole));
  }
}

TEST(AssemblyTrainCli, ResumeAfterSigkillAtRandomMomentsEqualsTheUninterruptedRun) {
  kill_and_resume("kill_grid", {"train", "--set", "train.total_steps=40960", "--set", "train.checkpoint_every=4"}, 3, 3.0);
  const std::string gearbox = std::string(RARL_SOURCE_DIR) + "/tasks/gearbox_assembly.yaml";
  kill_and_resume("kill_assembly",
                  {"train", "--task", gearbox, "--mode", "adversarial", "--set", "train.total_steps=65536", "--set",
                   "train.checkpoint_every=4"},
                  3, 2.5);
}

// `rarl serve RUN ARGS` in the background: its pid and the URL it printed.
std::pair<pid_t, std::string> start_serving(const fs::path& dir, const std::vector<std::string>& args) {
  const fs::path out = dir / "serve.out";
  std::vector<std::string> argv = {RARL_BIN, "serve"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_args;
  for (auto& a : argv) c_args.push_back(a.data());
  c_args.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  posix_spawn(&pid, RARL_BIN, &io, nullptr, c_args.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  std::string url;
  for (int i = 0; i < 200 && url.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream in(out);
    std::getline(in, url);
  }
  return {pid, url};
}

// `rarl serve` as a user starts it: it prints its URL, answers, and SIGTERM stops it with exit
// code 0; killed with SIGKILL and started again on its journal it has the session back; a folder
// that is not a run is exit code 2.
TEST(AssemblyTrainCli, ServeAnswersStopsOnSigtermAndComesBackFromItsJournal) {
  const fs::path dir = fresh_dir("serve");
  const std::string task = (dir / "pair.yaml").string(), run = (dir / "pair").string();
  std::ofstream(task) << kPair;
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
  kill(again, SIGTERM);
  waitpid(again, &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by a signal: " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(run_rarl({"serve", dir.string()}).exit_code, 2);
}

}  // namespace
}  // namespace rarl
