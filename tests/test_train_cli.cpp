// `rarl train` and `rarl eval` as a user runs them: the run folder, the exit codes of bad
// input, a damaged checkpoint, and the evaluation report.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.hpp"
#include "temp_folder.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using testing::run_rarl;

class TrainCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = testing::temp_root() / "rarl_cli";
    fs::remove_all(dir);
    fs::create_directories(dir);
    task = (dir / "bandit.yaml").string();
    std::ofstream(task) << testing::kBandit;
    run = (dir / "run").string();
  }
  testing::CliResult train(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"train", "--task", task, "--out", run, "--set", "train.total_steps=4096",
                                     "--set", "train.num_games=16", "--set", "train.rollout_steps=32"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_rarl(args);
  }
  fs::path dir;
  std::string task, run;
};

TEST_F(TrainCli, WritesARunFolderThatEvalReads) {
  const auto r = train();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, run + "\n");
  for (const char* f : {"config.yaml", "task.yaml", "metrics.jsonl", "checkpoints/latest.ckpt", "policy.ckpt"})
    EXPECT_TRUE(fs::exists(fs::path(run) / f)) << f;
  std::ifstream config(fs::path(run) / "config.yaml");
  const std::string text((std::istreambuf_iterator<char>(config)), {});
  EXPECT_NE(text.find("  total_steps: 4096\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  num_games: 16\n"), std::string::npos);
  EXPECT_NE(r.err.find("mean return (last 50)"), std::string::npos) << r.err;

  const auto ev = run_rarl({"eval", run, "--greedy", "--episodes", "5"});
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  EXPECT_NE(ev.out.find("terminal   2: 100.0% of episodes  (the correct product)"), std::string::npos) << ev.out;
  EXPECT_NE(ev.out.find("1 -> 2"), std::string::npos) << ev.out;
  const auto js = run_rarl({"eval", run, "--greedy", "--episodes", "5", "--json"});
  ASSERT_EQ(js.exit_code, 0);
  const auto j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j["robot"]["terminal_rate"]["2"], 1.0);
  EXPECT_EQ(j["robot"]["sequence"], nlohmann::json({1, 2}));
}

TEST_F(TrainCli, RobustnessMatrixHasARowPerHumanModel) {
  ASSERT_EQ(train().exit_code, 0);
  const auto m = run_rarl({"eval", run, "--matrix", "--greedy", "--episodes", "3", "--json"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const auto j = nlohmann::json::parse(m.out);
  ASSERT_EQ(j["rows"].size(), 6u);  // no adversarial run given: no trained human
  EXPECT_EQ(j["rows"][0]["human_model"], "random");
  EXPECT_EQ(j["rows"][3]["human_model"], "yielding:3");
  EXPECT_EQ(j["rows"][4]["human_model"], "turn-back");
  EXPECT_EQ(j["rows"][5]["human_model"], "stubborn");
  // The stubborn human waits on 4, below the robot's path: the robot still finishes at 2.
  EXPECT_EQ(j["rows"][5]["robot"]["terminal_rate"]["2"], 1.0);
  EXPECT_EQ(j["rows"][5]["wrong_product_rate"], 0.0);
  EXPECT_EQ(run_rarl({"eval", run, run}).exit_code, 2);  // several runs need --matrix
  EXPECT_EQ(run_rarl({"eval", run, "--human", "lazy"}).exit_code, 2);
}

TEST_F(TrainCli, BadInputExitsWithTwoAndKeepsTheRun) {
  ASSERT_EQ(train().exit_code, 0);
  const auto again = train();
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("already holds a training run"), std::string::npos) << again.err;
  EXPECT_TRUE(fs::exists(fs::path(run) / "policy.ckpt"));  // nothing already written is lost

  const auto bad_key = run_rarl({"train", "--set", "train.lerning_rate=0.1"});
  EXPECT_EQ(bad_key.exit_code, 2);
  EXPECT_NE(bad_key.err.find("did you mean 'train.learning_rate'"), std::string::npos) << bad_key.err;
  EXPECT_EQ(run_rarl({"train", "--mode", "solo"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"train", "--resume", run, "--seed", "3"}).exit_code, 2);
  EXPECT_EQ(run_rarl({"eval", (dir / "nothing").string()}).exit_code, 2);
  std::ofstream(dir / "bad.yaml") << "train:\n  gamma: 2\n";
  const auto bad_config = run_rarl({"train", "--config", (dir / "bad.yaml").string()});
  EXPECT_EQ(bad_config.exit_code, 2);
  EXPECT_EQ(bad_config.err.rfind("error: " + (dir / "bad.yaml").string() + ":2:10: train.gamma is 2, out of range", 0), 0u)
      << bad_config.err;
}

TEST_F(TrainCli, DamagedCheckpointsAreCleanErrors) {
  ASSERT_EQ(train().exit_code, 0);
  const fs::path ckpt = fs::path(run) / "checkpoints/latest.ckpt";
  fs::resize_file(ckpt, fs::file_size(ckpt) / 3);
  const auto resumed = run_rarl({"train", "--resume", run});
  EXPECT_EQ(resumed.exit_code, 2);
  EXPECT_NE(resumed.err.find("truncated"), std::string::npos) << resumed.err;
  std::ofstream(fs::path(run) / "policy.ckpt", std::ios::trunc) << "RARL-CHECKPOINT 1\n{\"sections\":[],\"fnv1a\":\"0\"}\n";
  const auto ev = run_rarl({"eval", run});
  EXPECT_EQ(ev.exit_code, 2);
  EXPECT_NE(ev.err.find("checksum"), std::string::npos) << ev.err;
}

}  // namespace
}  // namespace rarl
