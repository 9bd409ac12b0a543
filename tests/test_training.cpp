// PPO end to end: it solves a one-step bandit and a short corridor in seconds, checkpoints
// survive a round trip and resume into exactly the same run, damaged checkpoints are clear
// errors, and the robot alone learns the case study's red path.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "kinds/grid/grid_eval.hpp"
#include "rl/checkpoint.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"
#include "temp_folder.hpp"
#include "test_tasks.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path p = testing::temp_root() / ("rarl_" + name);
  fs::remove_all(p);
  return p;
}

TrainConfig small_config(int64_t steps) {
  TrainConfig c;
  c.num_games = 16;
  c.rollout_steps = 32;
  c.total_steps = steps;
  c.checkpoint_every = 1000;
  return c;
}

// Five moves right along a corridor walled by -10 on both sides.
const char* kLongCorridor = R"(
name: corridor
grid: ["1 2 3 4 5 6", "# # # # # 7"]
terminals: [{state: 6, robot: 5, human: 1}]
designated: [6]
start: {robot: 1, human: 7}
rules: {max_steps: 50}
)";

GridEvaluation train_and_evaluate(const GridTask& task, const TrainConfig& c, const std::string& name) {
  const fs::path dir = fresh_dir(name);
  Trainer(c, testing::file_of(task), dir).run();
  TrainedRun run = load_trained_run(dir);
  EXPECT_EQ(run.task().as<GridTask>(), task);
  EXPECT_EQ(run.config(), c);
  return evaluate_robot_alone(run.task().as<GridTask>(), *run.robot, 20, /*greedy=*/true);
}

TEST(Training, SolvesATwoArmedBandit) {
  const GridEvaluation ev = train_and_evaluate(testing::task_from(testing::kBandit), small_config(8192), "bandit");
  EXPECT_EQ(ev.robot.terminals.at(2), 20);
  EXPECT_EQ(ev.sequence, (std::vector<StateId>{1, 2}));
}

TEST(Training, SolvesAShortCorridor) {
  const GridEvaluation ev = train_and_evaluate(testing::task_from(kLongCorridor), small_config(20480), "corridor");
  EXPECT_EQ(ev.robot.terminals.at(6), 20);
  EXPECT_DOUBLE_EQ(ev.robot.mean_return, -4 + 4);  // four moves of -1, then -1 + 5
  EXPECT_DOUBLE_EQ(ev.robot.mean_length, 5);
}

// metrics.jsonl without the wall-clock fields, which differ between runs by nature.
std::string deterministic_metrics(const fs::path& dir) {
  std::ifstream in(dir / run_files::kMetrics);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    for (const char* timing : {"charts/steps_per_second", "charts/rollout_seconds", "charts/update_seconds"}) j.erase(timing);
    out += j.dump() + "\n";
  }
  return out;
}

TEST(Training, SameSeedSameMetrics) {
  const GridTask task = testing::task_from(kLongCorridor);
  const TrainConfig c = small_config(4096);
  const fs::path a = fresh_dir("same_a"), b = fresh_dir("same_b");
  Trainer(c, testing::file_of(task), a).run();
  Trainer(c, testing::file_of(task), b).run();
  EXPECT_EQ(deterministic_metrics(a), deterministic_metrics(b));
  EXPECT_FALSE(deterministic_metrics(a).empty());
}

TEST(Training, ResumeContinuesExactlyWhereTheCheckpointLeftOff) {
  const GridTask task = testing::workcell();
  TrainConfig c = small_config(8 * 16 * 32);
  c.checkpoint_every = 3;
  const fs::path whole = fresh_dir("whole"), parts = fresh_dir("parts");
  Trainer(c, testing::file_of(task), whole).run();
  // Interrupted after 5 iterations (a checkpoint was written at 3); resume runs 4 to 8.
  int calls = 0;
  const TrainOutcome first = Trainer(c, testing::file_of(task), parts).run([&](const TrainProgress&) { return ++calls < 5; });
  ASSERT_TRUE(first.stopped);
  EXPECT_FALSE(fs::exists(parts / run_files::kPolicy));
  const TrainOutcome rest = Trainer::resume(parts)->run();
  EXPECT_FALSE(rest.stopped);
  EXPECT_EQ(rest.steps, c.iterations() * c.batch_size());
  EXPECT_EQ(deterministic_metrics(whole), deterministic_metrics(parts));
  EXPECT_TRUE(fs::exists(parts / run_files::kPolicy));
}

TEST(Training, ANewRunRefusesAFolderThatHoldsOne) {
  const fs::path dir = fresh_dir("twice");
  Trainer(small_config(512), testing::file_of(testing::task_from(testing::kBandit)), dir).run();
  EXPECT_THROW(Trainer(small_config(512), testing::file_of(testing::task_from(testing::kBandit)), dir), InputError);
}

class DamagedCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fresh_dir("damaged");
    Trainer(small_config(1024), testing::file_of(testing::task_from(testing::kBandit)), dir).run();
    path = dir / run_files::kCheckpoint;
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  void write(const std::string& b) { std::ofstream(path, std::ios::binary | std::ios::trunc) << b; }
  std::string resume_error() {
    try {
      Trainer::resume(dir);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir, path;
  std::string bytes;
};

TEST_F(DamagedCheckpoint, TruncatedIsAClearError) {
  write(bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(resume_error().find("truncated"), std::string::npos) << resume_error();
}

TEST_F(DamagedCheckpoint, FlippedByteFailsTheChecksum) {
  std::string b = bytes;
  b[b.size() - 100] ^= 0x5A;
  write(b);
  EXPECT_NE(resume_error().find("checksum"), std::string::npos) << resume_error();
}

TEST_F(DamagedCheckpoint, OtherFilesAreNotCheckpoints) {
  write("hello\n");
  EXPECT_NE(resume_error().find("not a rarl checkpoint"), std::string::npos);
  write("");
  EXPECT_NE(resume_error().find("not a rarl checkpoint"), std::string::npos);
}

TEST_F(DamagedCheckpoint, ACheckpointOfAnotherNetworkDoesNotFit) {
  // A valid file whose learner section holds garbage: the archive cannot be read.
  write_checkpoint(path, {{"trainer", R"({"iteration":1,"global_step":512,"episodes":0,"recent_returns":[],"metrics_bytes":0})"},
                          {"learner", "not a torch archive"},
                          {"games", ""}});
  EXPECT_NE(resume_error().find("does not fit"), std::string::npos) << resume_error();
}

}  // namespace
}  // namespace rarl

namespace rarl {
namespace {

// The issue's acceptance: alone on the case study, with the default config and seed, the robot
// learns the 7-move red path 1 -> 2 -> 12 -> 13 -> 14 -> 18 -> 19 -> 20 (greedy evaluation).
TEST(Training, CaseStudyRobotAloneLearnsTheRedPath) {
  const fs::path dir = fresh_dir("red_path");
  Trainer(TrainConfig{}, testing::file_of(builtin_grid_task()), dir).run();
  TrainedRun run = load_trained_run(dir);
  const GridEvaluation ev = evaluate_robot_alone(run.task().as<GridTask>(), *run.robot, 10, /*greedy=*/true);
  EXPECT_EQ(ev.sequence, (std::vector<StateId>{1, 2, 12, 13, 14, 18, 19, 20}));
  EXPECT_EQ(ev.robot.terminals.at(20), 10);
  EXPECT_DOUBLE_EQ(ev.robot.mean_return, -2);
}

}  // namespace
}  // namespace rarl

namespace rarl {
namespace {

TEST(Training, CnnSolvesTheBanditToo) {
  TrainConfig c = small_config(8192);
  c.network = "cnn";
  const GridEvaluation ev = train_and_evaluate(testing::task_from(testing::kBandit), c, "cnn_bandit");
  EXPECT_EQ(ev.robot.terminals.at(2), 20);
}

}  // namespace
}  // namespace rarl
