// `rarl train` over several ranks as a user runs it: `--nproc`, the torchrun variables by hand,
// bad rendezvous settings, a rank killed mid-run and the run resumed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>


#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <thread>

#include "cli_runner.hpp"
#include "free_port.hpp"
#include "temp_folder.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using testing::run_rarl;

std::string text_of(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

const std::vector<int> kRedPath = {1, 2, 12, 13, 14, 18, 19, 20};

// The default config on the case study, over two ranks: the same red path a single process learns.
TEST(DistributedTrainCli, TwoRanksStartedByNprocLearnTheRedPath) {
  const fs::path dir = testing::fresh_dir("dist_nproc");
  const auto r = run_rarl({"train", "--nproc", "2", "--out", (dir / "run").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("32 games x 64 steps per iteration over 2 ranks"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, (dir / "run").string() + "\n");  // rank 0 alone speaks
  const auto ev = run_rarl({"eval", (dir / "run").string(), "--greedy", "--episodes", "3", "--json"});
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  EXPECT_EQ(nlohmann::json::parse(ev.out)["robot"]["sequence"], nlohmann::json(kRedPath));
}

// An assembly (the gearbox, default config, the cooperative human): two ranks schedule it in
// the same makespan as one process.
TEST(DistributedTrainCli, TwoRanksScheduleTheGearboxAsOneProcessDoes) {
  const fs::path dir = testing::fresh_dir("dist_gearbox");
  const std::string task = (fs::path(RARL_SOURCE_DIR) / "tasks/gearbox_assembly.yaml").string();
  double makespan[2] = {0, 0};
  for (int n = 1; n <= 2; ++n) {
    const std::string run = (dir / ("run" + std::to_string(n))).string();
    std::vector<std::string> args = {"train", "--task", task, "--out", run};
    if (n == 2) args.insert(args.begin() + 1, {"--nproc", "2"});
    const auto t = run_rarl(args);
    ASSERT_EQ(t.exit_code, 0) << t.err;
    const auto ev = run_rarl({"eval", run, "--greedy", "--episodes", "5", "--json"});
    ASSERT_EQ(ev.exit_code, 0) << ev.err;
    const auto j = nlohmann::json::parse(ev.out);
    EXPECT_EQ(j["completed"], 5);
    makespan[n - 1] = j["mean_makespan"].get<double>();
  }
  EXPECT_EQ(makespan[1], makespan[0]);
}

// torchrun's way, two processes started by hand: rank 0 writes the run; rank 1, told another
// folder, writes nothing at all.
TEST(DistributedTrainCli, TwoRanksFromTheEnvironmentWriteOneRunFolder) {
  const fs::path dir = testing::fresh_dir("dist_env");
  const std::string port = std::to_string(testing::free_port());
  auto env = [&](int rank) {
    return std::vector<std::string>{"MASTER_ADDR=127.0.0.1", "MASTER_PORT=" + port, "WORLD_SIZE=2",
                                    "RANK=" + std::to_string(rank)};
  };
  auto args = [&](const std::string& out) {
    return std::vector<std::string>{"train", "--set", "train.total_steps=16384", "--out", (dir / out).string()};
  };
  const pid_t rank1 = testing::spawn_rarl(args("rank1"), "/dev/null", env(1), (dir / "rank1.err").string());
  const auto r0 = run_rarl(args("run"), env(0));
  int status = 0;
  waitpid(rank1, &status, 0);
  ASSERT_EQ(r0.exit_code, 0) << r0.err;
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text_of(dir / "rank1.err");
  EXPECT_TRUE(fs::exists(dir / "run" / "policy.ckpt"));
  EXPECT_FALSE(fs::exists(dir / "rank1"));
  EXPECT_EQ(text_of(dir / "rank1.err"), "");
  // The metrics count every rank's steps: 16384 in all, in 4 iterations of 2 x 2048.
  int updates = 0;
  int64_t last_step = 0;
  std::ifstream metrics(dir / "run" / "metrics.jsonl");
  for (std::string line; std::getline(metrics, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "update") ++updates, last_step = j["step"];
  }
  EXPECT_EQ(updates, 4);
  EXPECT_EQ(last_step, 16384);
}

// Across products each rank plays its share of the run's products (rank 0: the task, the 2nd,
// the 4th...), all drawn from the run's seed; rank 0's episode lines name the run's numbers.
TEST(DistributedTrainCli, AGeneralistsProductsArePartitionedOverTheRanks) {
  const fs::path dir = testing::fresh_dir("dist_products");
  const auto r = run_rarl({"train", "--nproc", "2", "--task", (fs::path(RARL_SOURCE_DIR) / "tasks/gearbox_assembly.yaml").string(),
                           "--generate", "ops=3..6,order-strength=0.3,count=5", "--set", "train.total_steps=8192", "--set",
                           "train.num_games=16", "--out", (dir / "run").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::set<int> products;
  std::ifstream metrics(dir / "run" / "metrics.jsonl");
  for (std::string line; std::getline(metrics, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j["type"] == "episode") products.insert(j.at("product").get<int>());
  }
  EXPECT_EQ(products, (std::set<int>{0, 2, 4}));  // of the task and 5 generated: 0..5
}

// `rarl reproduce --nproc 2`: each rank trains its share of the runs into the one folder, rank 0
// reports once both are done.
TEST(DistributedTrainCli, AReproductionSpreadsItsRunsOverTheRanks) {
  const fs::path dir = testing::fresh_dir("dist_reproduce");
  const auto r = run_rarl({"reproduce", "--nproc", "2", "--workers", "1", "--seeds", "1", "--episodes", "3", "--set",
                           "train.total_steps=4096", "--out", (dir / "report").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, (dir / "report" / "index.html").string() + "\n");  // rank 0 alone
  auto count = [&](const std::string& text) {
    size_t n = 0;
    for (size_t at = r.err.find(text); at != std::string::npos; at = r.err.find(text, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("trained "), 2u) << r.err;         // two runs in all,
  EXPECT_EQ(count("rank 1: trained "), 1u) << r.err;  // one of them on rank 1
  for (const char* run : {"single-seed1", "adversarial-seed1"})
    EXPECT_TRUE(fs::exists(dir / "report" / "runs" / run / "policy.ckpt")) << run;
  EXPECT_TRUE(fs::exists(dir / "report" / "index.html"));
}

// Ranks whose shares of the products differ in size lay their observations out differently
// (each as its own largest product): the graph network still learns as one.
TEST(DistributedTrainCli, RanksWithProductsOfDifferentSizesLearnTogether) {
  const fs::path dir = testing::fresh_dir("dist_sizes");
  const std::string small = (dir / "small.yaml").string(), big = (dir / "big.yaml").string();
  ASSERT_EQ(run_rarl({"assembly", "generate", "--ops", "3", "--order-strength", "0.3", "--out", small}).exit_code, 0);
  ASSERT_EQ(run_rarl({"assembly", "generate", "--ops", "14", "--order-strength", "0.3", "--out", big}).exit_code, 0);
  // The products: the gearbox, small, big; rank 0 plays the gearbox and big, rank 1 small alone.
  const auto r = run_rarl({"train", "--nproc", "2", "--task", (fs::path(RARL_SOURCE_DIR) / "tasks/gearbox_assembly.yaml").string(),
                           "--products", small, big, "--set", "train.total_steps=8192", "--set", "train.num_games=16", "--out",
                           (dir / "run").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "run" / "policy.ckpt"));
}

TEST(DistributedTrainCli, BadRendezvousSettingsAreLocatedErrors) {
  const fs::path dir = testing::fresh_dir("dist_bad");
  const std::vector<std::string> train = {"train", "--set", "train.total_steps=4096", "--out", (dir / "run").string()};
  struct Case {
    std::vector<std::string> env;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"WORLD_SIZE=2", "RANK=2", "MASTER_ADDR=127.0.0.1", "MASTER_PORT=29999"}, "environment variable RANK: '2' is not valid"},
      {{"WORLD_SIZE=2", "RANK=0", "MASTER_ADDR=127.0.0.1", "MASTER_PORT=http"}, "environment variable MASTER_PORT"},
      {{"WORLD_SIZE=2", "RANK=0", "MASTER_PORT=29999"}, "environment variable MASTER_ADDR: is not set"},
      {{"WORLD_SIZE=two"}, "environment variable WORLD_SIZE"},
      {{"WORLD_SIZE=2", "RANK=0", "MASTER_ADDR=127.0.0.1", "MASTER_PORT=29999", "RARL_DIST_TIMEOUT=0"},
       "environment variable RARL_DIST_TIMEOUT"},
  };
  for (const auto& c : cases) {
    const auto r = run_rarl(train, c.env);
    EXPECT_EQ(r.exit_code, 2) << c.says;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  // A rank whose others never come: told so at the timeout, nothing written.
  const std::string port = std::to_string(testing::free_port());
  const auto alone = run_rarl(train, {"WORLD_SIZE=2", "RANK=0", "MASTER_ADDR=127.0.0.1", "MASTER_PORT=" + port, "RARL_DIST_TIMEOUT=2"});
  EXPECT_EQ(alone.exit_code, 2);
  EXPECT_NE(alone.err.find("error: rendezvous at 127.0.0.1:" + port), std::string::npos) << alone.err;
  EXPECT_FALSE(fs::exists(dir / "run"));
  // Fewer steps than one iteration of every rank's games; --nproc inside a rank.
  const auto short_run = run_rarl({"train", "--nproc", "3", "--set", "train.total_steps=4096", "--out", (dir / "short").string()});
  EXPECT_EQ(short_run.exit_code, 2);
  EXPECT_NE(short_run.err.find("train.total_steps: 4096 steps are less than one iteration of 3 ranks"), std::string::npos)
      << short_run.err;
  // A bad setting under --nproc: said once, by the launcher, before any rank starts.
  const auto bad_key = run_rarl({"train", "--nproc", "2", "--set", "train.learning_rat=0.1", "--out", (dir / "bad").string()});
  EXPECT_EQ(bad_key.exit_code, 2);
  const size_t first = bad_key.err.find("train.learning_rat");
  EXPECT_NE(first, std::string::npos) << bad_key.err;
  EXPECT_EQ(bad_key.err.find("error:", bad_key.err.find("error:") + 1), std::string::npos) << bad_key.err;
  EXPECT_EQ(bad_key.err.find("rank 0 of 2"), std::string::npos) << bad_key.err;
  const auto nested = run_rarl({"train", "--nproc", "2"}, {"WORLD_SIZE=2"});
  EXPECT_EQ(nested.exit_code, 2);
  EXPECT_NE(nested.err.find("--nproc: WORLD_SIZE is set"), std::string::npos) << nested.err;
}

// A rank killed at a random moment after the first checkpoint: the other stops within the
// timeout naming the loss, --nproc says which rank died, and the resumed run finishes.
TEST(DistributedTrainCli, AKilledRankStopsTheOtherAndTheRunResumes) {
  const fs::path dir = testing::fresh_dir("dist_kill");
  const fs::path run = dir / "run", err = dir / "launcher.err";
  const std::vector<std::string> env = {"RARL_DIST_TIMEOUT=10"};
  const pid_t launcher = testing::spawn_rarl({"train", "--nproc", "2", "--out", run.string(), "--set", "train.total_steps=600000",
                                              "--set", "train.checkpoint_every=2"},
                                             "/dev/null", env, err.string());
  // Wait for the first checkpoint, then a random moment more.
  for (int i = 0; i < 600 && !fs::exists(run / "checkpoints" / "latest.ckpt"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::milliseconds(200 + std::random_device{}() % 800));
  // The launcher's children are the ranks; rank 1 is the one whose environment says so.
  pid_t rank1 = -1;
  for (const auto& p : fs::directory_iterator("/proc")) {
    const std::string name = p.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(p.path() / "stat");
    std::string pid, comm, state;
    pid_t parent = 0;
    stat >> pid >> comm >> state >> parent;
    if (parent != launcher) continue;
    if (text_of(p.path() / "environ").find(std::string("RANK=1") + '\0') != std::string::npos &&
        text_of(p.path() / "environ").find(std::string("LOCAL_RANK=1") + '\0') != std::string::npos)
      rank1 = std::stoi(name);
  }
  ASSERT_GT(rank1, 0) << "rank 1 not found (the run ended early?): " << text_of(err);
  ASSERT_EQ(kill(rank1, SIGKILL), 0);
  const auto killed_at = std::chrono::steady_clock::now();
  int status = 0;
  waitpid(launcher, &status, 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  EXPECT_LT(seconds, 30);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  const std::string said = text_of(err);
  EXPECT_NE(said.find("rank 1 of 2 was killed by signal 9"), std::string::npos) << said;
  EXPECT_NE(said.find("rank 0 of 2: "), std::string::npos) << said;
  EXPECT_NE(said.find("another rank died"), std::string::npos) << said;
  EXPECT_FALSE(fs::exists(run / "policy.ckpt"));  // stopped short of the end
  const auto other_size = run_rarl({"train", "--resume", run.string()});
  EXPECT_EQ(other_size.exit_code, 2);
  EXPECT_NE(other_size.err.find("the run was checkpointed with 2 rank(s), this resume has 1"), std::string::npos)
      << other_size.err;
  const auto resumed = run_rarl({"train", "--resume", run.string(), "--nproc", "2"}, env);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming"), std::string::npos);
  EXPECT_TRUE(fs::exists(run / "policy.ckpt"));
}

}  // namespace
}  // namespace rarl
