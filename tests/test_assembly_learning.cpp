// Learning on assemblies: the masked policy never draws an illegal action, PPO finding the
// optimal schedule with the cooperative human, the exact worst case of a learned robot, and
// resume on assemblies.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "assembly_cooperative.hpp"
#include "assembly_tasks.hpp"
#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/solve/baselines.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"
#include "kinds/assembly/product_import.hpp"
#include "rl/learner.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"
#include "temp_folder.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using testing::assembly_from;

fs::path fresh_dir(const std::string& name) {
  const fs::path p = testing::temp_root() / ("rarl_asm_" + name);
  fs::remove_all(p);
  return p;
}

TEST(MaskedPolicy, NeverDrawsAnIllegalAction) {
  TrainConfig c;
  c.seed = 5;
  const int obs = 6, actions = 7, n = 64;
  const auto made = make_learner(c, {obs, 1, 1}, actions);
  Learner& learner = *made;
  SplitMix64 rng(9);
  std::vector<float> observations(n * obs);
  std::vector<uint8_t> masks(n * actions);
  std::vector<int32_t> chosen(n);
  std::vector<float> log_probs(n), values(n);
  int draws = 0;
  for (int round = 0; round < 100; ++round) {
    for (float& x : observations) x = static_cast<float>(rng.unit() * 4 - 2);
    for (int i = 0; i < n; ++i) {
      // Random masks, from one legal action to all of them.
      const int keep = 1 + static_cast<int>(rng.below(actions));
      for (int a = 0; a < actions; ++a) masks[i * actions + a] = 0;
      for (int k = 0; k < keep; ++k) masks[i * actions + rng.below(actions)] = 1;
    }
    for (bool greedy : {false, true}) {
      learner.act(observations, masks, n, greedy, chosen, log_probs, values);
      for (int i = 0; i < n; ++i) {
        ASSERT_GE(chosen[i], 0);
        ASSERT_LT(chosen[i], actions);
        ASSERT_TRUE(masks[i * actions + chosen[i]]) << "round " << round << " game " << i;
        ASSERT_TRUE(std::isfinite(log_probs[i]));
        ASSERT_LE(log_probs[i], 0.0f);
        ++draws;
      }
    }
    // The greedy shortcut picks what greedy act() picks for the same observation alone (a batch
    // of another size may round near-ties differently).
    for (int i = 0; i < 8; ++i) {
      const auto o1 = std::span(observations).subspan(i * obs, obs);
      const auto m1 = std::span(masks).subspan(i * actions, actions);
      int32_t one = -1;
      float lp = 0, v = 0;
      learner.act(o1, m1, 1, true, {&one, 1}, {&lp, 1}, {&v, 1});
      ASSERT_EQ(learner.greedy_action(o1, m1), one);
    }
    // The probabilities of one observation: zero where illegal, summing to one.
    const auto p = learner.probabilities(std::span(observations).first(obs), std::span(masks).first(actions));
    double sum = 0;
    for (int a = 0; a < actions; ++a) {
      if (!masks[a]) {
        EXPECT_EQ(p[a], 0.0f);
      }
      sum += p[a];
    }
    EXPECT_NEAR(sum, 1.0, 1e-5);
  }
  EXPECT_EQ(draws, 100 * 2 * n);
}

TrainConfig assembly_config(const std::string& mode, int64_t steps, uint64_t seed = 1) {
  TrainConfig c;
  c.mode = mode;
  c.seed = seed;
  c.num_games = 16;
  c.rollout_steps = 32;
  c.total_steps = steps;
  c.checkpoint_every = 1000;
  return c;
}

TEST(AssemblyTraining, PpoLearnsTheOptimalScheduleWithTheCooperativeHuman) {
  const AssemblyTask task = assembly_from(testing::kWaitOnPurpose);
  // The task has teeth: list scheduling misses the optimum, which T_nom and the exhaustive
  // search over the robot's actions agree on.
  const int list = cooperative_makespan(task, critical_path_rule(task));
  const int best = testing::BestWithCooperative(task).value(list + 1);
  ASSERT_EQ(list, 9);
  ASSERT_EQ(best, 8);
  for (uint64_t seed : {1, 2}) {
    const fs::path dir = fresh_dir("optimal" + std::to_string(seed));
    Trainer(assembly_config("single", 20480, seed), testing::file_of(task), dir).run();
    TrainedRun run = load_trained_run(dir);
    const AssemblyEvaluation ev = evaluate_assembly(run, "cooperative", 1, /*greedy=*/true, 1, 100000, "test");
    EXPECT_EQ(ev.completed, 1);
    EXPECT_EQ(ev.worst, best) << "seed " << seed;
  }
}

TEST(AssemblyTraining, TheWorstCaseOfALearnedRobotIsExact) {
  const AssemblyTask task = assembly_from(testing::kGearboxAssembly);
  const fs::path dir = fresh_dir("worst");
  Trainer(assembly_config("adversarial", 32768), testing::file_of(task), dir).run();
  TrainedRun run = load_trained_run(dir);
  const WorstCase w = learned_worst_case(run, task.human, 1'000'000);
  SolveRequest robust;
  robust.budget = task.human;
  const int t_rob = ExactSolver(task, robust).solve().value;
  ASSERT_FALSE(w.unbounded) << w.why_not;
  ASSERT_TRUE(w.value);
  EXPECT_GE(*w.value, t_rob);  // no robot beats the robust value
  // The worst human's episode reaches T_worst, and no random human exceeds it.
  ASSERT_TRUE(w.episode.end.terminated);
  EXPECT_EQ(w.episode.end.t, *w.value);
  const AssemblyEvaluation random = evaluate_assembly(run, "random", 2000, /*greedy=*/true, 3, 1'000'000, "test");
  EXPECT_EQ(random.completed, 2000);
  EXPECT_LE(random.worst, *w.value);
  const AssemblyEvaluation sloppy = evaluate_assembly(run, "sloppy:0.5", 500, true, 4, 1'000'000, "test");
  EXPECT_LE(sloppy.worst, *w.value);
  EXPECT_GT(sloppy.mean_mistakes, 0);
}

// The run's metrics without wall-clock fields.
std::string episode_lines(const fs::path& dir) {
  std::ifstream in(dir / run_files::kMetrics);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("\"episode\"") != std::string::npos) out += line + "\n";
  return out;
}

// Against the exact best response to itself, the robot learns to guarantee what the robust
// robot guarantees.
TEST(AssemblyTraining, AgainstTheWorstCaseHumanTheRobotReachesTRob) {
  const AssemblyTask task = assembly_from(testing::kGearboxAssembly);
  SolveRequest robust;
  robust.budget = task.human;
  const int t_rob = ExactSolver(task, robust).solve().value;
  ASSERT_EQ(t_rob, 30);
  const fs::path dir = fresh_dir("oracle");
  TrainConfig c = assembly_config("single", 40960);
  c.human = "worst-case";
  Trainer(c, testing::file_of(task), dir).run();
  TrainedRun run = load_trained_run(dir);
  const WorstCase w = learned_worst_case(run, task.human, 1'000'000);
  ASSERT_TRUE(w.value) << w.why_not;
  EXPECT_EQ(*w.value, t_rob);
}

// The exact programme as a teacher (train.teach, DAgger): against the worst-case human, with the
// robust-then-fast robot's moves as labels on the states the learner meets, 40,960 steps bring
// a generated 12-operation product's robot within 5% of T_rob (measured 57 against T_rob 56;
// the critical-path rule 59); the same run without the teacher stays far above (measured 68).
TEST(AssemblyTraining, TheExactTeacherBringsTheRobotNearTRob) {
  GeneratorSettings g;
  g.ops = 12;
  g.order_strength = 0.4;
  g.seed = 5;
  AgentAssignment who;
  who.seed = 5;
  const AssemblyTask task = to_assembly(generate_product(g), who);
  SolveRequest robust;
  robust.budget = task.human;
  const int t_rob = ExactSolver(task, robust).solve().value;
  ASSERT_EQ(t_rob, 56);
  int worst[2] = {0, 0};
  for (int teach : {0, 1}) {
    TrainConfig c = assembly_config("single", 40960, 2);
    c.human = "worst-case";
    c.oracle_every = 2;
    c.teach = teach;
    c.teach_until = 1;
    const fs::path dir = fresh_dir("teacher" + std::to_string(teach));
    Trainer(c, testing::file_of(task), dir).run();
    TrainedRun run = load_trained_run(dir);
    const WorstCase w = learned_worst_case(run, task.human, 1'000'000);
    ASSERT_TRUE(w.value) << w.why_not;
    worst[teach] = *w.value;
    // The network asked on two threads (copies of it): the same certificate.
    const WorstCase two = learned_worst_case(run, task.human, 1'000'000, 2);
    EXPECT_EQ(two.value, w.value);
    EXPECT_EQ(two.states, w.states);
  }
  EXPECT_LE(worst[1], 1.05 * t_rob);
  EXPECT_LT(worst[1], worst[0]);
}

TEST(AssemblyTraining, ResumeEqualsTheUninterruptedRun) {
  const AssemblyTask task = assembly_from(testing::kGearboxAssembly);
  for (const char* mode : {"single", "adversarial", "worst-case"}) {
    TrainConfig c = assembly_config(std::string(mode) == "adversarial" ? "adversarial" : "single", 8 * 16 * 32);
    if (std::string(mode) == "worst-case") c.human = mode, c.oracle_every = 2;  // refreshed across the checkpoint
    c.checkpoint_every = 3;
    c.schedule = "alternating";
    const fs::path whole = fresh_dir(std::string("whole_") + mode), parts = fresh_dir(std::string("parts_") + mode);
    Trainer(c, testing::file_of(task), whole).run();
    int calls = 0;
    ASSERT_TRUE(Trainer(c, testing::file_of(task), parts).run([&](const TrainProgress&) { return ++calls < 5; }).stopped);
    Trainer::resume(parts)->run();
    EXPECT_FALSE(episode_lines(whole).empty());
    EXPECT_EQ(episode_lines(whole), episode_lines(parts)) << mode;
    EXPECT_EQ(testing::file_bytes(whole / run_files::kPolicy), testing::file_bytes(parts / run_files::kPolicy)) << mode;
  }
}

TEST(AssemblyTraining, BadSettingsAreLocatedErrors) {
  const AssemblyTask task = assembly_from(testing::kGearboxAssembly);
  TrainConfig c = assembly_config("single", 512);
  c.human = "lazy";
  EXPECT_THROW(Trainer(c, testing::file_of(task), fresh_dir("bad_human")), InputError);
  c.human = "sloppy:2";
  EXPECT_THROW(Trainer(c, testing::file_of(task), fresh_dir("bad_p")), InputError);
  c.human = "cooperative";
  c.network = "cnn";
  const fs::path dir = fresh_dir("bad_net");
  EXPECT_THROW(Trainer(c, testing::file_of(task), dir), InputError);
  EXPECT_FALSE(fs::exists(dir));  // nothing written
}

}  // namespace
}  // namespace rarl
