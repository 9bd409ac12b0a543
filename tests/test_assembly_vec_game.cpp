// The batched assembly game equals N single games across auto-resets, decision for decision and
// mask for mask (test_kinds.cpp checks what every kind's batch must do: this is the assembly's
// own), a scripted human plays inside it, and the scripted humans keep to their budgets.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <random>
#include <set>

#include "assembly_tasks.hpp"
#include "kinds/assembly/assembly_game.hpp"
#include "kinds/assembly/assembly_humans.hpp"
#include "kinds/assembly/assembly_teacher.hpp"
#include "kinds/assembly/assembly_vec_game.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/baselines.hpp"
#include "kinds/assembly/solve/exact_solver.hpp"
#include "kinds/assembly/solve/plan.hpp"

namespace rarl {
namespace {

// A uniformly random legal action for every slot that decides, read from the batch's masks.
void random_actions(const BatchedGame& g, std::mt19937_64& rng, std::vector<int32_t>& actions) {
  const int slots = g.num_games() * g.num_agents(), A = g.num_actions();
  for (int k = 0; k < slots; ++k) {
    actions[k] = 0;
    if (!g.deciding()[k]) continue;
    std::vector<int32_t> legal;
    for (int a = 0; a < A; ++a)
      if (g.action_masks()[static_cast<size_t>(k) * A + a]) legal.push_back(a);
    ASSERT_FALSE(legal.empty());
    actions[k] = legal[rng() % legal.size()];
  }
}

void expect_batch_equals_singles(const AssemblyTask& task) {
  constexpr int kGames = 5, kSteps = 2000;
  AssemblyVecGame batch(task, kGames);
  std::vector<AssemblyGame> singles(kGames, AssemblyGame(task));
  const int obs = batch.observation_size(), A = batch.num_actions();
  std::vector<int32_t> actions(kGames * kNumAgents);
  std::mt19937_64 rng(7);
  int episodes = 0;
  for (int step = 0; step < kSteps; ++step) {
    random_actions(batch, rng, actions);
    if (::testing::Test::HasFatalFailure()) return;
    batch.step(actions);
    for (int i = 0; i < kGames; ++i) {
      AssemblyGame& g = singles[i];
      const AssemblyStepOutcome& out =
          g.step(action_at(actions[i * kNumAgents], task.size()), action_at(actions[i * kNumAgents + 1], task.size()));
      ASSERT_EQ(batch.terminated()[i], g.state().terminated);
      ASSERT_EQ(batch.truncated()[i], g.state().truncated);
      for (int a = 0; a < kNumAgents; ++a) {
        const size_t k = static_cast<size_t>(i) * kNumAgents + a;
        ASSERT_EQ(batch.rewards()[k], static_cast<float>(out.reward[a]));
        ASSERT_EQ(batch.acted()[k], out.acted[a]);
      }
      if (g.over()) {
        ++episodes;
        ASSERT_EQ(batch.episode_lengths()[i], g.state().steps);
        ASSERT_EQ(batch.episode_times()[i], g.state().t);
        for (Agent a : kAgents) {
          const size_t k = static_cast<size_t>(i) * kNumAgents + index_of(a);
          ASSERT_EQ(batch.episode_returns()[k], static_cast<float>(g.state().returns[index_of(a)]));
          const auto final_obs = batch.final_observations().subspan(k * obs, obs);
          const auto expected = g.observation(a);
          ASSERT_TRUE(std::equal(final_obs.begin(), final_obs.end(), expected.begin()));
        }
        g.reset();
      }
      for (Agent a : kAgents) {
        const size_t k = static_cast<size_t>(i) * kNumAgents + index_of(a);
        ASSERT_EQ(batch.deciding()[k], g.decides(a));
        const auto o = batch.observations().subspan(k * obs, obs), expected = g.observation(a);
        ASSERT_TRUE(std::equal(o.begin(), o.end(), expected.begin())) << "game " << i << " step " << step;
        const auto m = batch.action_masks().subspan(k * A, A), mask = g.mask(a);
        ASSERT_TRUE(std::equal(m.begin(), m.end(), mask.begin())) << "game " << i << " step " << step;
      }
    }
  }
  EXPECT_GT(episodes, 50);
}

// A batch of several products: each game draws a product per episode and plays it as a single
// game of that product would, its rows laid out as the largest product (padding 0 in the
// observation and the mask, the product's index last), actions given in the padded layout.
std::vector<float> padded_observation(const AssemblyGame& g, Agent a, int width, int product) {
  const int n = g.layout().n;
  const auto o = g.observation(a);
  std::vector<float> out(static_cast<size_t>(width) * kOpFeatures + kGlobalFeatures + 1, 0.0f);
  std::copy_n(o.begin(), n * kOpFeatures, out.begin());
  std::copy_n(o.begin() + n * kOpFeatures, kGlobalFeatures, out.begin() + width * kOpFeatures);
  out.back() = static_cast<float>(product);
  return out;
}

TEST(AssemblyVecGame, SeveralProductsEachPlayLikeASingleGame) {
  const std::vector<AssemblyTask> tasks = {testing::assembly_from(testing::kGearboxAssembly),
                                           testing::assembly_from(testing::kTwoChains)};
  std::vector<AssemblyProduct> products;
  for (const auto& t : tasks) products.push_back({std::make_shared<const AssemblyLayout>(t), nullptr});
  constexpr int kGames = 4;
  AssemblyVecGame batch(products, kGames, 3);
  const int width = std::max(tasks[0].size(), tasks[1].size());
  ASSERT_EQ(batch.observation_size(), width * kOpFeatures + kGlobalFeatures + 1);
  ASSERT_EQ(batch.num_actions(), num_assembly_actions(width));
  std::vector<std::unique_ptr<AssemblyGame>> singles;
  for (int i = 0; i < kGames; ++i) singles.push_back(std::make_unique<AssemblyGame>(tasks[batch.product(i)]));
  const int obs = batch.observation_size(), A = batch.num_actions();
  std::vector<int32_t> actions(kGames * kNumAgents);
  std::mt19937_64 rng(9);
  int episodes[2] = {0, 0};
  const auto to_product = [&](int32_t index) {  // a padded action as an action of the game's product
    return action_at(index, width);
  };
  for (int step = 0; step < 1500; ++step) {
    for (int i = 0; i < kGames; ++i) {
      const AssemblyGame& g = *singles[i];
      for (Agent a : kAgents) {
        const size_t k = static_cast<size_t>(i) * kNumAgents + index_of(a);
        ASSERT_EQ(batch.deciding()[k], g.decides(a));
        const std::vector<float> expected = padded_observation(g, a, width, batch.product(i));
        const auto o = batch.observations().subspan(k * obs, obs);
        for (int x = 0; x < obs; ++x) ASSERT_EQ(o[x], expected[x]) << "game " << i << " step " << step << " entry " << x << " agent " << index_of(a);
        const auto m = batch.action_masks().subspan(k * A, A);
        for (int x = 0; x < A; ++x) {
          const AssemblyAction act = to_product(x);
          const bool inside = act.op < g.layout().n;
          ASSERT_EQ(m[x], inside ? g.mask(a)[action_index(act, g.layout().n)] : uint8_t{0}) << "game " << i << " action " << x;
        }
      }
    }
    random_actions(batch, rng, actions);
    if (::testing::Test::HasFatalFailure()) return;
    batch.step(actions);
    for (int i = 0; i < kGames; ++i) {
      AssemblyGame& g = *singles[i];
      const int n = g.layout().n;
      g.step(to_product(actions[i * kNumAgents]), to_product(actions[i * kNumAgents + 1]));
      ASSERT_EQ(batch.terminated()[i], g.state().terminated);
      if (g.over()) {
        ASSERT_EQ(batch.episode_times()[i], g.state().t);
        const int ended = batch.product_of_entry(batch.episode_entries()[i]);
        ASSERT_EQ(tasks[ended].size(), n);
        ++episodes[ended];
        singles[i] = std::make_unique<AssemblyGame>(tasks[batch.product(i)]);  // the game's next product
      }
    }
  }
  EXPECT_GT(episodes[0], 20);
  EXPECT_GT(episodes[1], 20);
  // A snapshot carries each game's product.
  AssemblyVecGame copy(products, kGames, 77);
  copy.restore(batch.snapshot());
  for (int i = 0; i < kGames; ++i) EXPECT_EQ(copy.product(i), batch.product(i));
  EXPECT_TRUE(std::equal(copy.observations().begin(), copy.observations().end(), batch.observations().begin()));
}

// The teacher's labels are the robust-then-fast robot's moves in the batch's own action space:
// followed in a batch of two products with the cooperative human, every episode ends at that
// robot's makespan with the cooperative human, product by product.
TEST(AssemblyTeacher, ItsLabelsPlayTheRobustFastRobot) {
  const std::vector<AssemblyTask> tasks = {testing::assembly_from(testing::kGearboxAssembly),
                                           testing::assembly_from(testing::kTwoChains)};
  std::vector<AssemblyProduct> products;
  std::vector<int> expected;
  for (const auto& t : tasks) {
    products.push_back({std::make_shared<const AssemblyLayout>(t), make_scripted_human("cooperative", t)});
    SolveRequest r;
    r.budget = t.human;
    expected.push_back(*ExactSolver(t, r).solve().fastest_cooperative);
  }
  AssemblyVecGame batch(products, 4, 5);
  AssemblyTeacher teacher(tasks, "exact", 1'000'000);
  ASSERT_EQ(teacher.products_taught(), 2);
  std::vector<int32_t> expert(4), actions(4);
  int episodes = 0;
  for (int step = 0; step < 400; ++step) {
    teacher.label(batch, expert);
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(expert[i] >= 0, batch.deciding()[i] != 0) << "game " << i;
      actions[i] = std::max(expert[i], 0);
    }
    batch.step(actions);
    for (int i = 0; i < 4; ++i)
      if (batch.terminated()[i]) {
        const int product = batch.product_of_entry(batch.episode_entries()[i]);
        EXPECT_EQ(batch.episode_times()[i], expected[product]) << "product " << product;
        ++episodes;
      }
  }
  EXPECT_GT(episodes, 20);
}

// The critical-path teacher's labels are the rule's moves: followed with the cooperative human
// in a padded batch of the gearbox and two generated products of 40 and 120 operations (task
// times to 2,000 on the larger, one robot-only and one human-only operation in ten), every
// episode ends at the rule's own makespan with that human, product by product. The mixed
// teacher is the exact robot where the programme runs (the gearbox: 18, where the rule takes
// 19) and the rule on the others; the lookahead teacher, the rule with one step of lookahead
// where its worst case is searched within the limit (the gearbox, its moves as the solver's
// robot plays them), the rule on the others.
TEST(AssemblyTeacher, TheRuleTeachesWhereTheExactProgrammeDoesNot) {
  std::vector<AssemblyTask> tasks = {testing::assembly_from(testing::kGearboxAssembly)};
  for (const auto& [ops, max_time] : {std::pair{40, 30}, std::pair{120, 2000}}) {
    GeneratorSettings s;
    s.ops = ops;
    s.order_strength = 0.4;
    s.max_time = max_time;
    s.seed = static_cast<uint64_t>(ops);
    AgentAssignment who;
    who.human_only = who.robot_only = 0.1;
    who.seed = 7;
    tasks.push_back(to_assembly(generate_product(s), who));
  }
  std::vector<AssemblyProduct> products;
  std::vector<int> rule;
  for (const auto& t : tasks) {
    products.push_back({std::make_shared<const AssemblyLayout>(t), make_scripted_human("cooperative", t)});
    rule.push_back(cooperative_makespan(t, critical_path_rule(t)));
  }
  SolveRequest robust;
  robust.budget = tasks[0].human;
  const int fastest = *ExactSolver(tasks[0], robust).solve().fastest_cooperative;
  ASSERT_NE(fastest, rule[0]);
  const PriorityRule gearbox_rule = critical_path_rule(tasks[0]);
  SolveRequest lookahead;
  lookahead.objective = Objective::worst_case;
  lookahead.budget = tasks[0].human;
  lookahead.robot = &gearbox_rule;
  lookahead.lookahead = 1;
  ExactSolver looking(tasks[0], lookahead);
  const Chooser looking_robot = [&](const AssemblyGame& g, AssemblyAction) { return looking.fixed_robot(g); };
  const int looked = play(tasks[0], looking_robot, rule_chooser(cooperative_human_rule(tasks[0]), Agent::human)).end.t;
  ASSERT_NE(looked, rule[0]);  // 18 against 19: the labels tell the lookahead from the rule
  for (const char* kind : {"critical-path", "mixed", "lookahead"}) {
    std::vector<int> expected = rule;
    if (kind == std::string("mixed")) expected[0] = fastest;
    if (kind == std::string("lookahead")) expected[0] = looked;
    AssemblyVecGame batch(products, 6, 5);
    AssemblyTeacher teacher(tasks, kind, 20000);  // the gearbox within the limit, the others past it
    ASSERT_EQ(teacher.products_taught(), 3);
    std::vector<int32_t> expert(6), actions(6);
    std::set<int> played;
    for (int step = 0; step < 3000 && played.size() < 3; ++step) {
      teacher.label(batch, expert);
      for (int i = 0; i < 6; ++i) {
        ASSERT_EQ(expert[i] >= 0, batch.deciding()[i] != 0) << kind << ", game " << i;
        actions[i] = std::max(expert[i], 0);
      }
      batch.step(actions);
      for (int i = 0; i < 6; ++i)
        if (batch.terminated()[i]) {
          const int product = batch.product_of_entry(batch.episode_entries()[i]);
          EXPECT_EQ(batch.episode_times()[i], expected[product]) << kind << ", product " << product;
          played.insert(product);
        }
    }
    EXPECT_EQ(played.size(), 3u) << kind;
  }
  EXPECT_EQ(AssemblyTeacher(tasks, "exact", 20000).products_taught(), 1);
  EXPECT_EQ(AssemblyTeacher(tasks, "guided", 20000).products_taught(), 3);
}

// Humans mixed per game: entries that share a product's layout are one product (no padding, no
// product index), and each episode plays with the human its entry names: a robot that always
// takes its first legal move ends each entry's episodes at that human's own makespan.
TEST(AssemblyVecGame, HumansMixedPerGameEachPlayTheirOwnEpisodes) {
  const AssemblyTask task = testing::with_budget(testing::kGearboxAssembly, 0, 3);
  auto layout = std::make_shared<const AssemblyLayout>(task);
  const std::vector<std::string> specs = {"cooperative", "slow:1"};
  std::vector<AssemblyProduct> entries;
  for (const auto& s : specs) entries.push_back({layout, make_scripted_human(s, task)});
  const auto first_legal = [](const BatchedGame& b, std::vector<int32_t>& actions) {
    const int A = b.num_actions();
    for (int i = 0; i < b.num_games(); ++i) {
      const auto m = b.action_masks().subspan(static_cast<size_t>(i) * A, A);
      actions[i] = static_cast<int32_t>(std::find(m.begin(), m.end(), 1) - m.begin());
    }
  };
  // Each human alone: its makespan against that robot.
  std::vector<int> alone;
  for (const auto& e : entries) {
    AssemblyVecGame one(layout, 1, e.human, 1);
    std::vector<int32_t> a(1);
    while (!one.terminated()[0]) first_legal(one, a), one.step(a);
    alone.push_back(one.episode_times()[0]);
  }
  ASSERT_NE(alone[0], alone[1]) << "the test needs humans that make a difference";
  AssemblyVecGame batch(entries, 6, 11);
  EXPECT_EQ(batch.num_products(), 1);
  EXPECT_EQ(batch.observation_size(), assembly_observation_size(task.size()));
  std::vector<int32_t> actions(6);
  int episodes[2] = {0, 0};
  for (int step = 0; step < 600; ++step) {
    first_legal(batch, actions);
    batch.step(actions);
    for (int i = 0; i < 6; ++i)
      if (batch.terminated()[i]) {
        const int e = batch.episode_entries()[i];
        EXPECT_EQ(batch.product_of_entry(e), 0);
        EXPECT_EQ(batch.episode_times()[i], alone[e]) << specs[e];
        ++episodes[e];
      }
  }
  EXPECT_GT(episodes[0], 10);
  EXPECT_GT(episodes[1], 10);
}

// The curriculum: episodes started after draw_among_smallest(k) play only the k products of
// fewest operations (with every human of theirs), whatever order the products were given in.
TEST(AssemblyVecGame, ACurriculumDrawsTheSmallestProducts) {
  std::vector<AssemblyTask> tasks;
  for (int ops : {9, 4, 6}) {
    GeneratorSettings s;
    s.ops = ops;
    s.order_strength = 0.4;
    s.seed = static_cast<uint64_t>(ops);
    AgentAssignment who;
    tasks.push_back(to_assembly(generate_product(s), who));
  }
  std::vector<AssemblyProduct> entries;
  for (const auto& t : tasks) {
    auto layout = std::make_shared<const AssemblyLayout>(t);
    for (const char* h : {"cooperative", "random"}) entries.push_back({layout, make_scripted_human(h, t)});
  }
  AssemblyVecGame batch(entries, 8, 5);
  std::mt19937_64 rng(3);
  std::vector<int32_t> actions(8);
  const auto products_played = [&](int steps) {
    std::set<int> products, humans;
    for (int step = 0; step < steps; ++step) {
      random_actions(batch, rng, actions);
      batch.step(actions);
      for (int i = 0; i < 8; ++i)
        if (batch.terminated()[i] || batch.truncated()[i]) {
          products.insert(batch.product_of_entry(batch.episode_entries()[i]));
          humans.insert(batch.episode_entries()[i] % 2);
        }
    }
    EXPECT_EQ(humans.size(), 2u);
    return products;
  };
  batch.draw_among_smallest(1);
  batch.reset();
  EXPECT_EQ(products_played(400), (std::set<int>{1})) << "the 4-operation product alone";
  batch.draw_among_smallest(2);
  batch.reset();
  EXPECT_EQ(products_played(800), (std::set<int>{1, 2}));
  batch.draw_among_smallest(3);
  EXPECT_EQ(products_played(1200), (std::set<int>{0, 1, 2}));
}

TEST(AssemblyVecGame, EqualsSingleGames) {
  expect_batch_equals_singles(testing::with_budget(testing::kGearboxAssembly, 1, 2));
  expect_batch_equals_singles(testing::with_budget(testing::kTwoChains, 2, 1, "simultaneous"));
}

// With a scripted human the batch shows the robot alone, and each of its steps runs to the
// robot's next decision: N single games played with the same script, decision for decision.
TEST(AssemblyVecGame, AScriptedHumanPlaysInsideTheBatch) {
  for (const char* turns : {"alternating", "simultaneous"}) {
    const AssemblyTask task = testing::with_budget(testing::kGearboxAssembly, 1, 2, turns);
    auto layout = std::make_shared<const AssemblyLayout>(task);
    std::shared_ptr<const ScriptedHuman> human = make_scripted_human("sloppy:0.5", task);
    const int n = 4;
    AssemblyVecGame batch(layout, n, human, 77);
    ASSERT_EQ(batch.num_agents(), 1);
    std::vector<AssemblyGame> singles(n, AssemblyGame(layout));
    SplitMix64 script_rng(77), robot_rng(5);
    std::vector<int32_t> actions(n);
    int episodes = 0;
    // Plays the single game's human until the robot decides, as the batch does.
    auto settle = [&](AssemblyGame& g, double& reward) {
      while (!g.over() && !g.decides(Agent::robot)) {
        const AssemblyAction h = human->act({g.layout(), g.state(), g.view(), g.mask(Agent::human), {}}, script_rng);
        reward += g.step({}, h).reward[index_of(Agent::robot)];
      }
    };
    for (auto& g : singles) {
      double ignored = 0;
      settle(g, ignored);
    }
    for (int step = 0; step < 300; ++step) {
      for (int i = 0; i < n; ++i) {
        ASSERT_TRUE(batch.deciding()[i]);
        const auto mask = batch.action_masks().subspan(static_cast<size_t>(i) * layout->num_actions, layout->num_actions);
        ASSERT_TRUE(std::equal(mask.begin(), mask.end(), singles[i].mask(Agent::robot).begin()));
        const auto obs = batch.observations().subspan(static_cast<size_t>(i) * layout->obs_size, layout->obs_size);
        ASSERT_TRUE(std::equal(obs.begin(), obs.end(), singles[i].observation(Agent::robot).begin()));
        std::vector<int32_t> legal;
        for (int a = 0; a < layout->num_actions; ++a)
          if (mask[a]) legal.push_back(a);
        actions[i] = legal[robot_rng.below(legal.size())];
      }
      batch.step(actions);
      for (int i = 0; i < n; ++i) {
        AssemblyGame& g = singles[i];
        const AssemblyAction r = action_at(actions[i], layout->n);
        AssemblyAction h;
        if (g.decides(Agent::human)) h = human->act({g.layout(), g.state(), g.view(), g.mask(Agent::human), r}, script_rng);
        double reward = g.step(r, h).reward[index_of(Agent::robot)];
        settle(g, reward);
        EXPECT_FLOAT_EQ(batch.rewards()[i], static_cast<float>(reward));
        ASSERT_EQ(batch.terminated()[i], g.state().terminated);
        if (g.over()) {
          EXPECT_EQ(batch.episode_times()[i], g.state().t);
          EXPECT_FLOAT_EQ(batch.episode_returns()[i], static_cast<float>(-g.state().t));
          ++episodes;
          g.reset();
          double ignored = 0;
          settle(g, ignored);
        }
      }
    }
    EXPECT_GT(episodes, 20) << turns;
    // The snapshot carries the script's random state too: a copy restored from it plays on as
    // the batch does (its bytes are compared through what the games show, not the snapshot's own
    // bytes, which hold the structs' padding).
    AssemblyVecGame copy(layout, n, human, 1);
    copy.restore(batch.snapshot());
    for (int step = 0; step < 100; ++step) {
      for (int i = 0; i < n; ++i) {
        const auto mask = batch.action_masks().subspan(static_cast<size_t>(i) * layout->num_actions, layout->num_actions);
        std::vector<int32_t> legal;
        for (int a = 0; a < layout->num_actions; ++a)
          if (mask[a]) legal.push_back(a);
        actions[i] = legal[robot_rng.below(legal.size())];
      }
      batch.step(actions);
      copy.step(actions);
      ASSERT_TRUE(std::equal(batch.observations().begin(), batch.observations().end(), copy.observations().begin())) << step;
      ASSERT_TRUE(std::equal(batch.rewards().begin(), batch.rewards().end(), copy.rewards().begin())) << step;
    }
  }
}

TEST(ScriptedHumans, StayWithinTheirBudgetsAndDoWhatTheySay) {
  const AssemblyTask task = testing::with_budget(testing::kTwoChains, 2, 3);
  for (const char* spec : {"cooperative", "random", "sloppy", "sloppy:1", "slow", "slow:0.5"}) {
    const auto human = make_scripted_human(spec, task);
    SplitMix64 rng(3);
    int mistakes = 0, delays = 0;
    for (int e = 0; e < 200; ++e) {
      AssemblyGame g(task);
      while (!g.over()) {
        AssemblyAction h;
        if (g.decides(Agent::human)) {
          h = human->act({g.layout(), g.state(), g.view(), g.mask(Agent::human), {}}, rng);
          ASSERT_EQ(g.refusal(Agent::human, h), Refusal::none) << spec;
        }
        AssemblyAction r;  // the robot waits unless it can start something
        if (g.decides(Agent::robot)) {
          const auto m = g.mask(Agent::robot);
          for (int a = 1; a <= g.layout().n; ++a)
            if (m[a]) r = action_at(a, g.layout().n);
        }
        const AssemblyStepOutcome& o = g.step(r, h);
        for (int k = 0; k < o.count; ++k) {
          mistakes += o.records[k].event == AssemblyEvent::mistake;
          delays += o.records[k].event == AssemblyEvent::delay;
        }
      }
      EXPECT_TRUE(g.state().terminated) << spec;
    }
    // What each human used of its budgets (K = 2, D = 3) over the 200 episodes: all, some or none.
    const std::string s = spec;
    EXPECT_LE(mistakes, 200 * 2) << spec;
    EXPECT_LE(delays, 200 * 3) << spec;
    if (s == "cooperative") {
      EXPECT_EQ(mistakes + delays, 0);
    } else if (s == "sloppy:1") {
      EXPECT_EQ(mistakes, 200 * 2);  // its whole mistake budget, every episode
      EXPECT_EQ(delays, 0);
    } else if (s == "sloppy") {
      EXPECT_GT(mistakes, 0);  // P = 0.2: some of its budget
      EXPECT_LT(mistakes, 200 * 2);
      EXPECT_EQ(delays, 0);
    } else if (s == "slow") {
      EXPECT_EQ(delays, 200 * 3);  // P = 1: its whole delay budget, every episode
      EXPECT_EQ(mistakes, 0);
    } else if (s == "slow:0.5") {
      EXPECT_GT(delays, 0);
      EXPECT_LT(delays, 200 * 3);
      EXPECT_EQ(mistakes, 0);
    } else {
      ASSERT_EQ(s, "random");
      EXPECT_GT(mistakes, 0);
      EXPECT_GT(delays, 0);
    }
  }
  EXPECT_THROW(make_scripted_human("lazy", task), std::invalid_argument);
  EXPECT_THROW(make_scripted_human("sloppy:1.5", task), std::invalid_argument);
  EXPECT_THROW(make_scripted_human("cooperative:1", task), std::invalid_argument);
}

}  // namespace
}  // namespace rarl
