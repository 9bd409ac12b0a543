// Adversarial training: the alternating schedule really freezes the other learner, the
// simultaneous one moves both, and on the case study the pair reaches the paper's outcome.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "kinds/grid/grid_eval.hpp"
#include "kinds/grid/grid_humans.hpp"
#include "rl/checkpoint.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"
#include "temp_folder.hpp"
#include "test_tasks.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;

TrainConfig adversarial(const std::string& schedule) {
  TrainConfig c;
  c.mode = "adversarial";
  c.schedule = schedule;
  c.robot_iterations = 2;
  c.human_iterations = 1;
  c.num_games = 8;
  c.rollout_steps = 32;
  c.total_steps = 8 * 32 * 6;
  c.checkpoint_every = 1000;
  return c;
}

// The policies of both agents after `iterations` iterations of a fresh run.
std::pair<std::string, std::string> policies_after(const TrainConfig& c, int iterations) {
  const fs::path dir = testing::temp_root() /
                       ("rarl_adv_" + c.schedule + std::to_string(iterations));
  fs::remove_all(dir);
  int calls = 0;
  Trainer(c, testing::file_of(testing::workcell()), dir).run([&](const TrainProgress&) { return ++calls < iterations; });
  const fs::path ckpt = dir / run_files::kCheckpoint;
  const Sections s = read_checkpoint(ckpt);
  return {section(s, "policy_robot", ckpt), section(s, "policy_human", ckpt)};
}

TEST(Adversarial, AlternatingFreezesTheOtherLearner) {
  const TrainConfig c = adversarial("alternating");
  // Iterations 1 and 2: the robot learns, the human is frozen; iteration 3: the reverse.
  const auto [robot1, human1] = policies_after(c, 1);
  const auto [robot2, human2] = policies_after(c, 2);
  const auto [robot3, human3] = policies_after(c, 3);
  // (Compared as booleans: the policies are binary archives.)
  EXPECT_TRUE(robot1 != robot2);
  EXPECT_TRUE(human1 == human2);
  EXPECT_TRUE(robot2 == robot3);
  EXPECT_TRUE(human2 != human3);
}

TEST(Adversarial, SimultaneousMovesBoth) {
  const TrainConfig c = adversarial("simultaneous");
  const auto [robot1, human1] = policies_after(c, 1);
  const auto [robot2, human2] = policies_after(c, 2);
  EXPECT_TRUE(robot1 != robot2);
  EXPECT_TRUE(human1 != human2);
}

// With the default config and seed, the trained human goes to 20 ahead of the robot, as the
// paper reports at convergence.
TEST(Adversarial, CaseStudyReachesThePapersOutcome) {
  TrainConfig c;
  c.mode = "adversarial";
  const fs::path dir = testing::temp_root() / "rarl_adv_case";
  fs::remove_all(dir);
  Trainer(c, testing::file_of(testing::workcell()), dir).run();
  TrainedRun run = load_trained_run(dir);
  ASSERT_TRUE(run.human);
  auto human = make_grid_human("trained", run.task().as<GridTask>(), run.human.get(), true, 1, "test");
  const GridEvaluation ev = evaluate_with_human(run.task().as<GridTask>(), learner_policy(*run.robot, true), *human, 5, true);
  EXPECT_DOUBLE_EQ(ev.completion_rate, 1.0);
  EXPECT_EQ(ev.human.terminals.at(20), 5);
  EXPECT_EQ(ev.sequence, (std::vector<StateId>{1, 2, 12, 13, 14, 18, 19, 20}));
}

}  // namespace
}  // namespace rarl

namespace rarl {
namespace {

TEST(Adversarial, WarmStartBeginsFromAnEarlierRunsRobot) {
  const GridTask task = testing::task_from(testing::kBandit);
  const fs::path source = testing::temp_root() / "rarl_warm_src";
  const fs::path warm = testing::temp_root() / "rarl_warm";
  fs::remove_all(source);
  fs::remove_all(warm);
  TrainConfig single;
  single.num_games = 16;
  single.rollout_steps = 32;
  single.total_steps = 8192;
  Trainer(single, testing::file_of(task), source).run();

  TrainConfig c = adversarial("simultaneous");
  c.robot_init = source.string();
  c.learning_rate = 1e-9;  // one negligible update: the robot is still the one it started from
  c.total_steps = c.batch_size();
  Trainer(c, testing::file_of(task), warm).run();

  const GridGame start(task, GridMode::single);
  const auto p_source = load_trained_run(source).robot->decide(start.observation(Agent::robot), {}).probabilities;
  const auto p_warm = load_trained_run(warm).robot->decide(start.observation(Agent::robot), {}).probabilities;
  EXPECT_GT(p_source[static_cast<int>(GridAction::right)], 0.9);
  EXPECT_NEAR(p_warm[static_cast<int>(GridAction::right)], p_source[static_cast<int>(GridAction::right)], 0.02);

  c.robot_init = (testing::temp_root() / "no_such_run").string();
  const fs::path bad = warm.string() + "_bad";
  EXPECT_THROW(Trainer(c, testing::file_of(task), bad), InputError);
  EXPECT_FALSE(fs::exists(bad / run_files::kConfig));  // nothing half-written
}

}  // namespace
}  // namespace rarl
