// Learning on assemblies as a user runs it: `rarl train --task ASSEMBLY` then `rarl eval
// --certify`, checked against values worked out by hand; and `--resume` after SIGKILL at
// random moments, the first seconds included, ending exactly where the uninterrupted run ends.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <random>
#include <thread>

#include "assembly_tasks.hpp"
#include "cli_runner.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using testing::run_rarl;

fs::path fresh_dir(const std::string& name) { return testing::fresh_dir("rarl_asmcli_" + name); }

// Across products from the command line: --generate trains the graph network on the task and
// generated products, `eval --task` plays it on another product with the same JSON keys, and
// the settings it cannot take are located errors, exit 2.
TEST(AssemblyTrainCli, AGeneralistFromTheCommandLine) {
  const fs::path dir = fresh_dir("generalist");
  const std::string task = (dir / "pair.yaml").string(), run = (dir / "run").string();
  std::ofstream(task) << testing::kRobotThenHuman;
  const auto t = run_rarl({"train", "--task", task, "--generate", "ops=3..6,order-strength=0.3,count=4", "--out", run,
                           "--set", "train.total_steps=2048", "--set", "train.num_games=16", "--set", "train.rollout_steps=32"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.err.find("the products of --task/--products/--generate"), std::string::npos) << t.err;
  const auto r = run_rarl({"eval", run, "--task", (fs::path(RARL_SOURCE_DIR) / "tasks/drive_unit.yaml").string(), "--greedy",
                           "--certify", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["task"], "drive-unit");
  EXPECT_FALSE(j["learned"]["worst_unbounded"].get<bool>());
  ASSERT_TRUE(j["learned"]["worst"].is_number()) << r.out;
  EXPECT_EQ(j["learned"]["worst_at_most"], j["learned"]["worst"]);
  // Past the state limit the learned robot's worst case is bounded from above, soundly.
  const auto capped = run_rarl({"eval", run, "--task", (fs::path(RARL_SOURCE_DIR) / "tasks/drive_unit.yaml").string(),
                                "--certify", "--json", "--max-states", "20"});
  ASSERT_EQ(capped.exit_code, 0) << capped.err;
  const auto c = nlohmann::json::parse(capped.out)["learned"];
  EXPECT_TRUE(c["worst"].is_null()) << c;
  ASSERT_TRUE(c["worst_at_most"].is_number()) << c;
  EXPECT_GE(c["worst_at_most"].get<int>(), j["learned"]["worst"].get<int>());
  const auto text = run_rarl({"eval", run, "--task", (fs::path(RARL_SOURCE_DIR) / "tasks/drive_unit.yaml").string(),
                              "--certify", "--max-states", "20"});
  EXPECT_NE(text.out.find("(bound)"), std::string::npos) << text.out;
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"train", "--task", task, "--generate", "ops=3..6", "--out", (dir / "b1").string()},
           {"train", "--task", task, "--generate", "ops=3..6,order-strength=0.3", "--set", "train.network=mlp", "--out",
            (dir / "b2").string()},
           {"train", "--task", task, "--products", (dir / "missing.yaml").string(), "--out", (dir / "b3").string()},
           {"eval", run, "--task", (fs::path(RARL_SOURCE_DIR) / "tasks/workcell.yaml").string()}}) {
    const auto e = run_rarl(bad);
    EXPECT_EQ(e.exit_code, 2) << bad[3] << ": " << e.err;
    EXPECT_EQ(e.err.rfind("error: ", 0), 0u) << e.err;
  }
}

// --task repeated, or a folder of task files: one graph policy across them all, the first (in
// name order) the run's task, every other one a product whose episodes the metrics log; a
// folder without task files is a located error, exit 2.
TEST(AssemblyTrainCli, SeveralTasksOrAFolderOfThem) {
  const fs::path dir = fresh_dir("several");
  const fs::path folder = dir / "products";
  fs::create_directories(folder);
  std::ofstream(folder / "a_pair.yaml") << testing::kRobotThenHuman;
  fs::copy_file(fs::path(RARL_SOURCE_DIR) / "tasks/gearbox_assembly.yaml", folder / "b_gearbox.yaml");
  fs::copy_file(fs::path(RARL_SOURCE_DIR) / "tasks/pump.yaml", folder / "c_pump.yaml");
  const std::vector<std::string> small = {"--set", "train.total_steps=2048", "--set", "train.num_games=16", "--set",
                                          "train.rollout_steps=32"};
  const auto products_played = [](const fs::path& run) {
    std::ifstream in(run / "metrics.jsonl");
    std::set<std::string> seen;
    for (std::string line; std::getline(in, line);)
      if (const size_t at = line.find("\"product\":"); at != std::string::npos) seen.insert(line.substr(at + 10, 2));
    return seen.size();
  };
  for (const bool as_folder : {false, true}) {
    const fs::path run = dir / (as_folder ? "folder" : "repeated");
    std::vector<std::string> args = {"train", "--out", run.string()};
    if (as_folder) args.insert(args.end(), {"--task", folder.string()});
    else
      for (const char* f : {"a_pair.yaml", "b_gearbox.yaml", "c_pump.yaml"}) args.insert(args.end(), {"--task", (folder / f).string()});
    args.insert(args.end(), small.begin(), small.end());
    const auto t = run_rarl(args);
    ASSERT_EQ(t.exit_code, 0) << t.err;
    EXPECT_NE(t.err.find("on 'pair'"), std::string::npos) << t.err;
    EXPECT_EQ(products_played(run), 3u) << run;
  }
  fs::create_directories(dir / "empty");
  const auto e = run_rarl({"train", "--task", (dir / "empty").string(), "--out", (dir / "none").string()});
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_NE(e.err.find("holds no .yaml task files"), std::string::npos) << e.err;
}

// train.human as a list: the humans are mixed per game, every episode line names its own, and
// both the MLP on one product and the graph network across products train with them.
TEST(AssemblyTrainCli, HumansMixedPerGame) {
  const fs::path dir = fresh_dir("mixed");
  const std::string task = (dir / "pair.yaml").string();
  std::ofstream(task) << testing::kRobotThenHuman;
  const std::vector<std::string> small = {"--set", "train.total_steps=1024", "--set", "train.num_games=8", "--set",
                                          "train.rollout_steps=32"};
  for (const bool across : {false, true}) {
    const std::string run = (dir / (across ? "across" : "one")).string();
    std::vector<std::string> args = {"train", "--task", task, "--out", run, "--set", "train.human=worst-case,slow:1,cooperative"};
    if (across) args.insert(args.end(), {"--generate", "ops=3..5,order-strength=0.3,count=2"});
    args.insert(args.end(), small.begin(), small.end());
    const auto t = run_rarl(args);
    ASSERT_EQ(t.exit_code, 0) << t.err;
    std::set<std::string> seen;
    std::ifstream in(fs::path(run) / "metrics.jsonl");
    for (std::string line; std::getline(in, line);) {
      const auto j = nlohmann::json::parse(line);
      if (j.value("type", "") == "episode") seen.insert(j.value("human", std::string("none")));
    }
    EXPECT_EQ(seen, (std::set<std::string>{"worst-case", "slow:1", "cooperative"})) << (across ? "across" : "one product");
  }
  for (const char* bad : {"cooperative,,slow", "slow,slow", "cooperative,lazy"}) {
    const auto e = run_rarl({"train", "--task", task, "--out", (dir / "bad").string(), "--set", std::string("train.human=") + bad});
    EXPECT_EQ(e.exit_code, 2) << bad << ": " << e.err;
    EXPECT_NE(e.err.find("train.human"), std::string::npos) << e.err;
  }
}

// The teacher's weight decays linearly to 0 at train.teach_until, or to train.teach_floor x
// train.teach and stays there; the metrics say it at every update where it teaches.
TEST(AssemblyTrainCli, TheTeachersWeightDecaysToItsFloor) {
  const fs::path dir = fresh_dir("floor");
  const std::string task = (dir / "pair.yaml").string();
  std::ofstream(task) << testing::kRobotThenHuman;
  for (const double floor : {0.0, 0.25}) {
    const std::string run = (dir / ("floor" + std::to_string(floor))).string();
    const auto t = run_rarl({"train", "--task", task, "--out", run, "--set", "train.total_steps=2048", "--set",
                             "train.num_games=8", "--set", "train.rollout_steps=32", "--set", "train.teach=2", "--set",
                             "train.teacher=critical-path", "--set", "train.teach_until=0.5", "--set",
                             "train.teach_floor=" + std::to_string(floor)});
    ASSERT_EQ(t.exit_code, 0) << t.err;
    std::vector<double> weights;  // per update; -1: not teaching
    std::ifstream in(fs::path(run) / "metrics.jsonl");
    for (std::string line; std::getline(in, line);) {
      const auto j = nlohmann::json::parse(line);
      if (j.value("type", "") == "update") weights.push_back(j.value("charts/teach_weight", -1.0));
    }
    ASSERT_EQ(weights.size(), 8u);  // 2,048 steps of 8 x 32
    EXPECT_DOUBLE_EQ(weights[0], 2.0);
    EXPECT_DOUBLE_EQ(weights[2], 2.0 * (1 - 0.25 / 0.5));  // iteration 2 of 8 begins at a quarter of the run
    if (floor == 0) {
      EXPECT_EQ(weights.back(), -1.0);  // past teach_until nothing is taught
    } else {
      EXPECT_DOUBLE_EQ(weights[3], 2.0 * std::max(0.25, 1 - 0.375 / 0.5));
      EXPECT_DOUBLE_EQ(weights.back(), 0.5);
    }
  }
  const auto e = run_rarl({"train", "--task", task, "--out", (dir / "bad").string(), "--set", "train.teach_floor=1.5"});
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_NE(e.err.find("teach_floor"), std::string::npos) << e.err;
}

// train.curriculum: the run's first episodes play the smallest quarter of its products, its
// last ones all of them; on one product it is a located error.
TEST(AssemblyTrainCli, ACurriculumOverSize) {
  const fs::path dir = fresh_dir("curriculum");
  const std::string task = (dir / "pair.yaml").string(), run = (dir / "run").string();
  std::ofstream(task) << testing::kRobotThenHuman;  // 2 operations: the smallest product
  const auto t = run_rarl({"train", "--task", task, "--out", run, "--generate", "ops=4..12,order-strength=0.3,count=7", "--set",
                           "train.curriculum=0.5", "--set", "train.total_steps=4096", "--set", "train.num_games=8", "--set",
                           "train.rollout_steps=32"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  std::vector<int> products;
  std::ifstream in(fs::path(run) / "metrics.jsonl");
  for (std::string line; std::getline(in, line);)
    if (const auto j = nlohmann::json::parse(line); j.value("type", "") == "episode") products.push_back(j["product"].get<int>());
  ASSERT_GT(products.size(), 40u);
  const std::set<int> early(products.begin(), products.begin() + 16), late(products.end() - products.size() / 4, products.end());
  EXPECT_LE(early.size(), 2u) << "ceil(8 / 4) products at first";
  EXPECT_TRUE(early.count(0)) << "the 2-operation task is among the smallest";
  EXPECT_GT(late.size(), 4u);
  const auto one = run_rarl({"train", "--task", task, "--out", (dir / "one").string(), "--set", "train.curriculum=0.5"});
  EXPECT_EQ(one.exit_code, 2) << one.err;
  EXPECT_NE(one.err.find("train.curriculum"), std::string::npos) << one.err;
}

TEST(AssemblyTrainCli, TheCertificationTableOfATinyTaskIsTheHandComputedOne) {
  const fs::path dir = fresh_dir("certify");
  const std::string task = (dir / "pair.yaml").string(), run = (dir / "run").string();
  std::ofstream(task) << testing::kRobotThenHuman;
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

// The episodes of metrics.jsonl: every line but the updates' wall-clock figures.
std::string episodes(const fs::path& run) {
  std::ifstream in(run / "metrics.jsonl");
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("\"episode\"") != std::string::npos) out += line + "\n";
  return out;
}

// SIGKILL at `kills` random moments of a run, each one landing while it trains (before the
// final policy exists: a kill after the end would compare a file with itself), then --resume:
// the same final policy and episodes as the uninterrupted run. The moments are drawn within the
// time the uninterrupted run took here, start-up included; a kill that lands late is drawn
// again, earlier.
void kill_and_resume(const std::string& name, const std::vector<std::string>& train_args, int kills) {
  const fs::path dir = fresh_dir(name);
  const std::string whole = (dir / "whole").string();
  std::vector<std::string> args = train_args;
  args.insert(args.end(), {"--out", whole});
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_rarl(args).exit_code, 0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string expected = testing::file_bytes(fs::path(whole) / "policy.ckpt");
  ASSERT_FALSE(expected.empty());
  std::mt19937 rng(17);
  for (int k = 0; k < kills; ++k) {
    const fs::path run = dir / ("killed" + std::to_string(k));
    std::vector<std::string> a = train_args;
    a.insert(a.end(), {"--out", run.string()});
    double when = std::uniform_real_distribution<double>(0.0, 0.9 * took)(rng), landed_at = -1;
    for (int attempt = 0; attempt < 6 && landed_at < 0; ++attempt, when /= 2) {
      fs::remove_all(run);
      const pid_t pid = testing::spawn_rarl(a);
      ASSERT_GT(pid, 0);
      std::this_thread::sleep_for(std::chrono::duration<double>(when));
      kill(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL && !fs::exists(run / "policy.ckpt")) landed_at = when;
    }
    ASSERT_GE(landed_at, 0) << "no kill landed before the run ended";
    SCOPED_TRACE("killed after " + std::to_string(landed_at) + " s");
    if (!fs::exists(run / "config.yaml")) {
      // Killed before the run existed (the process was still starting): nothing to resume,
      // and the folder takes a new run.
      EXPECT_EQ(run_rarl({"train", "--resume", run.string()}).exit_code, 2);
      ASSERT_EQ(run_rarl(a).exit_code, 0);
    } else {
      const auto r = run_rarl({"train", "--resume", run.string()});
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    EXPECT_EQ(testing::file_bytes(run / "policy.ckpt"), expected);
    EXPECT_EQ(episodes(run), episodes(whole));
  }
}

// A robot warm-started from a run on a product of another size: the network's shapes differ.
// torch loads the policy without complaint and the first forward pass failed ("internal error
// ... This is a bug in rarl", exit 1); it is a located error, exit 2, and nothing is trained.
TEST(AssemblyTrainCli, AWarmStartFromAProductOfAnotherSizeIsALocatedError) {
  const fs::path dir = fresh_dir("warm_other_size");
  const std::string small = (dir / "pair.yaml").string(), large = (dir / "gearbox.yaml").string();
  const std::string source = (dir / "source").string(), warm = (dir / "warm").string();
  std::ofstream(small) << testing::kRobotThenHuman;
  std::ofstream(large) << testing::kGearboxAssembly;
  const auto t = run_rarl({"train", "--task", small, "--out", source, "--set", "train.total_steps=512", "--set",
                           "train.num_games=8", "--set", "train.rollout_steps=32"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const auto w = run_rarl({"train", "--task", large, "--out", warm, "--set", "train.total_steps=512", "--set",
                           "train.num_games=8", "--set", "train.rollout_steps=32", "--set", "train.robot_init=" + source});
  EXPECT_EQ(w.exit_code, 2) << w.err;
  EXPECT_NE(w.err.find("policy.ckpt: the policy does not fit this network"), std::string::npos) << w.err;
  EXPECT_NE(w.err.find("another size"), std::string::npos) << w.err;
  EXPECT_EQ(w.err.find("internal error"), std::string::npos) << w.err;
  EXPECT_FALSE(fs::exists(fs::path(warm) / "policy.ckpt"));
}

TEST(AssemblyTrainCli, ResumeAfterSigkillAtRandomMomentsEqualsTheUninterruptedRun) {
  kill_and_resume("kill_grid", {"train", "--set", "train.total_steps=40960", "--set", "train.checkpoint_every=4"}, 3);
  const std::string gearbox = std::string(RARL_SOURCE_DIR) + "/tasks/gearbox_assembly.yaml";
  kill_and_resume("kill_assembly",
                  {"train", "--task", gearbox, "--mode", "adversarial", "--set", "train.total_steps=65536", "--set",
                   "train.checkpoint_every=4"},
                  3);
}

}  // namespace
}  // namespace rarl
