#include "game/layout.hpp"

namespace rarl {

std::string_view name_of(Mode m) {
  switch (m) {
    case Mode::single: return "single";
    case Mode::single_human: return "single-human";
    case Mode::multi: return "multi";
  }
  return "?";
}

Layout::Layout(const Task& t, Mode m)
    : task(t),
      mode(m),
      rows(t.rows),
      cols(t.cols),
      cells(t.rows * t.cols),
      visited_words((cells + 63) / 64),
      obs_size(kNumChannels * cells),
      present{m != Mode::single_human, m != Mode::single},
      num_present(m == Mode::multi ? 2 : 1),
      start_cell{t.cell_of(t.start.robot), t.cell_of(t.start.human)},
      move_target(static_cast<size_t>(cells) * kNumMoves, -1),
      ends_agent(cells, 0),
      is_terminal(cells, 0),
      terminal_reward(static_cast<size_t>(kNumAgents) * cells, 0.0),
      static_channels(static_cast<size_t>(obs_size), 0.0f) {
  static constexpr int kDeltaRow[kNumMoves] = {-1, 1, 0, 0};
  static constexpr int kDeltaCol[kNumMoves] = {0, 0, -1, 1};
  for (int c = 0; c < cells; ++c) {
    const Cell at = t.cell_coords(c);
    if (!t.is_open(c)) {
      static_channels[kObstacles * cells + c] = 1.0f;
      continue;
    }
    for (int a = 0; a < kNumMoves; ++a) {
      const Cell n{at.row + kDeltaRow[a], at.col + kDeltaCol[a]};
      if (n.row < 0 || n.row >= rows || n.col < 0 || n.col >= cols) continue;
      if (t.is_open(t.cell_index(n))) move_target[c * kNumMoves + a] = static_cast<int16_t>(t.cell_index(n));
    }
    if (!t.terminal(t.state_at(c))) open_non_terminal.push_back(static_cast<int16_t>(c));
    if (const Terminal* term = t.terminal(t.state_at(c))) {
      // Alone on the grid every terminal ends the episode; together only the designated ones.
      const bool ends = mode != Mode::multi || t.is_designated(term->state);
      is_terminal[c] = 1;
      ends_agent[c] = ends ? 1 : 0;
      for (Agent a : kAgents) terminal_reward[index_of(a) * cells + c] = term->reward[a];
      static_channels[kTerminals * cells + c] = ends ? kDesignatedMark : kOtherTerminalMark;
    }
  }
}

std::vector<Agent> Layout::agents() const {
  std::vector<Agent> out;
  for (Agent a : kAgents)
    if (is_present(a)) out.push_back(a);
  return out;
}

std::vector<int32_t> Layout::varying_inputs() const {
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
