// The rules of case-study.md through the GridGame API: every row of Table 1, every rule setting,
// the edge cases of section 6 and the sanity figures of section 1.
#include <gtest/gtest.h>

#include <queue>

#include "kinds/grid/grid_game.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

using testing::state_of;
using testing::task_from;
using testing::workcell;

constexpr GridAction U = GridAction::up, D = GridAction::down, L = GridAction::left, R = GridAction::right, W = GridAction::wait;

const GridRecord& robot_of(const GridStepOutcome& o) { return o.agent[index_of(Agent::robot)]; }
const GridRecord& human_of(const GridStepOutcome& o) { return o.agent[index_of(Agent::human)]; }

// --- Table 1, row by row ---------------------------------------------------------------

TEST(Table1, IllegalIntoAnObstacleKeepsTheAgentInPlace) {
  GridGame g(workcell(), GridMode::multi);
  const GridStepOutcome o = g.step(/*robot=*/L, /*human=*/R);
  EXPECT_EQ(robot_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -10);
  EXPECT_EQ(human_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 2);
}

TEST(Table1, IllegalOffTheGrid) {
  GridGame g(task_from(testing::kCorridor), GridMode::multi);
  const GridStepOutcome o = g.step(U, R);  // robot at row 1 moves up, human at the last column right
  EXPECT_EQ(robot_of(o).events, kIllegal);
  EXPECT_EQ(human_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -10);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

TEST(Table1, Idle) {
  GridGame g(workcell(), GridMode::multi);
  const GridStepOutcome o = g.step(W, W);
  EXPECT_EQ(robot_of(o).events, kIdle);
  EXPECT_EQ(human_of(o).events, kIdle);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -10);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

TEST(Table1, AdmissibleMove) {
  GridGame g(workcell(), GridMode::multi);
  const GridStepOutcome o = g.step(U, D);  // robot 1 -> 3, human 2 -> 12
  EXPECT_EQ(robot_of(o).events, kMove);
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
  EXPECT_EQ(state_of(g, Agent::robot), 3);
  EXPECT_EQ(state_of(g, Agent::human), 12);
}

TEST(Table1, MoveIntoAnExploredCell) {
  GridGame g(workcell(), GridMode::multi);
  g.step(U, D);  // robot 1 -> 3, human 2 -> 12
  const GridStepOutcome o = g.step(D, U);  // both back onto their own start cells
  EXPECT_EQ(robot_of(o).events, kMove | kExplored);
  EXPECT_EQ(human_of(o).events, kMove | kExplored);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1 + 0.5);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1 - 0.5);
}

TEST(Table1, CollisionPaysTheMover) {
  GridGame g(workcell(), GridMode::multi);
  // Alternating: the human moves up into the robot, then the robot down into the human.
  const GridStepOutcome o = g.step(D, U);
  EXPECT_EQ(human_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, +1);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 2);

  const GridStepOutcome robot_only = g.step(D, W);
  EXPECT_EQ(robot_of(robot_only).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(robot_only).reward, +1);
  EXPECT_EQ(human_of(robot_only).events, kIdle);
  EXPECT_DOUBLE_EQ(human_of(robot_only).reward, -10);
}

// Single-agent shortest path to `target` as actions (breadth-first over open cells).
std::vector<GridAction> shortest_path(const GridTask& t, StateId from, StateId target) {
  const int start = t.cell_of(from), goal = t.cell_of(target);
  const GridLayout layout(t, GridMode::multi);
  std::vector<int> parent(t.num_cells(), -1), via(t.num_cells(), -1);
  std::queue<int> q;
  q.push(start);
  parent[start] = start;
  while (!q.empty()) {
    const int c = q.front();
    q.pop();
    for (int a = 0; a < kGridMoves; ++a) {
      const int n = layout.move_target[c * kGridMoves + a];
      if (n < 0 || parent[n] >= 0) continue;
      // Alone on the grid every terminal ends the episode, so paths may not pass through one.
      if (n != goal && t.terminal(t.state_at(n))) continue;
      parent[n] = c;
      via[n] = a;
      q.push(n);
    }
  }
  std::vector<GridAction> path;
  for (int c = goal; c != start; c = parent[c]) path.insert(path.begin(), static_cast<GridAction>(via[c]));
  return path;
}

struct Figure {
  Agent agent;
  StateId terminal;
  size_t moves;
  double terminal_reward_record;  // the reward of the record entering the terminal
  double episode_return;
};

void PrintTo(const Figure& f, std::ostream* os) { *os << name_of(f.agent) << " to " << f.terminal; }

class SanityFigures : public ::testing::TestWithParam<Figure> {};

// case-study.md section 1: undiscounted return = terminal reward minus one per move, alone.
TEST_P(SanityFigures, ShortestPathReturns) {
  const Figure& f = GetParam();
  const GridTask t = workcell();
  const GridMode mode = f.agent == Agent::robot ? GridMode::single : GridMode::single_human;
  const std::vector<GridAction> path = shortest_path(t, t.start[f.agent], f.terminal);
  EXPECT_EQ(path.size(), f.moves);
  GridGame g(t, mode);
  GridStepOutcome last;
  for (GridAction a : path) {
    ASSERT_FALSE(g.over());
    last = f.agent == Agent::robot ? g.step(a, W) : g.step(W, a);
  }
  const GridRecord& rec = last.agent[index_of(f.agent)];
  EXPECT_EQ(rec.events, kMove | kTerminal | kDone);
  EXPECT_EQ(rec.terminal, f.terminal);
  EXPECT_DOUBLE_EQ(rec.reward, f.terminal_reward_record);
  EXPECT_TRUE(g.state().terminated);
  EXPECT_DOUBLE_EQ(g.state().returns[index_of(f.agent)], f.episode_return);
}

// The terminal rows of Table 1 are the record rewards: -1 for the move plus the terminal.
INSTANTIATE_TEST_SUITE_P(
    CaseStudy, SanityFigures,
    ::testing::Values(Figure{Agent::robot, 20, 7, -1 + 5, -2}, Figure{Agent::robot, 11, 6, -1 + 1, -5},
                      Figure{Agent::robot, 17, 7, -1 + 1, -6}, Figure{Agent::robot, 10, 8, -1 + 1, -7},
                      Figure{Agent::human, 10, 9, -1 + 5, -4}, Figure{Agent::human, 17, 6, -1 + 1, -5},
                      Figure{Agent::human, 20, 6, -1 + 1, -5}, Figure{Agent::human, 11, 7, -1 + 1, -6}));

TEST(Table1, RedPathIsSevenMoves) {
  const GridTask t = workcell();
  EXPECT_EQ(shortest_path(t, 1, 20), (std::vector<GridAction>{D, D, R, R, D, D, D}));
}

// --- rule settings -------------------------------------------------------------------

TEST(GridRules, TerminalRewardIsPaidOncePerEpisode) {
  GridGame g(workcell(), GridMode::multi);
  for (GridAction a : {U, U, U, U}) g.step(a, W);  // robot 1 -> 3 -> 4 -> 5 -> 6
  GridStepOutcome o = g.step(U, W);               // -> 7
  o = g.step(R, W);                           // -> 11, not designated in multi mode
  EXPECT_EQ(robot_of(o).events, kMove | kTerminal);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1 + 1);
  EXPECT_FALSE(g.over());
  g.step(L, W);
  o = g.step(R, W);  // back into 11: explored, no second payment
  EXPECT_EQ(robot_of(o).events, kMove | kExplored);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1 + 0.5);
  EXPECT_EQ(g.state().agent[0].last_terminal, 11);
}

TEST(GridRules, ExploredBySelfOrAny) {
  // The robot steps onto the human's start cell, which the human has just left.
  for (const char* setting : {"self", "any"}) {
    GridGame g(workcell({{"rules.explored_by", setting}}), GridMode::multi);
    const GridStepOutcome o = g.step(D, D);  // human 2 -> 12, then robot 1 -> 2
    const bool any = std::string(setting) == "any";
    EXPECT_EQ(robot_of(o).events, any ? (kMove | kExplored) : kMove) << setting;
    EXPECT_DOUBLE_EQ(robot_of(o).reward, any ? -0.5 : -1.0) << setting;
  }
}

TEST(GridRules, CollisionRewardToBoth) {
  GridGame g(workcell({{"rules.collision_reward_to", "both"}}), GridMode::multi);
  GridStepOutcome o = g.step(D, W);  // the robot moves into the waiting human
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, +1);
  EXPECT_EQ(human_of(o).events, kIdle | kCollision);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10 - 1);

  o = g.step(D, U);  // both collide in one step: each is paid once
  EXPECT_DOUBLE_EQ(robot_of(o).reward, +1);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
}

TEST(GridRules, CollisionUnderMoverDoesNotTouchTheOther) {
  GridGame g(workcell(), GridMode::multi);
  const GridStepOutcome o = g.step(D, W);
  EXPECT_EQ(human_of(o).events, kIdle);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

TEST(GridRules, AlternatingTurnsTheHumanMovesFirst) {
  // Corridor 1 2 3: both step towards the middle cell 2. The human takes it; the robot collides.
  GridGame g(task_from(testing::kCorridor), GridMode::multi);
  const GridStepOutcome o = g.step(R, L);
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_EQ(state_of(g, Agent::human), 2);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
}

TEST(GridRules, SimultaneousIntoOneCellIsACollisionForBoth) {
  GridGame g(task_from(testing::kCorridor, {{"rules.turns", "simultaneous"}}), GridMode::multi);
  const GridStepOutcome o = g.step(R, L);
  EXPECT_EQ(human_of(o).events, kCollision);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, 1);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 3);
}

TEST(GridRules, SimultaneousSwapIsACollisionForBoth) {
  GridGame g(workcell({{"rules.turns", "simultaneous"}}), GridMode::multi);
  const GridStepOutcome o = g.step(D, U);  // robot 1 -> 2 while human 2 -> 1
  EXPECT_EQ(human_of(o).events, kCollision);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 2);
}

TEST(GridRules, SimultaneousFollowIntoALeavingCellIsAMove) {
  GridGame g(workcell({{"rules.turns", "simultaneous"}}), GridMode::multi);
  const GridStepOutcome o = g.step(D, D);  // robot 1 -> 2 as the human leaves 2 for 12
  EXPECT_EQ(robot_of(o).events, kMove);
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_EQ(state_of(g, Agent::robot), 2);
  EXPECT_EQ(state_of(g, Agent::human), 12);
}

TEST(GridRules, SimultaneousIntoAStayingAgentIsACollisionForTheMoverOnly) {
  GridGame g(workcell({{"rules.turns", "simultaneous"}}), GridMode::multi);
  const GridStepOutcome o = g.step(D, R);  // the human's move is illegal, so it stays on 2
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_EQ(human_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

// The human walks the red path to 20 ahead of the robot: D R R D D D; the robot follows.
const std::vector<GridAction> kHumanToTwenty = {D, R, R, D, D, D};
const std::vector<GridAction> kRobotFollows = {D, D, R, R, D, D, D};

TEST(GridRules, DoneAgentLeavesTheGridAndTheOtherFinishes) {
  GridGame g(workcell(), GridMode::multi);
  GridStepOutcome o;
  for (size_t t = 0; t < kHumanToTwenty.size(); ++t) o = g.step(kRobotFollows[t], kHumanToTwenty[t]);
  EXPECT_EQ(human_of(o).events, kMove | kTerminal | kDone);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1 + 1);
  EXPECT_FALSE(human_of(o).terminated);  // the robot still acts
  EXPECT_FALSE(g.over());
  EXPECT_FALSE(g.acts(Agent::human));
  EXPECT_EQ(g.cell(Agent::human), -1);
  // While the human is done, the robot's shaped reward is its own.
  o = g.step(D, U);  // the human's action is ignored
  EXPECT_FALSE(human_of(o).acted);
  EXPECT_DOUBLE_EQ(human_of(o).reward, 0);
  EXPECT_EQ(robot_of(o).events, kMove | kTerminal | kDone);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, 4);
  EXPECT_DOUBLE_EQ(robot_of(o).shaped_reward, 4);
  EXPECT_TRUE(robot_of(o).terminated);
  EXPECT_TRUE(g.state().terminated);
  EXPECT_EQ(g.state().time_step, 7);
  EXPECT_DOUBLE_EQ(g.state().returns[index_of(Agent::robot)], -2);
  EXPECT_DOUBLE_EQ(g.state().returns[index_of(Agent::human)], -5);
  // Shaping: five robot steps against the human's -1, one against its 0, one after it is done.
  EXPECT_DOUBLE_EQ(g.state().shaped_returns[index_of(Agent::robot)], -2 + 0.1 * 5);
}

TEST(GridRules, AnyDoneEndsTheEpisodeBeforeTheRobotActs) {
  GridGame g(workcell({{"rules.episode_ends_when", "any_done"}}), GridMode::multi);
  GridStepOutcome o;
  for (size_t t = 0; t < kHumanToTwenty.size(); ++t) o = g.step(kRobotFollows[t], kHumanToTwenty[t]);
  EXPECT_TRUE(g.state().terminated);
  EXPECT_TRUE(human_of(o).terminated);
  EXPECT_FALSE(robot_of(o).acted);
  EXPECT_EQ(g.state().time_step, 6);
}

TEST(GridRules, RobotMinusHumanFraction) {
  GridGame g(workcell({{"rules.robot_minus_human_fraction", "0.5"}}), GridMode::multi);
  const GridStepOutcome o = g.step(U, R);  // robot moves (-1), human illegal (-10)
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1);
  EXPECT_DOUBLE_EQ(robot_of(o).shaped_reward, -1 - 0.5 * -10);
  EXPECT_DOUBLE_EQ(human_of(o).shaped_reward, human_of(o).reward);
}

TEST(GridRules, NoShapingAlone) {
  GridGame g(workcell(), GridMode::single);
  const GridStepOutcome o = g.step(W);
  EXPECT_DOUBLE_EQ(robot_of(o).shaped_reward, robot_of(o).reward);
  EXPECT_FALSE(human_of(o).acted);
}

TEST(GridRules, TruncatedAfterMaxStepsWithOnlyTheLastRecordFlagged) {
  GridGame g(workcell({{"rules.max_steps", "3"}}), GridMode::multi);
  g.step(W, W);
  g.step(W, W);
  const GridStepOutcome o = g.step(W, W);
  EXPECT_TRUE(g.state().truncated);
  EXPECT_FALSE(g.state().terminated);
  EXPECT_FALSE(human_of(o).truncated);  // the robot had still to act after the human
  EXPECT_TRUE(robot_of(o).truncated);
  EXPECT_THROW(g.step(W, W), std::logic_error);
}

TEST(GridRules, TerminatingOnTheLastAllowedStepIsNotTruncation) {
  GridGame g(workcell({{"rules.max_steps", "7"}}), GridMode::single);
  for (GridAction a : kRobotFollows) g.step(a);
  EXPECT_TRUE(g.state().terminated);
  EXPECT_FALSE(g.state().truncated);
}

TEST(GridRules, SingleModeAnyTerminalEnds) {
  GridGame g(workcell(), GridMode::single);
  for (GridAction a : {U, U, U, U, U}) g.step(a);
  const GridStepOutcome o = g.step(R);  // 7 -> 11
  EXPECT_EQ(robot_of(o).events, kMove | kTerminal | kDone);
  EXPECT_TRUE(g.state().terminated);
}

TEST(GridRules, HumanAloneMode) {
  GridGame g(workcell(), GridMode::single_human);
  EXPECT_FALSE(g.acts(Agent::robot));
  EXPECT_EQ(g.cell(Agent::robot), -1);
  const GridStepOutcome o = g.step(W, U);  // the cell of the absent robot is free
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_EQ(state_of(g, Agent::human), 1);
  EXPECT_FALSE(robot_of(o).acted);
}

TEST(GridRules, StartCellIsExploredFromTheFirstStep) {
  GridGame g(workcell(), GridMode::single);
  g.step(U);
  const GridStepOutcome o = g.step(D);
  EXPECT_EQ(robot_of(o).events, kMove | kExplored);
}

TEST(GridRules, DeterministicAcrossResets) {
  GridGame a(task_from(testing::kRoom), GridMode::multi), b = a;
  const std::vector<std::pair<GridAction, GridAction>> script = {{R, U}, {U, L}, {R, D}, {D, D}, {D, W}};
  double first = 0;
  for (int round = 0; round < 2; ++round) {
    a.reset();
    for (auto [r, h] : script)
      if (!a.over()) a.step(r, h);
    if (round == 0) first = a.state().returns[0];
  }
  for (auto [r, h] : script)
    if (!b.over()) b.step(r, h);
  EXPECT_DOUBLE_EQ(a.state().returns[0], first);
  EXPECT_DOUBLE_EQ(b.state().returns[0], first);
  EXPECT_DOUBLE_EQ(a.state().returns[1], b.state().returns[1]);
}

}  // namespace
}  // namespace rarl
