#include "kinds/assembly/assembly_text.hpp"

#include <algorithm>
#include <numeric>

#include <fmt/format.h>

#include "kinds/assembly/solve/baselines.hpp"
#include "util/text_wrap.hpp"

namespace rarl {
namespace {

int arcs_of(const AssemblyTask& t) {
  int arcs = 0;
  for (const auto& op : t.operations) arcs += static_cast<int>(op.after.size());
  return arcs;
}

std::string plural(int n, const char* one, const char* many) { return fmt::format("{} {}", n, n == 1 ? one : many); }

std::string budget_text(const HumanBudget& b) {
  return fmt::format("{} (K), {} (D)", plural(b.mistakes, "mistake", "mistakes"), plural(b.delay, "delay unit", "delay units"));
}

std::string list_ids(const AssemblyTask& t, const std::vector<OpIndex>& ops, const char* sep = ", ") {
  std::string s;
  for (OpIndex x : ops) s += (s.empty() ? "" : sep) + t.op(x).id;
  return s.empty() ? "-" : s;
}

}  // namespace

std::string assembly_summary(const AssemblyTask& t) {
  return fmt::format("{}: assembly of {} ({} robot-only, {} human-only), {}, order strength {:.2f}, human budget K={} D={}",
                     t.name, plural(t.size(), "operation", "operations"), t.count_only(Agent::robot), t.count_only(Agent::human),
                     plural(arcs_of(t), "precedence arc", "precedence arcs"), order_strength(t), t.human.mistakes, t.human.delay);
}

std::string draw_assembly(const AssemblyTask& t) {
  std::string out = fmt::format("{} — assembly of {}, {}, order strength {:.2f}\n", t.name, plural(t.size(), "operation", "operations"),
                                plural(arcs_of(t), "precedence arc", "precedence arcs"), order_strength(t));
  if (!t.description.empty()) out += wrap(t.description, 96);
  if (!t.source.empty()) out += wrap("source: " + t.source, 96);
  size_t id_width = 9, after_width = 5;
  for (const auto& op : t.operations) {
    id_width = std::max(id_width, op.id.size());
    after_width = std::max(after_width, list_ids(t, op.after).size());
  }
  after_width = std::min<size_t>(after_width, 40);
  out += fmt::format("\n{:<{}}  {:<{}}  {:>5}  {:>5}  {:>6}\n", "operation", id_width, "after", after_width, "robot", "human", "rework");
  auto cell = [](int v) { return v > 0 ? std::to_string(v) : std::string("-"); };
  for (const auto& op : t.operations)
    out += fmt::format("{:<{}}  {:<{}}  {:>5}  {:>5}  {:>6}\n", op.id, id_width, list_ids(t, op.after), after_width,
                       cell(op.duration.robot), cell(op.duration.human), op.rework > 0 ? std::to_string(op.rework) : "own");

  // Levels: an operation sits one level below its deepest predecessor.
  std::vector<int> level(t.size(), 0);
  int levels = 0;
  for (OpIndex x : t.topological_order()) {
    for (OpIndex p : t.op(x).after) level[x] = std::max(level[x], level[p] + 1);
    levels = std::max(levels, level[x] + 1);
  }
  out += "\nprecedence levels (each operation after some operation of the level above):\n";
  for (int l = 0; l < levels; ++l) {
    std::vector<OpIndex> at;
    for (int x = 0; x < t.size(); ++x)
      if (level[x] == l) at.push_back(x);
    out += fmt::format("  {:>3}  {}\n", l + 1, list_ids(t, at));
  }

  // The critical path, each operation at its faster agent's duration.
  const std::vector<int> tail = tail_lengths(t);
  const auto succ = t.successors();
  std::vector<OpIndex> path;
  OpIndex x = static_cast<OpIndex>(std::max_element(tail.begin(), tail.end()) - tail.begin());
  while (true) {
    path.push_back(x);
    if (succ[x].empty()) break;
    x = *std::max_element(succ[x].begin(), succ[x].end(), [&](OpIndex a, OpIndex b) { return tail[a] < tail[b]; });
  }
  std::string lengths;
  for (OpIndex p : path) lengths += (lengths.empty() ? "" : " + ") + std::to_string(t.op(p).min_duration());
  out += fmt::format("\ncritical path: {} ({} = {} at the faster agent)\n", list_ids(t, path, " -> "),
                     path.size() > 12 ? std::to_string(path.size()) + " operations" : lengths, tail[path.front()]);
  int work = 0;
  for (const auto& op : t.operations) work += op.min_duration();
  out += fmt::format("total work at the faster agent: {}\n", work);
  std::vector<OpIndex> robot_only, human_only;
  for (int i = 0; i < t.size(); ++i) {
    if (!t.op(i).can(Agent::human)) robot_only.push_back(i);
    if (!t.op(i).can(Agent::robot)) human_only.push_back(i);
  }
  out += fmt::format("only the robot: {}; only the human: {}\n", list_ids(t, robot_only), list_ids(t, human_only));
  out += "human budget: " + budget_text(t.human) + "\n";
  out += fmt::format("rules: {} turns, {}, episodes end at t = {}\n", name_of(t.rules.turns),
                     t.rules.robot_hold ? "the robot may hold parts" : "no holds", t.rules.max_time);
  return out;
}

}  // namespace rarl
