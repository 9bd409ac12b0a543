// The 4-channel observation of case-study.md section 5, checked cell by cell.
#include <gtest/gtest.h>

#include "kinds/grid/grid_game.hpp"
#include "test_tasks.hpp"

namespace rarl {
namespace {

using testing::workcell;

float at(const GridGame& g, Agent a, int channel, StateId s) {
  return g.observation(a)[channel * g.layout().cells + g.layout().task.cell_of(s)];
}

float at_cell(const GridGame& g, Agent a, int channel, int row, int col) {
  return g.observation(a)[channel * g.layout().cells + row * g.layout().cols + col];
}

TEST(GridObservation, ShapeAndStaticChannels) {
  const GridGame g(workcell(), GridMode::multi);
  EXPECT_EQ(g.observation(Agent::robot).size(), 4u * 15 * 7);
  EXPECT_EQ(at_cell(g, Agent::robot, kObstacles, 0, 0), 1.0f);
  EXPECT_EQ(at(g, Agent::robot, kObstacles, 1), 0.0f);
  // Multi-agent: 1 at the designated terminal, 0.5 at the other terminals.
  EXPECT_EQ(at(g, Agent::robot, kTerminals, 20), 1.0f);
  EXPECT_EQ(at(g, Agent::human, kTerminals, 10), 0.5f);
  EXPECT_EQ(at(g, Agent::human, kTerminals, 5), 0.0f);
  // Alone on the grid every terminal is designated.
  const GridGame alone(workcell(), GridMode::single);
  EXPECT_EQ(at(alone, Agent::robot, kTerminals, 10), 1.0f);
}

TEST(GridObservation, SelfAndOtherChannelsFollowThePaths) {
  GridGame g(workcell(), GridMode::multi);
  EXPECT_EQ(at(g, Agent::robot, kSelf, 1), 1.0f);
  EXPECT_EQ(at(g, Agent::robot, kOther, 2), 1.0f);
  EXPECT_EQ(at(g, Agent::human, kSelf, 2), 1.0f);
  EXPECT_EQ(at(g, Agent::human, kOther, 1), 1.0f);
  g.step(GridAction::up, GridAction::down);  // robot 1 -> 3, human 2 -> 12
  EXPECT_EQ(at(g, Agent::robot, kSelf, 1), 0.5f);
  EXPECT_EQ(at(g, Agent::robot, kSelf, 3), 1.0f);
  EXPECT_EQ(at(g, Agent::robot, kOther, 2), 0.5f);
  EXPECT_EQ(at(g, Agent::robot, kOther, 12), 1.0f);
  EXPECT_EQ(at(g, Agent::human, kOther, 3), 1.0f);
  EXPECT_EQ(at(g, Agent::human, kSelf, 12), 1.0f);
  float total = 0;
  for (float v : g.observation(Agent::robot).subspan(kSelf * g.layout().cells, g.layout().cells)) total += v;
  EXPECT_EQ(total, 1.5f);  // exactly the current cell and one earlier cell
}

TEST(GridObservation, DoneAgentKeepsItsPathButLosesItsCurrentMark) {
  GridGame g(workcell(), GridMode::multi);
  for (GridAction h : {GridAction::down, GridAction::right, GridAction::right, GridAction::down, GridAction::down, GridAction::down})
    g.step(GridAction::wait, h);
  ASSERT_FALSE(g.acts(Agent::human));
  EXPECT_EQ(at(g, Agent::robot, kOther, 20), 0.5f);
  EXPECT_EQ(at(g, Agent::robot, kOther, 19), 0.5f);
  EXPECT_EQ(at(g, Agent::human, kSelf, 20), 0.5f);
}

TEST(GridObservation, ResetClearsThePaths) {
  GridGame g(workcell(), GridMode::single);
  g.step(GridAction::up);
  g.step(GridAction::up);
  g.reset();
  const GridGame fresh(workcell(), GridMode::single);
  const auto a = g.observation(Agent::robot), b = fresh.observation(Agent::robot);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin()));
  // The absent human's image has no agent marks at all.
  for (float v : g.observation(Agent::robot).subspan(kOther * g.layout().cells, g.layout().cells)) EXPECT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace rarl
