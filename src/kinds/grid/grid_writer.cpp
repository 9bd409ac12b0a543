// A GridTask written back as a complete task file (every key), e.g. into a run folder, so that
// evaluation and resumed training read exactly the task that training used.
#include <fmt/format.h>

#include "kinds/grid/grid_loader.hpp"
#include "util/yaml_reader.hpp"

namespace rarl {

namespace {
std::string pair(const PerAgent<double>& v) { return fmt::format("{{robot: {}, human: {}}}", v.robot, v.human); }
}  // namespace

std::string to_yaml(const GridTask& t) {
  std::string out;
  out += "name: " + yaml_quoted(t.name) + "\n";
  out += "description: " + yaml_quoted(t.description) + "\n";
  out += "grid:\n";
  for (int r = 0; r < t.rows; ++r) {
    std::string row;
    for (int c = 0; c < t.cols; ++c) {
      const StateId s = t.state_at(t.cell_index({r, c}));
      row += fmt::format("{}{:<3}", c ? " " : "", s ? std::to_string(s) : "#");
    }
    while (!row.empty() && row.back() == ' ') row.pop_back();
    out += "  - \"" + row + "\"\n";
  }
  out += "terminals:\n";
  for (const auto& term : t.terminals)
    out += fmt::format("  - {{state: {}, robot: {}, human: {}}}\n", term.state, term.reward.robot, term.reward.human);
  out += "designated: [";
  for (size_t i = 0; i < t.designated.size(); ++i) out += fmt::format("{}{}", i ? ", " : "", t.designated[i]);
  out += "]\n";
  out += fmt::format("start: {{robot: {}, human: {}}}\n", t.start.robot, t.start.human);
  out += "rewards:\n";
  for (const auto& [name, member] : kRewardEvents) out += fmt::format("  {}: {}\n", name, pair(t.rewards.*member));
  const GridRules& r = t.rules;
  out += fmt::format(
      "rules:\n  turns: {}\n  explored_by: {}\n  collision_reward_to: {}\n  episode_ends_when: {}\n"
      "  robot_minus_human_fraction: {}\n  max_steps: {}\n",
      name_of(r.turns), name_of(r.explored_by), name_of(r.collision_reward_to), name_of(r.episode_ends_when),
      r.robot_minus_human_fraction, r.max_steps);
  out += "labels:";
  if (t.labels.empty()) out += " []";
  out += "\n";
  for (const auto& l : t.labels) out += fmt::format("  - {{from: {}, to: {}, agent: {}}}\n", l.from, l.to, name_of(l.agent));
  return out;
}

}  // namespace rarl
