#include "kinds/grid/grid_layout.hpp"

#include <stdexcept>
#include <string>

namespace rarl {

std::string_view name_of(GridMode m) {
  switch (m) {
    case GridMode::single: return "single";
    case GridMode::single_human: return "single-human";
    case GridMode::multi: return "multi";
  }
  return "?";
}

GridMode grid_mode_of(std::string_view name) {
  for (GridMode m : {GridMode::single, GridMode::single_human, GridMode::multi})
    if (name_of(m) == name) return m;
  throw std::invalid_argument("mode: expected 'multi', 'single' (the robot alone) or 'single-human', not '" +
                              std::string(name) + "'");
}

GridLayout::GridLayout(const GridTask& t, GridMode m)
    : task(t),
      mode(m),
      rows(t.rows),
      cols(t.cols),
      cells(t.rows * t.cols),
      visited_words((cells + 63) / 64),
      obs_size(kNumChannels * cells),
      present{m != GridMode::single_human, m != GridMode::single},
      num_present(m == GridMode::multi ? 2 : 1),
      start_cell{t.cell_of(t.start.robot), t.cell_of(t.start.human)},
      move_target(static_cast<size_t>(cells) * kGridMoves, -1),
      ends_agent(cells, 0),
      is_terminal(cells, 0),
      terminal_reward(static_cast<size_t>(kNumAgents) * cells, 0.0),
      static_channels(static_cast<size_t>(obs_size), 0.0f) {
  static constexpr int kDeltaRow[kGridMoves] = {-1, 1, 0, 0};
  static constexpr int kDeltaCol[kGridMoves] = {0, 0, -1, 1};
  for (int c = 0; c < cells; ++c) {
    const Cell at = t.cell_coords(c);
    if (!t.is_open(c)) {
      static_channels[kObstacles * cells + c] = 1.0f;
      continue;
    }
    for (int a = 0; a < kGridMoves; ++a) {
      const Cell n{at.row + kDeltaRow[a], at.col + kDeltaCol[a]};
      if (n.row < 0 || n.row >= rows || n.col < 0 || n.col >= cols) continue;
      if (t.is_open(t.cell_index(n))) move_target[c * kGridMoves + a] = static_cast<int16_t>(t.cell_index(n));
    }
    if (!t.terminal(t.state_at(c))) open_non_terminal.push_back(static_cast<int16_t>(c));
    if (const Terminal* term = t.terminal(t.state_at(c))) {
      // Alone on the grid every terminal ends the episode; together only the designated ones.
      const bool ends = mode != GridMode::multi || t.is_designated(term->state);
      is_terminal[c] = 1;
      ends_agent[c] = ends ? 1 : 0;
      for (Agent a : kAgents) terminal_reward[index_of(a) * cells + c] = term->reward[a];
      static_channels[kTerminals * cells + c] = ends ? kDesignatedMark : kOtherTerminalMark;
    }
  }
}

std::vector<Agent> GridLayout::agents() const {
  std::vector<Agent> out;
  for (Agent a : kAgents)
    if (is_present(a)) out.push_back(a);
  return out;
}

std::vector<int32_t> GridLayout::varying_inputs() const {
  std::vector<int32_t> v;
  const bool other = num_present > 1;
  for (int channel : {static_cast<int>(kSelf), static_cast<int>(kOther)}) {
    if (channel == kOther && !other) continue;
    for (int c = 0; c < cells; ++c)
      if (static_channels[kObstacles * cells + c] == 0.0f) v.push_back(channel * cells + c);
  }
  return v;
}

}  // namespace rarl
