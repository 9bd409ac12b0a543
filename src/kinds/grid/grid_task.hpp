#pragma once
// The grid task of the paper: a validated, immutable description of the grid world (assembly
// states as cells, obstacles, terminals), the rewards of Table 1 and the rule settings of the
// game. Loaded from YAML by grid_loader.hpp; the paper's case study is the built-in default.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/agents.hpp"

namespace rarl {

using StateId = int32_t;  // a positive assembly-state id as written in the grid

// The rule settings; case-study.md marks each non-paper reading [chosen].
enum class ExploredBy : uint8_t { self, any };
enum class CollisionRewardTo : uint8_t { mover, both };
enum class EpisodeEndsWhen : uint8_t { all_done, any_done };

std::string_view name_of(ExploredBy v);
std::string_view name_of(CollisionRewardTo v);
std::string_view name_of(EpisodeEndsWhen v);

struct GridRules {
  Turns turns{};
  ExploredBy explored_by{};
  CollisionRewardTo collision_reward_to{};
  EpisodeEndsWhen episode_ends_when{};
  double robot_minus_human_fraction = 0;
  int max_steps = 1;
  bool operator==(const GridRules&) const = default;
};

// Table 1: the reward of each event of an agent's own action.
struct GridRewards {
  PerAgent<double> illegal, idle, move, explored, collision;
  bool operator==(const GridRewards&) const = default;
};

// Table 1's events in the task file's order and spelling.
inline constexpr std::pair<const char*, PerAgent<double> GridRewards::*> kRewardEvents[] = {
    {"illegal", &GridRewards::illegal}, {"idle", &GridRewards::idle}, {"move", &GridRewards::move},
    {"explored", &GridRewards::explored}, {"collision", &GridRewards::collision}};

struct Terminal {
  StateId state = 0;
  PerAgent<double> reward;  // paid on the agent's first entry in an episode
  bool operator==(const Terminal&) const = default;
};

// Figure 2's blue labels: which agent should perform a transition. Metadata only.
struct Label {
  StateId from = 0;
  StateId to = 0;
  Agent agent = Agent::robot;
  bool operator==(const Label&) const = default;
};

// A cell of the grid, 0-based inside the program (the CLI prints 1-based rows and columns).
struct Cell {
  int row = 0;
  int col = 0;
  bool operator==(const Cell&) const = default;
};

inline constexpr int kMaxGridSide = 64;

struct GridTask {
  std::string name;
  std::string description;
  int rows = 0;
  int cols = 0;
  std::vector<StateId> grid;  // row-major, rows * cols; 0 marks an obstacle
  std::vector<Terminal> terminals;
  std::vector<StateId> designated;  // terminals that end a multi-agent episode
  PerAgent<StateId> start;
  GridRewards rewards;
  GridRules rules;
  std::vector<Label> labels;

  bool operator==(const GridTask&) const = default;

  int num_cells() const { return rows * cols; }
  StateId state_at(int cell) const { return grid[cell]; }
  bool is_open(int cell) const { return grid[cell] != 0; }
  Cell cell_coords(int cell) const { return {cell / cols, cell % cols}; }
  int cell_index(Cell c) const { return c.row * cols + c.col; }

  // -1 when the state is not in the grid.
  int cell_of(StateId s) const;
  const Terminal* terminal(StateId s) const;
  bool is_designated(StateId s) const;
  const Label* label(StateId from, StateId to) const;
  int num_states() const;
};

}  // namespace rarl
