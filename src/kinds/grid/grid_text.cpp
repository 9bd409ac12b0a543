#include "kinds/grid/grid_text.hpp"

#include <fmt/format.h>

#include "util/text_wrap.hpp"

#include <algorithm>

namespace rarl {
namespace {

constexpr const char* kReset = "\033[0m";
constexpr const char* kObstacle = "\033[100m";      // dark grey block: the paper's black cells
constexpr const char* kTerminal = "\033[30;106m";   // black on light cyan: the paper's light blue
constexpr const char* kRobot = "\033[1;31m";
constexpr const char* kHuman = "\033[1;32m";

std::string paint(const std::string& text, const char* style, bool color) {
  return color ? std::string(style) + text + kReset : text;
}

std::string format_reward(double v) { return fmt::format("{:+g}", v); }

std::string cell_text(const GridTask& t, int cell, bool color) {
  constexpr int kWidth = 6;
  if (!t.is_open(cell)) return color ? paint(std::string(kWidth, ' '), kObstacle, color) : fmt::format("{:>{}} ", "#", kWidth - 1);
  const StateId s = t.state_at(cell);
  std::string id = std::to_string(s);
  if (t.terminal(s)) id = (t.is_designated(s) ? "<" : "[") + id + (t.is_designated(s) ? ">" : "]");
  std::string marker = " ";
  const char* marker_style = nullptr;
  if (s == t.start.robot) marker = "R", marker_style = kRobot;
  if (s == t.start.human) marker = "H", marker_style = kHuman;
  const std::string padded = fmt::format("{:>{}}", id, kWidth - 1);
  const std::string body = t.terminal(s) ? paint(padded, kTerminal, color) : padded;
  return body + (marker_style ? paint(marker, marker_style, color) : marker);
}

}  // namespace

std::string draw_task(const GridTask& t, bool color) {
  std::string out;
  out += fmt::format("{} — {} x {} grid, {} states, {} terminals\n", t.name, t.rows, t.cols, t.num_states(),
                     t.terminals.size());
  if (!t.description.empty()) out += wrap(t.description, 92);
  out += "\n     ";
  for (int c = 0; c < t.cols; ++c) out += fmt::format("{:>5} ", c + 1);
  out += "\n";
  for (int r = 0; r < t.rows; ++r) {
    out += fmt::format("{:>4} ", r + 1);
    for (int c = 0; c < t.cols; ++c) out += cell_text(t, t.cell_index({r, c}), color);
    out += "\n";
  }
  out += fmt::format("\n  {} robot start (state {})   {} human start (state {})   [n] terminal   <n> designated terminal\n\n",
                     paint("R", kRobot, color), t.start.robot, paint("H", kHuman, color), t.start.human);

  out += "terminals (reward on first entry):\n";
  for (const auto& term : t.terminals) {
    const Cell at = t.cell_coords(t.cell_of(term.state));
    out += fmt::format("  {:>4}  row {:>2}, col {:>2}   robot {:>4}   human {:>4}{}\n", term.state, at.row + 1, at.col + 1,
                       format_reward(term.reward.robot), format_reward(term.reward.human),
                       t.is_designated(term.state) ? "   designated: ends a multi-agent episode" : "");
  }
  out += "rewards per action (robot / human):\n";
  for (const auto& [name, member] : kRewardEvents) {
    const PerAgent<double>& v = t.rewards.*member;
    out += fmt::format("  {:<10} {:>5} / {:<5}\n", name, format_reward(v.robot), format_reward(v.human));
  }
  const GridRules& r = t.rules;
  out += fmt::format(
      "rules:\n  turns {}, explored_by {}, collision_reward_to {}, episode_ends_when {},\n"
      "  robot_minus_human_fraction {}, max_steps {}\n",
      name_of(r.turns), name_of(r.explored_by), name_of(r.collision_reward_to), name_of(r.episode_ends_when),
      r.robot_minus_human_fraction, r.max_steps);
  if (!t.labels.empty()) {
    out += "labels (who should perform each transition):\n ";
    for (const auto& l : t.labels) out += fmt::format(" {}->{} {}", l.from, l.to, name_of(l.agent));
    out += "\n";
  }
  return out;
}

}  // namespace rarl
