// The graph policy (train.network: graph): its outputs follow the operations when they are
// renumbered, it never picks a masked action, one trained on a small product plays a
// 300-operation one to the end, and a run's robot played zero-shot on its own product is the
// run's robot.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <numeric>
#include <random>

#include "assembly_tasks.hpp"
#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_kind.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/baselines.hpp"
#include "rl/learner.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"
#include "temp_folder.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using testing::assembly_from;
using testing::file_of;

TrainConfig graph_config(int64_t steps = 512) {
  TrainConfig c;
  c.network = "graph";
  c.mode = "single";
  c.seed = 3;
  c.num_games = 16;
  c.rollout_steps = 32;
  c.total_steps = steps;
  c.checkpoint_every = 1000;
  return c;
}

AssemblyTask generated(int ops, uint64_t seed, int max_time = 10) {
  GeneratorSettings g;
  g.ops = ops;
  g.order_strength = 0.4;
  g.max_time = max_time;
  g.seed = seed;
  AgentAssignment who;
  who.human_only = 0.1;
  who.robot_only = 0.1;
  who.seed = seed;
  return to_assembly(generate_product(g), who);
}

std::unique_ptr<Learner> graph_learner(const AssemblyTask& task, const TrainConfig& c = graph_config()) {
  const TaskFile f = file_of(task);
  return make_learner(c, assembly_kind().network_input(f, c), assembly_kind().num_actions(f));
}

// The same product with its operations listed in another order: new index j is old perm[j].
AssemblyTask renumbered(const AssemblyTask& t, const std::vector<int>& perm) {
  std::vector<int> where(perm.size());
  for (size_t j = 0; j < perm.size(); ++j) where[perm[j]] = static_cast<int>(j);
  AssemblyTask r = t;
  for (size_t j = 0; j < perm.size(); ++j) {
    r.operations[j] = t.operations[perm[j]];
    for (OpIndex& p : r.operations[j].after) p = static_cast<OpIndex>(where[p]);
  }
  return r;
}

AssemblyAction mapped(AssemblyAction a, const std::vector<int>& where) {
  if (a.op >= 0) a.op = static_cast<OpIndex>(where[a.op]);
  return a;
}

TEST(GraphPolicy, RenumberingTheOperationsPermutesItsOutputs) {
  const AssemblyTask task = generated(12, 7);
  const int n = task.size();
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937_64(11));
  std::vector<int> where(n);
  for (int j = 0; j < n; ++j) where[perm[j]] = j;
  const AssemblyTask other = renumbered(task, perm);
  auto a = graph_learner(task), b = graph_learner(other);
  b->load_policy(a->save_policy());
  AssemblyGame g(task), h(other);
  std::mt19937_64 rng(5);
  int compared = 0;
  for (int step = 0; step < 40 && !g.over(); ++step) {
    for (Agent who : kAgents) {
      if (!g.decides(who) || who == Agent::human) continue;
      const Policy::Decision da = a->decide(g.observation(who), g.mask(who));
      const Policy::Decision db = b->decide(h.observation(who), h.mask(who));
      EXPECT_NEAR(da.value, db.value, 1e-5) << "step " << step;
      for (int i = 0; i < g.layout().num_actions; ++i) {
        const int j = action_index(mapped(action_at(i, n), where), n);
        EXPECT_NEAR(da.probabilities[i], db.probabilities[j], 1e-5) << "step " << step << " action " << i;
      }
      ++compared;
    }
    // The same random legal moves in both, by the rules.
    AssemblyAction act[2];
    for (Agent who : kAgents) {
      if (!g.decides(who)) continue;
      std::vector<int> legal;
      for (int i = 0; i < g.layout().num_actions; ++i)
        if (g.mask(who)[i]) legal.push_back(i);
      act[index_of(who)] = action_at(legal[rng() % legal.size()], n);
    }
    g.step(act[0], act[1]);
    h.step(mapped(act[0], where), mapped(act[1], where));
  }
  EXPECT_GT(compared, 5);
}

TEST(GraphPolicy, NeverPicksAMaskedAction) {
  const AssemblyTask task = generated(9, 3);
  auto learner = graph_learner(task);
  const int obs = assembly_observation_size(task.size()), A = num_assembly_actions(task.size()), n = 32;
  std::mt19937_64 rng(2);
  std::vector<float> observations(static_cast<size_t>(n) * obs);
  std::vector<uint8_t> masks(static_cast<size_t>(n) * A);
  std::vector<int32_t> chosen(n);
  std::vector<float> log_probs(n), values(n);
  for (int round = 0; round < 30; ++round) {
    for (float& x : observations) x = static_cast<float>(rng() % 1000) / 1000.0f;
    for (int i = 0; i < n; ++i) {
      std::fill_n(&masks[static_cast<size_t>(i) * A], A, 0);
      const int keep = 1 + static_cast<int>(rng() % A);
      for (int k = 0; k < keep; ++k) masks[static_cast<size_t>(i) * A + rng() % A] = 1;
    }
    for (bool greedy : {false, true}) {
      learner->act(observations, masks, n, greedy, chosen, log_probs, values);
      for (int i = 0; i < n; ++i) ASSERT_TRUE(masks[static_cast<size_t>(i) * A + chosen[i]]) << "round " << round;
    }
    const auto p = learner->probabilities(std::span(observations).first(obs), std::span(masks).first(A));
    for (int a = 0; a < A; ++a)
      if (!masks[a]) {
        EXPECT_EQ(p[a], 0.0f);
      }
  }
}

// A copy (for another thread) decides exactly as the original, its weights those loaded, and
// a certificate's batch spread over the two answers as each row asked alone.
TEST(GraphPolicy, ACopyDecidesAsTheOriginal) {
  const AssemblyTask task = generated(9, 4);
  auto learner = graph_learner(task);
  TrainConfig other = graph_config();
  other.seed = 9;
  learner->load_policy(graph_learner(task, other)->save_policy());  // weights no fresh network of its config has
  const std::unique_ptr<Policy> copy = learner->copy();
  const int obs = assembly_observation_size(task.size()), A = num_assembly_actions(task.size()), n = 96;
  std::mt19937_64 rng(8);
  std::vector<float> observations(static_cast<size_t>(n) * obs);
  for (float& x : observations) x = static_cast<float>(rng() % 1000) / 100.0f;
  std::vector<uint8_t> masks(static_cast<size_t>(n) * A, 0);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 4; ++k) masks[static_cast<size_t>(i) * A + rng() % A] = 1;
  for (int i = 0; i < 8; ++i) {
    const auto o = std::span(observations).subspan(static_cast<size_t>(i) * obs, obs);
    const auto m = std::span(masks).subspan(static_cast<size_t>(i) * A, A);
    const Policy::Decision a = learner->decide(o, m), b = copy->decide(o, m);
    EXPECT_EQ(a.value, b.value);
    EXPECT_EQ(a.probabilities, b.probabilities);
  }
  const ObservedPolicies spread = learned_policies_as_played(std::vector<Policy*>{learner.get(), copy.get()});
  std::vector<int32_t> actions(n, -1);
  spread(observations, masks, n, actions);
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(actions[i], learner->greedy_action(std::span(observations).subspan(static_cast<size_t>(i) * obs, obs),
                                                 std::span(masks).subspan(static_cast<size_t>(i) * A, A)))
        << "row " << i;
}

// One network, trained on a 6-operation product, plays a generated 300-operation one to the end
// (the shield: it cannot stall), each decision one forward pass of the same weights. (Times
// here run to 20: a robot's wait lasts one unit, so with times in the thousands an episode is
// hundreds of thousands of decisions, minutes of forward passes.)
TEST(GraphPolicy, TrainedOnASmallProductItPlaysA300OperationOne) {
  const fs::path dir = testing::temp_root() / "rarl_graph_small";
  fs::remove_all(dir);
  Trainer(graph_config(2048), file_of(assembly_from(testing::kGearboxAssembly)), dir).run();
  AssemblyTask big = generated(300, 9, 20);
  big.rules.max_time = 1'000'000;
  const TaskFile on = file_of(big);
  TrainedRun run = load_trained_run(dir, &on);
  EXPECT_EQ(assembly_task(run).size(), 300);
  const AssemblyEvaluation ev = evaluate_assembly(run, "cooperative", 1, /*greedy=*/true, 1, 1000, "test");
  EXPECT_EQ(ev.completed, 1);
  EXPECT_GT(ev.worst, 0);
}

// Zero-shot on the product it was trained on, a run's robot is the run's robot: the same
// episodes, move for move.
TEST(GraphPolicy, ZeroShotOnItsOwnProductIsTheRun) {
  const fs::path dir = testing::temp_root() / "rarl_graph_own";
  fs::remove_all(dir);
  const AssemblyTask task = assembly_from(testing::kGearboxAssembly);
  Trainer(graph_config(2048), file_of(task), dir).run();
  TrainedRun own = load_trained_run(dir);
  const TaskFile same = file_of(task);
  TrainedRun zero_shot = load_trained_run(dir, &same);
  for (const char* human : {"cooperative", "random", "sloppy:0.5"}) {
    const AssemblyEvaluation a = evaluate_assembly(own, human, 50, false, 4, 100000, "test");
    const AssemblyEvaluation b = evaluate_assembly(zero_shot, human, 50, false, 4, 100000, "test");
    EXPECT_EQ(a.completed, b.completed) << human;
    EXPECT_EQ(a.mean_makespan, b.mean_makespan) << human;
    EXPECT_EQ(a.worst, b.worst) << human;
    ASSERT_EQ(a.first.schedule.work.size(), b.first.schedule.work.size()) << human;
    for (size_t i = 0; i < a.first.schedule.work.size(); ++i) {
      const ScheduledWork &x = a.first.schedule.work[i], &y = b.first.schedule.work[i];
      EXPECT_TRUE(x.agent == y.agent && x.work == y.work && x.op == y.op && x.start == y.start && x.end == y.end) << human << " " << i;
    }
  }
}

// An MLP's weights are sized by the product: on another one it is a located error.
TEST(GraphPolicy, AnMlpRunOnAnotherProductIsALocatedError) {
  const fs::path dir = testing::temp_root() / "rarl_mlp_other";
  fs::remove_all(dir);
  TrainConfig c = graph_config(512);
  c.network = "mlp";
  Trainer(c, file_of(assembly_from(testing::kGearboxAssembly)), dir).run();
  const TaskFile other = file_of(generated(10, 1));
  try {
    load_trained_run(dir, &other);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("train.network: graph"), std::string::npos) << e.what();
  }
}

// Across products: one batch of the run's task and generated ones, an episode's product drawn
// per episode (the metrics say which), and a resumed run equal to the uninterrupted one.
TEST(GraphPolicy, TrainsAcrossProductsAndResumesExactly) {
  TrainConfig c = graph_config(6 * 16 * 32);
  c.generate = "ops=4..9,order-strength=0.2..0.5,count=5";
  c.checkpoint_every = 2;
  const TaskFile task = file_of(assembly_from(testing::kGearboxAssembly));
  const fs::path whole = testing::temp_root() / "rarl_across_whole", parts = testing::temp_root() / "rarl_across_parts";
  fs::remove_all(whole);
  fs::remove_all(parts);
  Trainer(c, task, whole).run();
  int calls = 0;
  ASSERT_TRUE(Trainer(c, task, parts).run([&](const TrainProgress&) { return ++calls < 3; }).stopped);
  Trainer::resume(parts)->run();
  EXPECT_EQ(testing::file_bytes(whole / run_files::kPolicy), testing::file_bytes(parts / run_files::kPolicy));
  std::set<int> seen;
  std::ifstream in(whole / run_files::kMetrics);
  for (std::string line; std::getline(in, line);) {
    const size_t at = line.find("\"product\":");
    if (at != std::string::npos) seen.insert(std::stoi(line.substr(at + 10)));
  }
  EXPECT_EQ(seen.size(), 6u) << "the task and 5 generated products";
  // Its robot plays each product it trained on, and any other.
  const TaskFile other = file_of(generated(15, 4));
  TrainedRun run = load_trained_run(whole, &other);
  EXPECT_EQ(evaluate_assembly(run, "cooperative", 1, true, 1, 1000, "test").completed, 1);
}

// Against the worst-case human across products, taught by the exact programme: each product's
// oracle answers the robot (the metrics log every refresh) and the teacher's labels are met.
TEST(GraphPolicy, TrainsAcrossProductsAgainstTheWorstCaseHumanWithTheTeacher) {
  TrainConfig c = graph_config(4 * 16 * 32);
  c.generate = "ops=4..7,order-strength=0.3,count=3";
  c.human = "worst-case";
  c.oracle_every = 2;
  c.teach = 1;
  c.teach_until = 1;
  const fs::path dir = testing::temp_root() / "rarl_across_oracle";
  fs::remove_all(dir);
  Trainer(c, file_of(assembly_from(testing::kGearboxAssembly)), dir).run();
  std::ifstream in(dir / run_files::kMetrics);
  int refreshes = 0, taught = 0;
  for (std::string line; std::getline(in, line);) {
    refreshes += line.find("\"type\":\"oracle\"") != std::string::npos;
    taught += line.find("charts/expert_agreement") != std::string::npos;
  }
  EXPECT_EQ(refreshes, 1);  // at iteration 2 (the first answer is set up at the start)
  EXPECT_EQ(taught, 4);
}

// The critical-path rule as a teacher (train.teacher: critical-path, DAgger) on 4 generated
// products of 20 to 30 operations, 10,240 steps: zero-shot, with the cooperative human, the
// generalist is within 3% of the rule's makespan on held-out products larger than any it saw,
// of 60 and 120 operations, and within 10% on one of 30.
TEST(GraphPolicy, TheRuleAsTeacherBringsTheGeneralistToTheRuleOnLargerProducts) {
  TrainConfig c = graph_config(10240);
  c.seed = 1;
  c.generate = "ops=20..30,order-strength=0.3..0.5,count=4";
  c.teach = 1;
  c.teacher = "critical-path";
  c.teach_until = 1;
  const fs::path dir = testing::temp_root() / "rarl_rule_teacher";
  fs::remove_all(dir);
  Trainer(c, file_of(assembly_from(testing::kGearboxAssembly)), dir).run();
  // Measured with seeds 1-4 (2026-12-24, the action space with await): on 60 and 120 operations
  // within 1% of the rule (152-152 and 326-329 against 152 and 326); on the 30-operation product,
  // of the training sizes, 104 / 96 / 104 / 104 against the rule's 96 (its order of starts is
  // imitated less well there); without the teacher (seeds 1, 2) +44% to +86% on all three.
  for (const auto& [ops, within] : {std::pair{30, 1.10}, {60, 1.03}, {120, 1.03}}) {
    const AssemblyTask product = generated(ops, static_cast<uint64_t>(ops));
    const TaskFile other = file_of(product);
    TrainedRun run = load_trained_run(dir, &other);
    const AssemblyEvaluation e = evaluate_assembly(run, "cooperative", 1, true, 1, 1000, "test");
    ASSERT_EQ(e.completed, 1) << ops << " operations";
    EXPECT_LE(e.worst, within * cooperative_makespan(product, critical_path_rule(product))) << ops << " operations";
  }
}

TEST(GraphPolicy, BadSettingsAcrossProductsAreLocatedErrors) {
  const TaskFile task = file_of(assembly_from(testing::kGearboxAssembly));
  const auto error_of = [&](TrainConfig c) -> std::string {
    try {
      Trainer(c, task, testing::temp_root() / "rarl_across_bad");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  TrainConfig c = graph_config();
  c.generate = "ops=4..9,order-strength=0.3";
  TrainConfig mlp = c;
  mlp.network = "mlp";
  EXPECT_NE(error_of(mlp).find("train.network: graph"), std::string::npos) << error_of(mlp);
  TrainConfig adversarial = c;
  adversarial.mode = "adversarial";
  EXPECT_NE(error_of(adversarial).find("a human it does not learn from"), std::string::npos) << error_of(adversarial);
  for (const char* spec : {"ops=9..4,order-strength=0.3", "ops=5", "ops=5,order-strength=2", "ops=five,order-strength=0.3",
                           "size=5,order-strength=0.3"}) {
    TrainConfig bad = c;
    bad.generate = spec;
    EXPECT_NE(error_of(bad).find("train.generate"), std::string::npos) << spec << ": " << error_of(bad);
  }
  TrainConfig missing = graph_config();
  missing.products = "no/such/task.yaml";
  EXPECT_NE(error_of(missing).find("no/such/task.yaml"), std::string::npos) << error_of(missing);
}

}  // namespace
}  // namespace rarl
