// The rules of case-study.md through the Game API: every row of Table 1, every rule setting,
// the edge cases of section 6 and the sanity figures of section 1.
#include <gtest/gtest.h>

#include <queue>

#include "game/game.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

using testing::state_of;
using testing::task_from;
using testing::workcell;

constexpr Action U = Action::up, D = Action::down, L = Action::left, R = Action::right, W = Action::wait;

const AgentRecord& robot_of(const StepOutcome& o) { return o.agent[index_of(Agent::robot)]; }
const AgentRecord& human_of(const StepOutcome& o) { return o.agent[index_of(Agent::human)]; }

// --- Table 1, row by row ---------------------------------------------------------------

TEST(Table1, IllegalIntoAnObstacleKeepsTheAgentInPlace) {
  Game g(workcell(), Mode::multi);
  const StepOutcome o = g.step(/*robot=*/L, /*human=*/R);
  EXPECT_EQ(robot_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -10);
  EXPECT_EQ(human_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 2);
}

TEST(Table1, IllegalOffTheGrid) {
  Game g(task_from(testing::kCorridor), Mode::multi);
  const StepOutcome o = g.step(U, R);  // robot at row 1 moves up, human at the last column right
  EXPECT_EQ(robot_of(o).events, kIllegal);
  EXPECT_EQ(human_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -10);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

TEST(Table1, Idle) {
  Game g(workcell(), Mode::multi);
  const StepOutcome o = g.step(W, W);
  EXPECT_EQ(robot_of(o).events, kIdle);
  EXPECT_EQ(human_of(o).events, kIdle);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -10);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

TEST(Table1, AdmissibleMove) {
  Game g(workcell(), Mode::multi);
  const StepOutcome o = g.step(U, D);  // robot 1 -> 3, human 2 -> 12
  EXPECT_EQ(robot_of(o).events, kMove);
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
  EXPECT_EQ(state_of(g, Agent::robot), 3);
  EXPECT_EQ(state_of(g, Agent::human), 12);
}

TEST(Table1, MoveIntoAnExploredCell) {
  Game g(workcell(), Mode::multi);
  g.step(U, D);  // robot 1 -> 3, human 2 -> 12
  const StepOutcome o = g.step(D, U);  // both back onto their own start cells
  EXPECT_EQ(robot_of(o).events, kMove | kExplored);
  EXPECT_EQ(human_of(o).events, kMove | kExplored);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1 + 0.5);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1 - 0.5);
}

TEST(Table1, CollisionPaysTheMover) {
  Game g(workcell(), Mode::multi);
  // Alternating: the human moves up into the robot, then the robot down into the human.
  const StepOutcome o = g.step(D, U);
  EXPECT_EQ(human_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, +1);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 2);

  const StepOutcome robot_only = g.step(D, W);
  EXPECT_EQ(robot_of(robot_only).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(robot_only).reward, +1);
  EXPECT_EQ(human_of(robot_only).events, kIdle);
  EXPECT_DOUBLE_EQ(human_of(robot_only).reward, -10);
}

// Single-agent shortest path to `target` as actions (breadth-first over open cells).
std::vector<Action> shortest_path(const Task& t, StateId from, StateId target) {
  const int start = t.cell_of(from), goal = t.cell_of(target);
  const Layout layout(t, Mode::multi);
  std::vector<int> parent(t.num_cells(), -1), via(t.num_cells(), -1);
  std::queue<int> q;
  q.push(start);
  parent[start] = start;
  while (!q.empty()) {
    const int c = q.front();
    q.pop();
    for (int a = 0; a < kNumMoves; ++a) {
      const int n = layout.move_target[c * kNumMoves + a];
      if (n < 0 || parent[n] >= 0) continue;
      // Alone on the grid every terminal ends the episode, so paths may not pass through one.
      if (n != goal && t.terminal(t.state_at(n))) continue;
      parent[n] = c;
      via[n] = a;
      q.push(n);
    }
  }
  std::vector<Action> path;
  for (int c = goal; c != start; c = parent[c]) path.insert(path.begin(), static_cast<Action>(via[c]));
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
  const Task t = workcell();
  const Mode mode = f.agent == Agent::robot ? Mode::single : Mode::single_human;
  const std::vector<Action> path = shortest_path(t, t.start[f.agent], f.terminal);
  EXPECT_EQ(path.size(), f.moves);
  Game g(t, mode);
  StepOutcome last;
  for (Action a : path) {
    ASSERT_FALSE(g.over());
    last = f.agent == Agent::robot ? g.step(a, W) : g.step(W, a);
  }
  const AgentRecord& rec = last.agent[index_of(f.agent)];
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
  const Task t = workcell();
  EXPECT_EQ(shortest_path(t, 1, 20), (std::vector<Action>{D, D, R, R, D, D, D}));
}

// --- rule settings -------------------------------------------------------------------

TEST(Rules, TerminalRewardIsPaidOncePerEpisode) {
  Game g(workcell(), Mode::multi);
  for (Action a : {U, U, U, U}) g.step(a, W);  // robot 1 -> 3 -> 4 -> 5 -> 6
  StepOutcome o = g.step(U, W);               // -> 7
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

TEST(Rules, ExploredBySelfOrAny) {
  // The robot steps onto the human's start cell, which the human has just left.
  for (const char* setting : {"self", "any"}) {
    Game g(workcell({{"rules.explored_by", setting}}), Mode::multi);
    const StepOutcome o = g.step(D, D);  // human 2 -> 12, then robot 1 -> 2
    const bool any = std::string(setting) == "any";
    EXPECT_EQ(robot_of(o).events, any ? (kMove | kExplored) : kMove) << setting;
    EXPECT_DOUBLE_EQ(robot_of(o).reward, any ? -0.5 : -1.0) << setting;
  }
}

TEST(Rules, CollisionRewardToBoth) {
  Game g(workcell({{"rules.collision_reward_to", "both"}}), Mode::multi);
  StepOutcome o = g.step(D, W);  // the robot moves into the waiting human
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, +1);
  EXPECT_EQ(human_of(o).events, kIdle | kCollision);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10 - 1);

  o = g.step(D, U);  // both collide in one step: each is paid once
  EXPECT_DOUBLE_EQ(robot_of(o).reward, +1);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
}

TEST(Rules, CollisionUnderMoverDoesNotTouchTheOther) {
  Game g(workcell(), Mode::multi);
  const StepOutcome o = g.step(D, W);
  EXPECT_EQ(human_of(o).events, kIdle);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

TEST(Rules, AlternatingTurnsTheHumanMovesFirst) {
  // Corridor 1 2 3: both step towards the middle cell 2. The human takes it; the robot collides.
  Game g(task_from(testing::kCorridor), Mode::multi);
  const StepOutcome o = g.step(R, L);
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_EQ(state_of(g, Agent::human), 2);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
}

TEST(Rules, SimultaneousIntoOneCellIsACollisionForBoth) {
  Game g(task_from(testing::kCorridor, {{"rules.turns", "simultaneous"}}), Mode::multi);
  const StepOutcome o = g.step(R, L);
  EXPECT_EQ(human_of(o).events, kCollision);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_DOUBLE_EQ(robot_of(o).reward, 1);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -1);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 3);
}

TEST(Rules, SimultaneousSwapIsACollisionForBoth) {
  Game g(workcell({{"rules.turns", "simultaneous"}}), Mode::multi);
  const StepOutcome o = g.step(D, U);  // robot 1 -> 2 while human 2 -> 1
  EXPECT_EQ(human_of(o).events, kCollision);
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_EQ(state_of(g, Agent::robot), 1);
  EXPECT_EQ(state_of(g, Agent::human), 2);
}

TEST(Rules, SimultaneousFollowIntoALeavingCellIsAMove) {
  Game g(workcell({{"rules.turns", "simultaneous"}}), Mode::multi);
  const StepOutcome o = g.step(D, D);  // robot 1 -> 2 as the human leaves 2 for 12
  EXPECT_EQ(robot_of(o).events, kMove);
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_EQ(state_of(g, Agent::robot), 2);
  EXPECT_EQ(state_of(g, Agent::human), 12);
}

TEST(Rules, SimultaneousIntoAStayingAgentIsACollisionForTheMoverOnly) {
  Game g(workcell({{"rules.turns", "simultaneous"}}), Mode::multi);
  const StepOutcome o = g.step(D, R);  // the human's move is illegal, so it stays on 2
  EXPECT_EQ(robot_of(o).events, kCollision);
  EXPECT_EQ(human_of(o).events, kIllegal);
  EXPECT_DOUBLE_EQ(human_of(o).reward, -10);
}

// The human walks the red path to 20 ahead of the robot: D R R D D D; the robot follows.
const std::vector<Action> kHumanToTwenty = {D, R, R, D, D, D};
const std::vector<Action> kRobotFollows = {D, D, R, R, D, D, D};

TEST(Rules, DoneAgentLeavesTheGridAndTheOtherFinishes) {
  Game g(workcell(), Mode::multi);
  StepOutcome o;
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

TEST(Rules, AnyDoneEndsTheEpisodeBeforeTheRobotActs) {
  Game g(workcell({{"rules.episode_ends_when", "any_done"}}), Mode::multi);
  StepOutcome o;
  for (size_t t = 0; t < kHumanToTwenty.size(); ++t) o = g.step(kRobotFollows[t], kHumanToTwenty[t]);
  EXPECT_TRUE(g.state().terminated);
  EXPECT_TRUE(human_of(o).terminated);
  EXPECT_FALSE(robot_of(o).acted);
  EXPECT_EQ(g.state().time_step, 6);
}

TEST(Rules, RobotMinusHumanFraction) {
  Game g(workcell({{"rules.robot_minus_human_fraction", "0.5"}}), Mode::multi);
  const StepOutcome o = g.step(U, R);  // robot moves (-1), human illegal (-10)
  EXPECT_DOUBLE_EQ(robot_of(o).reward, -1);
  EXPECT_DOUBLE_EQ(robot_of(o).shaped_reward, -1 - 0.5 * -10);
  EXPECT_DOUBLE_EQ(human_of(o).shaped_reward, human_of(o).reward);
}

TEST(Rules, NoShapingAlone) {
  Game g(workcell(), Mode::single);
  const StepOutcome o = g.step(W);
  EXPECT_DOUBLE_EQ(robot_of(o).shaped_reward, robot_of(o).reward);
  EXPECT_FALSE(human_of(o).acted);
}

TEST(Rules, TruncatedAfterMaxStepsWithOnlyTheLastRecordFlagged) {
  Game g(workcell({{"rules.max_steps", "3"}}), Mode::multi);
  g.step(W, W);
  g.step(W, W);
  const StepOutcome o = g.step(W, W);
  EXPECT_TRUE(g.state().truncated);
  EXPECT_FALSE(g.state().terminated);
  EXPECT_FALSE(human_of(o).truncated);  // the robot had still to act after the human
  EXPECT_TRUE(robot_of(o).truncated);
  EXPECT_THROW(g.step(W, W), std::logic_error);
}

TEST(Rules, TerminatingOnTheLastAllowedStepIsNotTruncation) {
  Game g(workcell({{"rules.max_steps", "7"}}), Mode::single);
  for (Action a : kRobotFollows) g.step(a);
  EXPECT_TRUE(g.state().terminated);
  EXPECT_FALSE(g.state().truncated);
}

TEST(Rules, SingleModeAnyTerminalEnds) {
  Game g(workcell(), Mode::single);
  for (Action a : {U, U, U, U, U}) g.step(a);
  const StepOutcome o = g.step(R);  // 7 -> 11
  EXPECT_EQ(robot_of(o).events, kMove | kTerminal | kDone);
  EXPECT_TRUE(g.state().terminated);
}

TEST(Rules, HumanAloneMode) {
  Game g(workcell(), Mode::single_human);
  EXPECT_FALSE(g.acts(Agent::robot));
  EXPECT_EQ(g.cell(Agent::robot), -1);
  const StepOutcome o = g.step(W, U);  // the cell of the absent robot is free
  EXPECT_EQ(human_of(o).events, kMove);
  EXPECT_EQ(state_of(g, Agent::human), 1);
  EXPECT_FALSE(robot_of(o).acted);
}

TEST(Rules, StartCellIsExploredFromTheFirstStep) {
  Game g(workcell(), Mode::single);
  g.step(U);
  const StepOutcome o = g.step(D);
  EXPECT_EQ(robot_of(o).events, kMove | kExplored);
}

TEST(Rules, DeterministicAcrossResets) {
  Game a(task_from(testing::kRoom), Mode::multi), b = a;
  const std::vector<std::pair<Action, Action>> script = {{R, U}, {U, L}, {R, D}, {D, D}, {D, W}};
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
