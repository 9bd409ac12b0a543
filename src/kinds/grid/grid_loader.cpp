#include "kinds/grid/grid_loader.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <queue>

#include "core/task_file.hpp"
#include "util/text_file.hpp"
#include "util/yaml_reader.hpp"

namespace rarl {
namespace {

const std::vector<std::string>& all_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"kind", "name", "description", "grid", "terminals", "terminals[].state",
                                  "terminals[].robot", "terminals[].human", "designated", "start",
                                  "start.robot", "start.human", "rewards"};
    for (const char* event : {"illegal", "idle", "move", "explored", "collision"}) {
      k.push_back(std::string("rewards.") + event);
      k.push_back(std::string("rewards.") + event + ".robot");
      k.push_back(std::string("rewards.") + event + ".human");
    }
    for (const char* rule : {"turns", "explored_by", "collision_reward_to", "episode_ends_when",
                             "robot_minus_human_fraction", "max_steps"})
      k.push_back(std::string("rules.") + rule);
    k.insert(k.end(), {"rules", "labels", "labels[].from", "labels[].to", "labels[].agent"});
    return k;
  }();
  return keys;
}

constexpr long long kMaxStateId = 999'999'999;

// Where a value of the finished task came from, for checks that compare several values.
struct Marks {
  std::map<StateId, Location> terminal;
  std::vector<Location> designated;
  PerAgent<Location> start;
};

struct GridToken {
  std::string text;
  int offset = 0;  // characters from the start of the row string
};

std::vector<GridToken> split_row(const std::string& row) {
  std::vector<GridToken> out;
  size_t i = 0;
  while (i < row.size()) {
    while (i < row.size() && std::isspace(static_cast<unsigned char>(row[i]))) ++i;
    const size_t begin = i;
    while (i < row.size() && !std::isspace(static_cast<unsigned char>(row[i]))) ++i;
    if (i > begin) out.push_back({row.substr(begin, i - begin), static_cast<int>(begin)});
  }
  return out;
}

class TaskParser {
 public:
  TaskParser(const YamlReader& reader, const YAML::Node& root, const GridTask* defaults)
      : r_(reader), root_(root), defaults_(defaults) {}

  GridTask parse() {
    r_.expect_map(root_, "");
    // A task with its own grid names its own states, so the case study's terminals, starts
    // and labels mean nothing there: they must be given.
    const bool own_grid = root_["grid"].IsDefined();
    const GridTask* layout_defaults = own_grid ? nullptr : defaults_;

    if (const YAML::Node kind = root_["kind"]; kind.IsDefined())
      r_.choice<int>(kind, "kind", {{"grid", 0}});  // `kind: assembly` files go to assembly_loader
    GridTask t;
    t.name = optional_text("name", defaults_ ? &defaults_->name : nullptr);
    t.description = optional_text("description", defaults_ ? &defaults_->description : nullptr);
    if (t.name.empty()) r_.fail(root_["name"], "name", "name is empty", "expected a short name for the task");
    parse_grid(t, layout_defaults);
    parse_terminals(t, layout_defaults);
    parse_designated(t, layout_defaults);
    parse_start(t, layout_defaults);
    parse_rewards(t);
    parse_rules(t);
    parse_labels(t, own_grid ? nullptr : defaults_);
    check_reachable(t);
    return t;
  }

 private:
  // The node for `key` of the top level, or a missing-key error when there is no default.
  YAML::Node required(const YAML::Node& map, std::string_view parent, std::string_view key) const {
    const YAML::Node n = map[std::string(key)];
    if (!n.IsDefined()) {
      const bool own_grid = parent.empty() && root_["grid"].IsDefined() && defaults_ != nullptr;
      r_.fail(map, join_path(parent, key), "missing key '" + join_path(parent, key) + "'",
              own_grid ? "a task with its own grid must give terminals, designated and start"
                       : "expected " + join_path(parent, key) + ": ...");
    }
    return n;
  }

  std::string optional_text(std::string_view key, const std::string* fallback) {
    if (!root_[std::string(key)].IsDefined() && fallback) return *fallback;
    return r_.text(required(root_, "", key), key);
  }

  void parse_grid(GridTask& t, const GridTask* defaults) {
    if (!root_["grid"].IsDefined() && defaults) {
      t.rows = defaults->rows;
      t.cols = defaults->cols;
      t.grid = defaults->grid;
      return;
    }
    const YAML::Node grid = required(root_, "", "grid");
    r_.expect_list(grid, "grid", "row strings such as \"#  1  2  #\"");
    if (grid.size() == 0) r_.fail(grid, "grid", "grid has no rows", "expected at least one row string");
    if (grid.size() > kMaxGridSide)
      r_.fail(grid, "grid", "grid has " + std::to_string(grid.size()) + " rows",
              "expected at most " + std::to_string(kMaxGridSide));
    std::map<StateId, std::pair<int, int>> seen;  // id -> (row, col), 1-based
    t.rows = static_cast<int>(grid.size());
    for (size_t i = 0; i < grid.size(); ++i) {
      const YAML::Node row = grid[i];
      const std::string path = item_path("grid", i);
      if (!row.IsScalar())
        r_.fail(row, path, "grid row " + std::to_string(i + 1) + " is " + describe_type(row),
                "expected a string of tokens such as \"#  1  2  #\"");
      const std::vector<GridToken> tokens = split_row(row.Scalar());
      if (tokens.empty())
        r_.fail(row, path, "grid row " + std::to_string(i + 1) + " is empty", "expected '#' or state ids separated by spaces");
      if (i == 0) {
        t.cols = static_cast<int>(tokens.size());
        if (t.cols > kMaxGridSide)
          r_.fail(row, path, "grid row 1 has " + std::to_string(t.cols) + " cells",
                  "expected at most " + std::to_string(kMaxGridSide) + " columns");
      } else if (static_cast<int>(tokens.size()) != t.cols) {
        r_.fail(row, path,
                "grid row " + std::to_string(i + 1) + " has " + std::to_string(tokens.size()) +
                    " cells but row 1 has " + std::to_string(t.cols),
                "expected every row to have the same number of cells");
      }
      for (size_t j = 0; j < tokens.size(); ++j) {
        const GridToken& tok = tokens[j];
        const Location at = token_location(row, path, tok.offset);
        const std::string cell = "row " + std::to_string(i + 1) + ", col " + std::to_string(j + 1);
        if (tok.text == "#") {
          t.grid.push_back(0);
          continue;
        }
        const bool digits = std::all_of(tok.text.begin(), tok.text.end(), [](char c) { return c >= '0' && c <= '9'; });
        long long id = 0;
        const auto [end, ec] = std::from_chars(tok.text.data(), tok.text.data() + tok.text.size(), id);
        if (!digits || ec != std::errc() || id < 1 || id > kMaxStateId)
          throw InputError(at, "grid cell " + cell + " is '" + tok.text + "'",
                           "expected '#' for an obstacle or a positive integer state id");
        const auto state = static_cast<StateId>(id);
        if (auto [it, fresh] = seen.emplace(state, std::pair{int(i + 1), int(j + 1)}); !fresh)
          throw InputError(at,
                           "state " + tok.text + " appears twice in the grid: at row " + std::to_string(it->second.first) +
                               ", col " + std::to_string(it->second.second) + " and at " + cell,
                           "expected each state id once");
        t.grid.push_back(state);
      }
    }
  }

  // A grid token's own column, so the message points at the bad cell, not at its row.
  Location token_location(const YAML::Node& row, std::string_view path, int offset) const {
    Location at = r_.where(row, path);
    if (at.line > 0) at.column += offset + (row.Tag() == "!" ? 1 : 0);
    return at;
  }

  StateId grid_state(const YAML::Node& n, std::string_view path, const GridTask& t, std::string_view role) const {
    const StateId s = static_cast<StateId>(r_.integer(n, path, 1, kMaxStateId, "a positive integer state id"));
    if (t.cell_of(s) < 0)
      r_.fail(n, path, std::string(role) + " " + std::to_string(s) + " is not a state of the grid",
              "expected one of the grid's state ids");
    return s;
  }

  void parse_terminals(GridTask& t, const GridTask* defaults) {
    if (!root_["terminals"].IsDefined() && defaults) {
      t.terminals = defaults->terminals;
      for (const auto& term : t.terminals) marks_.terminal[term.state] = {r_.source(), 0, 0};
      return;
    }
    const YAML::Node list = required(root_, "", "terminals");
    r_.expect_list(list, "terminals", "{state: ID, robot: REWARD, human: REWARD}");
    if (list.size() == 0) r_.fail(list, "terminals", "terminals is empty", "expected at least one terminal state");
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string path = item_path("terminals", i);
      r_.expect_map(item, path);
      Terminal term;
      term.state = grid_state(required(item, path, "state"), path + ".state", t, "terminal");
      if (t.terminal(term.state))
        r_.fail(item["state"], path + ".state", "terminal " + std::to_string(term.state) + " is listed twice",
                "expected each terminal once");
      term.reward.robot = r_.number(required(item, path, "robot"), path + ".robot");
      term.reward.human = r_.number(required(item, path, "human"), path + ".human");
      marks_.terminal[term.state] = r_.where(item["state"], path + ".state");
      t.terminals.push_back(term);
    }
  }

  void parse_designated(GridTask& t, const GridTask* defaults) {
    if (!root_["designated"].IsDefined() && defaults) {
      t.designated = defaults->designated;
      marks_.designated.assign(t.designated.size(), {r_.source(), 0, 0});
      // Terminals of the file's own replace the case study's: its designated ones must remain.
      for (StateId s : t.designated)
        if (!t.terminal(s))
          r_.fail(root_["terminals"], "terminals",
                  "the case study's designated terminal " + std::to_string(s) + " is not among these terminals",
                  "expected designated: [...] naming the terminals that end an episode, one of " + terminal_list(t));
    } else {
      const YAML::Node list = required(root_, "", "designated");
      if (list.IsScalar()) {  // `designated: 20` reads as the one-element list
        t.designated.push_back(designated_state(list, "designated", t));
        marks_.designated.push_back(r_.where(list, "designated"));
      } else {
        r_.expect_list(list, "designated", "terminal state ids, such as [20]");
        if (list.size() == 0)
          r_.fail(list, "designated", "designated is empty", "expected at least one terminal that ends a multi-agent episode");
        for (size_t i = 0; i < list.size(); ++i) {
          const std::string path = item_path("designated", i);
          const StateId s = designated_state(list[i], path, t);
          if (t.is_designated(s))
            r_.fail(list[i], path, "designated terminal " + std::to_string(s) + " is listed twice", "expected each once");
          t.designated.push_back(s);
          marks_.designated.push_back(r_.where(list[i], path));
        }
      }
    }
  }

  StateId designated_state(const YAML::Node& n, std::string_view path, const GridTask& t) const {
    const StateId s = grid_state(n, path, t, "designated state");
    if (!t.terminal(s))
      r_.fail(n, path, "designated state " + std::to_string(s) + " is not a terminal",
              "expected one of the terminals: " + terminal_list(t));
    return s;
  }

  static std::string terminal_list(const GridTask& t) {
    std::vector<std::string> ids;
    for (const auto& term : t.terminals) ids.push_back(std::to_string(term.state));
    return join_alternatives(ids);
  }

  void parse_start(GridTask& t, const GridTask* defaults) {
    if (!root_["start"].IsDefined() && defaults) {
      t.start = defaults->start;
      marks_.start = {{r_.source(), 0, 0}, {r_.source(), 0, 0}};
    } else {
      const YAML::Node map = required(root_, "", "start");
      r_.expect_map(map, "start");
      for (Agent a : kAgents) {
        const std::string key(name_of(a));
        const std::string path = "start." + key;
        if (!map[key].IsDefined() && defaults) {
          t.start[a] = defaults->start[a];
          marks_.start[a] = r_.where(map, "start");
          continue;
        }
        const YAML::Node n = required(map, "start", key);
        t.start[a] = grid_state(n, path, t, "the " + key + "'s start");
        marks_.start[a] = r_.where(n, path);
      }
    }
    for (Agent a : kAgents) {
      if (t.terminal(t.start[a]))
        throw InputError(marks_.start[a],
                         std::string("the ") + std::string(name_of(a)) + "'s start, state " +
                             std::to_string(t.start[a]) + ", is a terminal",
                         "expected a start that is not a terminal state");
    }
    if (t.start.robot == t.start.human)
      // Point at the value the user changed: a --set argument rather than the file it overrides.
      throw InputError(marks_.start.robot.source != r_.source() ? marks_.start.robot : marks_.start.human,
                       "the robot and the human both start on state " + std::to_string(t.start.robot),
                       "expected two different start states: agents never share a cell");
  }

  void parse_rewards(GridTask& t) {
    if (defaults_) t.rewards = defaults_->rewards;
    const YAML::Node map = root_["rewards"];
    if (map.IsDefined()) r_.expect_map(map, "rewards");
    for (const auto& [event, member] : kRewardEvents) {
      const std::string path = std::string("rewards.") + event;
      const YAML::Node pair = map.IsDefined() ? map[event] : kUndefined;
      if (pair.IsDefined()) r_.expect_map(pair, path);
      for (Agent a : kAgents) {
        const std::string key(name_of(a));
        const YAML::Node n = pair.IsDefined() ? pair[key] : kUndefined;
        if (n.IsDefined())
          (t.rewards.*member)[a] = r_.number(n, path + "." + key);
        else if (!defaults_)
          r_.fail(pair.IsDefined() ? pair : map.IsDefined() ? map : root_, path + "." + key,
                  "missing key '" + path + "." + key + "'", "expected a reward for each agent");
      }
    }
  }

  void parse_rules(GridTask& t) {
    if (defaults_) t.rules = defaults_->rules;
    const YAML::Node map = root_["rules"];
    if (map.IsDefined()) r_.expect_map(map, "rules");
    // Each rule: the file's node, or an undefined node when the default stays.
    auto rule = [&](const char* key) -> YAML::Node {
      const YAML::Node n = map.IsDefined() ? map[key] : kUndefined;
      if (!n.IsDefined() && !defaults_)
        r_.fail(map.IsDefined() ? map : root_, std::string("rules.") + key,
                std::string("missing key 'rules.") + key + "'", "expected every rule to be set");
      return n;
    };
    auto path = [](const char* key) { return std::string("rules.") + key; };

    if (const YAML::Node n = rule("turns"); n.IsDefined())
      t.rules.turns = r_.choice<Turns>(n, path("turns"), {{"alternating", Turns::alternating}, {"simultaneous", Turns::simultaneous}});
    if (const YAML::Node n = rule("explored_by"); n.IsDefined())
      t.rules.explored_by = r_.choice<ExploredBy>(n, path("explored_by"), {{"self", ExploredBy::self}, {"any", ExploredBy::any}});
    if (const YAML::Node n = rule("collision_reward_to"); n.IsDefined())
      t.rules.collision_reward_to = r_.choice<CollisionRewardTo>(
          n, path("collision_reward_to"), {{"mover", CollisionRewardTo::mover}, {"both", CollisionRewardTo::both}});
    if (const YAML::Node n = rule("episode_ends_when"); n.IsDefined())
      t.rules.episode_ends_when = r_.choice<EpisodeEndsWhen>(
          n, path("episode_ends_when"), {{"all_done", EpisodeEndsWhen::all_done}, {"any_done", EpisodeEndsWhen::any_done}});
    if (const YAML::Node n = rule("robot_minus_human_fraction"); n.IsDefined()) {
      const double f = r_.number(n, path("robot_minus_human_fraction"));
      if (f < 0 || f > 1)
        r_.fail(n, path("robot_minus_human_fraction"), "rules.robot_minus_human_fraction is " + n.Scalar() + ", out of range",
                "expected a number from 0 to 1; the paper uses 0.1");
      t.rules.robot_minus_human_fraction = f;
    }
    if (const YAML::Node n = rule("max_steps"); n.IsDefined())
      t.rules.max_steps = static_cast<int>(r_.integer(n, path("max_steps"), 1, 1'000'000, "an integer from 1 to 1000000"));
  }

  void parse_labels(GridTask& t, const GridTask* defaults) {
    if (!root_["labels"].IsDefined()) {
      if (defaults) t.labels = defaults->labels;
      return;
    }
    const YAML::Node list = root_["labels"];
    r_.expect_list(list, "labels", "{from: ID, to: ID, agent: robot|human}");
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string path = item_path("labels", i);
      r_.expect_map(item, path);
      Label l;
      l.from = grid_state(required(item, path, "from"), path + ".from", t, "label state");
      l.to = grid_state(required(item, path, "to"), path + ".to", t, "label state");
      l.agent = r_.choice<Agent>(required(item, path, "agent"), path + ".agent", {{"robot", Agent::robot}, {"human", Agent::human}});
      const Cell a = t.cell_coords(t.cell_of(l.from));
      const Cell b = t.cell_coords(t.cell_of(l.to));
      if (std::abs(a.row - b.row) + std::abs(a.col - b.col) != 1)
        r_.fail(item, path, "label " + std::to_string(l.from) + " -> " + std::to_string(l.to) + " is not an admissible transition",
                "expected two states in neighbouring cells: up, down, left or right");
      if (t.label(l.from, l.to))
        r_.fail(item, path, "label " + std::to_string(l.from) + " -> " + std::to_string(l.to) + " is given twice",
                "expected each transition once");
      t.labels.push_back(l);
    }
  }

  // Every designated terminal must be reachable through open cells from both starts, or the
  // episode could never terminate.
  void check_reachable(const GridTask& t) const {
    for (Agent a : kAgents) {
      const std::vector<bool> reach = reachable_from(t, t.cell_of(t.start[a]));
      for (size_t i = 0; i < t.designated.size(); ++i) {
        const StateId s = t.designated[i];
        if (reach[t.cell_of(s)]) continue;
        const Location at = marks_.designated[i].line > 0 ? marks_.designated[i] : marks_.start[a];
        throw InputError(at,
                         "designated terminal " + std::to_string(s) + " cannot be reached from the " +
                             std::string(name_of(a)) + "'s start (state " + std::to_string(t.start[a]) + ")",
                         "expected a path of open cells between them");
      }
    }
  }

  static std::vector<bool> reachable_from(const GridTask& t, int start) {
    std::vector<bool> seen(t.num_cells(), false);
    std::queue<int> frontier;
    frontier.push(start);
    seen[start] = true;
    while (!frontier.empty()) {
      const Cell c = t.cell_coords(frontier.front());
      frontier.pop();
      const Cell next[4] = {{c.row - 1, c.col}, {c.row + 1, c.col}, {c.row, c.col - 1}, {c.row, c.col + 1}};
      for (const Cell& n : next) {
        if (n.row < 0 || n.row >= t.rows || n.col < 0 || n.col >= t.cols) continue;
        const int i = t.cell_index(n);
        if (!seen[i] && t.is_open(i)) {
          seen[i] = true;
          frontier.push(i);
        }
      }
    }
    return seen;
  }

  const YamlReader& r_;
  const YAML::Node root_;
  const GridTask* defaults_;
  Marks marks_;
};

const YamlSchema& task_schema() {
  static const YamlSchema schema{"task", all_keys(), "rules.turns, rules.max_steps or rewards.collision.robot"};
  return schema;
}

GridTask parse_task(std::string_view text, const std::string& source, std::span<const Override> overrides,
                    const GridTask* defaults, const YAML::Node* document) {
  check_text(text, source);
  YAML::Node root = parse_yaml_mapping(text, source, task_schema(), document);
  apply_overrides(root, overrides, task_schema());
  const YamlReader reader(source, overrides, task_schema());
  try {
    return TaskParser(reader, root, defaults).parse();
  } catch (const YAML::Exception& e) {
    // yaml-cpp throws only on a tree shape we failed to check first; still an input problem.
    throw InputError({source, e.mark.line + 1, e.mark.column + 1}, "unexpected YAML structure: " + e.msg);
  }
}

}  // namespace

GridTask builtin_grid_task(std::span<const Override> overrides) {
  return parse_task(builtin_task_text(), std::string(kBuiltinSource), overrides, nullptr, nullptr);
}

GridTask load_grid_text(std::string_view text, const std::string& source, std::span<const Override> overrides,
                        const YAML::Node* document) {
  static const GridTask defaults = builtin_grid_task();
  return parse_task(text, source, overrides, &defaults, document);
}

GridTask load_grid_file(const std::string& path, std::span<const Override> overrides) {
  return load_grid_text(read_text_file(path, "task"), path, overrides);
}

}  // namespace rarl
