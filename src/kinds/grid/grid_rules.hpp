#pragma once
// The rules of the grid game (case-study.md, sections 2 to 6), written once. GridGame (one episode,
// owning its buffers) and GridVecGame (N games in flat buffers) both step through these functions,
// so a batch is N single games by construction. Nothing here allocates.
#include <cstdint>
#include <string>
#include <vector>

#include "kinds/grid/grid_action.hpp"
#include "kinds/grid/grid_layout.hpp"

namespace rarl {

// What happened in one agent's action; several may hold at once (move + explored + terminal).
enum GridEvent : uint8_t {
  kIllegal = 1 << 0,    // into an obstacle or off the grid; the agent stays
  kIdle = 1 << 1,       // the wait action
  kMove = 1 << 2,       // an admissible move into a free cell
  kExplored = 1 << 3,   // ... into a cell already explored (see rules.explored_by)
  kCollision = 1 << 4,  // into the other agent's cell (the agent stays), or received under `both`
  kTerminal = 1 << 5,   // first entry into a terminal this episode: its reward is paid
  kDone = 1 << 6,       // entered a terminal that ends the agent (it leaves the grid)
};

struct AgentState {
  int16_t cell = -1;   // -1 while off the grid (absent, or done and gone)
  bool active = false;  // on the grid and acting
  bool done = false;
  StateId last_terminal = 0;  // the last terminal entered this episode, 0 if none
};

struct GridEpisode {
  AgentState agent[kNumAgents];
  int32_t time_step = 0;  // time steps fully played
  bool terminated = false;
  bool truncated = false;
  double returns[kNumAgents] = {0, 0};
  double shaped_returns[kNumAgents] = {0, 0};

  bool over() const { return terminated || truncated; }
};

// One agent's record of a time step, as `rarl rollout` prints it.
struct GridRecord {
  bool acted = false;
  GridAction action = GridAction::wait;
  int16_t from = -1;
  int16_t to = -1;
  uint8_t events = 0;
  StateId terminal = 0;  // with kTerminal: the terminal's state id
  double reward = 0;
  double shaped_reward = 0;  // the robot's reward after adversarial shaping; else = reward
  bool terminated = false;   // the episode's status right after this record's action
  bool truncated = false;
};

struct GridStepOutcome {
  GridRecord agent[kNumAgents];  // indexed by Agent; records come human first
  bool terminated = false;
  bool truncated = false;
};

// The per-game buffers the rules read and write. An observation pointer may be null (that
// agent is absent, or the caller does not want observations); visited bitsets must not.
struct GridBuffers {
  float* observation[kNumAgents];  // each [kNumChannels][rows][cols], static channels written
  uint64_t* visited[kNumAgents];   // each GridLayout::visited_words words
};

// Starts a new episode with each present agent on its start cell, or on starts[agent] when
// given (exploring starts). Clears only what the last episode wrote: O(path length).
void reset_grid(const GridLayout& layout, GridEpisode& state, const GridBuffers& buffers,
                   const int* starts = nullptr);

// Plays one time step. actions[agent] is ignored for agents that do not act.
// Precondition: !state.over().
void step_grid(const GridLayout& layout, GridEpisode& state, const GridBuffers& buffers,
                  const GridAction actions[kNumAgents], GridStepOutcome& out);

// The events of a record as the command line and the service name them, in a fixed order:
// illegal, idle, move, explored, collision, terminal:ID, done.
std::vector<std::string> event_names(const GridRecord& rec);

}  // namespace rarl
