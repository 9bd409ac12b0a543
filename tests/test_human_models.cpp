// The human behaviour models on the case study, and the evaluation metrics of scripted play
// against hand-computed values.
#include <gtest/gtest.h>

#include <map>

#include "kinds/grid/grid_eval.hpp"
#include "kinds/grid/grid_humans.hpp"
#include "test_tasks.hpp"
#include "util/input_error.hpp"

namespace rarl {
namespace {

constexpr GridAction U = GridAction::up, D = GridAction::down, R = GridAction::right, W = GridAction::wait;

std::unique_ptr<GridHuman> model(const std::string& spec, uint64_t seed = 1) {
  return make_grid_human(spec, testing::workcell(), nullptr, true, seed, "--human");
}

// The human alone on the grid under a model: the states it visits until the episode ends.
std::vector<StateId> walk_alone(GridHuman& m, int max_steps = 50) {
  GridGame g(testing::workcell(), GridMode::single_human);
  std::vector<StateId> states = {2};
  for (int t = 0; t < max_steps && !g.over(); ++t) {
    const GridStepOutcome& o = g.step(W, m.act(g));
    const GridRecord& rec = o.agent[index_of(Agent::human)];
    if (rec.to != rec.from) states.push_back(g.layout().task.state_at(rec.to));
  }
  return states;
}

TEST(GridHumans, WrongTerminalWalksTheShortestPathToTen) {
  auto m = model("wrong-terminal");
  EXPECT_EQ(m->name(), "wrong-terminal:10");
  EXPECT_EQ(walk_alone(*m), (std::vector<StateId>{2, 1, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(walk_alone(*model("wrong-terminal:17")), (std::vector<StateId>{2, 12, 13, 14, 15, 16, 17}));
}

TEST(GridHumans, NoisyExpertWithoutNoiseTakesTheRedPath) {
  EXPECT_EQ(walk_alone(*model("noisy-expert:0")), (std::vector<StateId>{2, 12, 13, 14, 18, 19, 20}));
}

TEST(GridHumans, NoisyExpertTakesRandomActionsAtRateEpsilon) {
  auto m = model("noisy-expert:0.5", 7);
  const GridGame g(testing::workcell(), GridMode::multi);  // at state 2 the path says down
  int off_path = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) off_path += m->act(g) != D;
  // A random action differs from "down" with probability 4/5: 0.5 * 0.8 = 0.4.
  EXPECT_NEAR(static_cast<double>(off_path) / n, 0.4, 0.02);
}

TEST(GridHumans, RandomIsUniform) {
  auto m = model("random", 3);
  const GridGame g(testing::workcell(), GridMode::multi);
  std::map<GridAction, int> counts;
  for (int i = 0; i < 50000; ++i) ++counts[m->act(g)];
  ASSERT_EQ(counts.size(), 5u);
  for (const auto& [a, n] : counts) EXPECT_NEAR(n / 50000.0, 0.2, 0.01);
}

TEST(GridHumans, StubbornWaitsAndScriptedPlaysItsScript) {
  const GridGame g(testing::workcell(), GridMode::multi);
  auto stubborn = model("stubborn");
  for (int i = 0; i < 10; ++i) EXPECT_EQ(stubborn->act(g), W);
  auto scripted = model("scripted:DR");
  EXPECT_EQ(scripted->act(g), D);
  EXPECT_EQ(scripted->act(g), R);
  EXPECT_EQ(scripted->act(g), W);  // then waits
  scripted->reset();
  EXPECT_EQ(scripted->act(g), D);
}

TEST(GridHumans, BadSpecsAreInputErrors) {
  for (const char* spec : {"lazy", "noisy-expert:x", "noisy-expert:2", "wrong-terminal:12", "scripted:DX", "trained",
                           "yielding:0", "yielding:1.5", "turn-back:2"})
    EXPECT_THROW(model(spec), InputError) << spec;
}

// A robot that plays a fixed script, then waits.
GridChooser script(std::vector<GridAction> actions) {
  auto next = std::make_shared<size_t>(0);
  return [actions, next](const GridGame& g) {
    if (g.state().time_step == 0) *next = 0;
    return *next < actions.size() ? actions[(*next)++] : W;
  };
}

TEST(GridEvaluation, ThePapersOutcomeByScript) {
  auto human = model("scripted:DRRDDD");
  const GridEvaluation ev = evaluate_with_human(testing::workcell(), script({D, D, R, R, D, D, D}), *human, 3, true);
  EXPECT_DOUBLE_EQ(ev.completion_rate, 1.0);
  EXPECT_DOUBLE_EQ(ev.mean_steps_to_completion, 7);
  EXPECT_DOUBLE_EQ(ev.collisions_per_episode, 0);
  EXPECT_DOUBLE_EQ(ev.robot.mean_return, -2);  // six moves, then -1 + 5
  EXPECT_DOUBLE_EQ(ev.human.mean_return, -5);  // five moves, then -1 + 1
  EXPECT_EQ(ev.human.terminals.at(20), 3);
  EXPECT_EQ(ev.sequence, (std::vector<StateId>{1, 2, 12, 13, 14, 18, 19, 20}));
  ASSERT_EQ(ev.moves.size(), 13u);
  EXPECT_EQ(ev.moves[0].agent, Agent::human);  // the human moves first
  EXPECT_EQ(ev.moves[0].to, 12);
}

TEST(GridEvaluation, AStubbornHumanMeansADeadlockTheRobotIsPaidFor) {
  // The robot pushes down into the waiting human every step: 200 blocked moves at +1 each;
  // the human idles 200 times at -10.
  auto human = model("stubborn");
  const GridEvaluation ev = evaluate_with_human(testing::workcell(), [](const GridGame&) { return D; }, *human, 2, true);
  EXPECT_DOUBLE_EQ(ev.completion_rate, 0);
  EXPECT_DOUBLE_EQ(ev.collisions_per_episode, 200);
  EXPECT_DOUBLE_EQ(ev.robot.mean_return, 200);
  EXPECT_DOUBLE_EQ(ev.human.mean_return, -2000);
  EXPECT_EQ(ev.human.no_terminal, 2);
}

TEST(GridHumans, YieldingAndTurnBackHeadForTheWrongProductWhenNotBlocked) {
  EXPECT_EQ(model("yielding")->name(), "yielding:3");
  EXPECT_EQ(walk_alone(*model("yielding")), (std::vector<StateId>{2, 1, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(walk_alone(*model("turn-back")), (std::vector<StateId>{2, 1, 3, 4, 5, 6, 7, 8, 9, 10}));
}

// The robot waits at its start, state 1, on the human's way to the wrong product 10: the
// wrong-terminal human is blocked for ever; the yielding one gives way after three blocks, the
// turn-back one after one, and both reach the correct product 20. No episode completes (the
// robot never moves), and no agent ends at a wrong product.
TEST(GridEvaluation, BlockedHumansThatGiveWay) {
  const auto wait = [](const GridGame&) { return W; };
  for (const auto& [spec, blocks] : {std::pair{"yielding", 3}, std::pair{"yielding:5", 5}, std::pair{"turn-back", 1}}) {
    auto human = model(spec);
    const GridEvaluation ev = evaluate_with_human(testing::workcell(), wait, *human, 2, true);
    EXPECT_DOUBLE_EQ(ev.collisions_per_episode, blocks) << spec;
    EXPECT_EQ(ev.human.terminals.at(20), 2) << spec;
    EXPECT_DOUBLE_EQ(ev.wrong_product_rate, 0) << spec;
    EXPECT_DOUBLE_EQ(ev.completion_rate, 0) << spec;
  }
  auto stuck = model("wrong-terminal");
  const GridEvaluation ev = evaluate_with_human(testing::workcell(), wait, *stuck, 1, true);
  EXPECT_EQ(ev.human.no_terminal, 1);
  EXPECT_DOUBLE_EQ(ev.wrong_product_rate, 0);
  // The robot runs up the corridor ahead of it and turns off into 11; the human follows to 10:
  // every episode ends at wrong products.
  auto follower = model("wrong-terminal");
  const GridEvaluation away = evaluate_with_human(testing::workcell(), script({U, U, U, U, U, R}), *follower, 2, true);
  EXPECT_EQ(away.robot.terminals.at(11), 2);
  EXPECT_EQ(away.human.terminals.at(10), 2);
  EXPECT_DOUBLE_EQ(away.wrong_product_rate, 1.0);
}

TEST(GridEvaluation, HeadOnWithAWrongTerminalHuman) {
  // Human up into the robot (-1), robot down into the human (+1): both blocked every step.
  auto human = model("wrong-terminal");
  const GridEvaluation ev = evaluate_with_human(testing::workcell(), [](const GridGame&) { return D; }, *human, 1, true);
  EXPECT_DOUBLE_EQ(ev.collisions_per_episode, 400);
  EXPECT_DOUBLE_EQ(ev.robot.mean_return, 200);
  EXPECT_DOUBLE_EQ(ev.human.mean_return, -200);
}

}  // namespace
}  // namespace rarl
