#pragma once
// A GridTask compiled for fast stepping: neighbour tables, per-cell terminal rewards and the
// constant observation channels, for one mode. Immutable and shared by all games of a batch.
#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "kinds/grid/grid_action.hpp"
#include "kinds/grid/grid_task.hpp"

namespace rarl {

// Who is on the grid (case-study.md, section 4).
enum class GridMode : uint8_t {
  single,        // the robot alone; entering any terminal ends the episode
  single_human,  // the human alone, for tests and pre-training a human model
  multi,         // both agents; only the designated terminals end anything
};
std::string_view name_of(GridMode m);
GridMode grid_mode_of(std::string_view name);  // "single", "single-human", "multi"; std::invalid_argument otherwise

// Observation channels (case-study.md, section 5).
enum Channel : int { kObstacles = 0, kSelf = 1, kOther = 2, kTerminals = 3 };
inline constexpr int kNumChannels = 4;
inline constexpr float kCurrentMark = 1.0f;
inline constexpr float kPathMark = 0.5f;
inline constexpr float kDesignatedMark = 1.0f;
inline constexpr float kOtherTerminalMark = 0.5f;

struct GridLayout {
  GridLayout(const GridTask& task, GridMode mode);

  GridTask task;
  GridMode mode;
  int rows, cols, cells;
  int visited_words;  // 64-bit words of one agent's visited-cell bitset
  int obs_size;       // kNumChannels * cells
  bool present[kNumAgents];
  int num_present;
  int start_cell[kNumAgents];
  std::vector<int16_t> move_target;      // [cell * kGridMoves + action]: the cell entered, or -1
  std::vector<uint8_t> ends_agent;       // [cell]: entering it makes the agent done
  std::vector<uint8_t> is_terminal;      // [cell]
  std::vector<double> terminal_reward;   // [agent * cells + cell]
  std::vector<float> static_channels;    // [kNumChannels * cells], kSelf and kOther zero
  std::vector<int16_t> open_non_terminal;  // cells an exploring start may use

  bool is_present(Agent a) const { return present[index_of(a)]; }
  // The present agents in slot order (robot first); batched buffers index agents by slot.
  std::vector<Agent> agents() const;
  // The observation entries that can differ between states: the self channel on open cells,
  // and the other channel there when the other agent is present. The rest (obstacles,
  // terminals, and every obstacle cell) are the same in every state of the task.
  std::vector<int32_t> varying_inputs() const;
};

}  // namespace rarl
