#include "task/task_loader.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <queue>
#include <set>

#include "util/text_file.hpp"
#include "util/input_error.hpp"
#include "util/suggest.hpp"

namespace rarl {
namespace {

const std::vector<std::string>& all_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = {"name", "description", "grid", "terminals", "terminals[].state",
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

// The keys directly below `parent` ("" for the top level, "terminals[]" for a terminal entry).
std::vector<std::string> child_keys(std::string_view parent) {
  std::vector<std::string> out;
  for (const auto& k : all_keys()) {
    std::string_view key = k;
    if (parent.empty()) {
      if (key.find_first_of(".[") == std::string_view::npos) out.emplace_back(key);
    } else if (key.size() > parent.size() + 1 && key.substr(0, parent.size()) == parent &&
               key[parent.size()] == '.') {
      std::string_view rest = key.substr(parent.size() + 1);
      if (rest.find_first_of(".[") == std::string_view::npos) out.emplace_back(rest);
    }
  }
  return out;
}

// "terminals[3].state" -> "terminals[].state", the form the key table uses.
std::string schema_path(std::string_view path) {
  std::string out;
  for (size_t i = 0; i < path.size(); ++i) {
    if (path[i] == '[') {
      out += "[]";
      i = path.find(']', i);
      if (i == std::string_view::npos) break;
    } else {
      out += path[i];
    }
  }
  return out;
}

std::string join_path(std::string_view parent, std::string_view key) {
  return parent.empty() ? std::string(key) : std::string(parent) + "." + std::string(key);
}

std::string item_path(std::string_view list, size_t i) {
  return std::string(list) + "[" + std::to_string(i + 1) + "]";
}

std::string describe_type(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "empty";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "missing";
  }
}

// YAML::Node() is a defined null node; an absent value must be an undefined one.
const YAML::Node kUndefined(YAML::NodeType::Undefined);

// Reads typed values from the YAML tree, turning every problem into a located InputError.
class Reader {
 public:
  Reader(std::string source, std::span<const Override> overrides) : source_(std::move(source)) {
    for (const auto& o : overrides) overridden_[o.key] = o.label();
  }

  const std::string& source() const { return source_; }

  Location where(const YAML::Node& n, std::string_view path) const {
    // A value that came from --set has no place in the file: name the argument instead.
    std::string p(path);
    while (!p.empty()) {
      if (auto it = overridden_.find(p); it != overridden_.end()) return {it->second, 0, 0};
      const auto cut = p.find_last_of(".[");
      p = cut == std::string::npos ? std::string() : p.substr(0, cut);
    }
    const YAML::Mark m = n.Mark();
    if (m.is_null() || m.line < 0) return {source_, 0, 0};
    return {source_, m.line + 1, m.column + 1};
  }

  [[noreturn]] void fail(const YAML::Node& n, std::string_view path, std::string problem,
                         std::string expected = {}) const {
    throw InputError(where(n, path), std::move(problem), std::move(expected));
  }

  void expect_map(const YAML::Node& n, std::string_view path) const {
    if (!n.IsMap())
      fail(n, path, std::string(path) + " is " + describe_type(n),
           "expected a mapping with keys " + join_alternatives(child_keys(schema_path(path)), " and "));
    check_keys(n, path);
  }

  void expect_list(const YAML::Node& n, std::string_view path, std::string_view of_what) const {
    if (!n.IsSequence())
      fail(n, path, std::string(path) + " is " + describe_type(n), "expected a list of " + std::string(of_what));
  }

  // Unknown and duplicate keys of a mapping.
  void check_keys(const YAML::Node& map, std::string_view path) const {
    const std::vector<std::string> allowed = child_keys(schema_path(path));
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node key = it->first;  // a copy: it->first lives in a temporary proxy
      if (!key.IsScalar()) fail(key, path, "a key of " + where_text(path) + " is not a plain name", "expected one of " + join_alternatives(allowed));
      const std::string& k = key.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        std::string problem = "unknown key '" + k + "'" + (path.empty() ? "" : " in " + std::string(path));
        if (auto near = nearest(k, allowed)) problem += "; did you mean '" + *near + "'?";
        fail(key, join_path(path, k), problem, "expected one of " + join_alternatives(allowed));
      }
      if (!seen.insert(k).second)
        fail(key, join_path(path, k), "duplicate key '" + join_path(path, k) + "'", "expected each key once");
    }
  }

  std::string text(const YAML::Node& n, std::string_view path) const {
    if (!n.IsScalar()) fail(n, path, std::string(path) + " is " + describe_type(n), "expected text");
    return n.Scalar();
  }

  double number(const YAML::Node& n, std::string_view path) const {
    const std::string s = plain_scalar(n, path, "a number");
    double v = 0;
    const char* first = s.data() + (s.starts_with('+') ? 1 : 0);
    const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
    if (lower(s) == ".inf" || lower(s) == "-.inf" || lower(s) == "+.inf" || lower(s) == ".nan" ||
        (ec == std::errc() && end == s.data() + s.size() && !std::isfinite(v)) || ec == std::errc::result_out_of_range)
      fail(n, path, std::string(path) + " is " + s + ", not a finite number", "expected a finite number");
    if (ec != std::errc() || end != s.data() + s.size())
      fail(n, path, std::string(path) + " is '" + s + "'", "expected a number");
    return v;
  }

  long long integer(const YAML::Node& n, std::string_view path, long long lo, long long hi,
                    std::string_view range_text) const {
    const std::string s = plain_scalar(n, path, "an integer");
    long long v = 0;
    const char* first = s.data() + (s.starts_with('+') ? 1 : 0);
    const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == s.data() + s.size() && (v < lo || v > hi)))
      fail(n, path, std::string(path) + " is " + s + ", out of range", "expected " + std::string(range_text));
    if (ec != std::errc() || end != s.data() + s.size())
      fail(n, path, std::string(path) + " is '" + s + "'", "expected " + std::string(range_text));
    return v;
  }

  StateId state_id(const YAML::Node& n, std::string_view path) const {
    return static_cast<StateId>(integer(n, path, 1, kMaxStateId, "a positive integer state id"));
  }

  template <class E>
  E choice(const YAML::Node& n, std::string_view path, std::initializer_list<std::pair<const char*, E>> options) const {
    std::vector<std::string> names;
    for (const auto& [name, value] : options) names.emplace_back(name);
    const std::string s = n.IsScalar() ? n.Scalar() : std::string();
    for (const auto& [name, value] : options)
      if (n.IsScalar() && s == name) return value;
    std::string problem = std::string(path) + " is " + describe_type(n);
    if (n.IsScalar())
      if (auto near = nearest(s, names)) problem += "; did you mean '" + *near + "'?";
    fail(n, path, problem, "expected " + join_alternatives(names));
  }

  Agent agent(const YAML::Node& n, std::string_view path) const {
    return choice<Agent>(n, path, {{"robot", Agent::robot}, {"human", Agent::human}});
  }

  static constexpr long long kMaxStateId = 999'999'999;

 private:
  static std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  }

  static std::string where_text(std::string_view path) {
    return path.empty() ? std::string("the top level") : std::string(path);
  }

  // Strictness of the format: a number must be written as a number, not as "-10".
  std::string plain_scalar(const YAML::Node& n, std::string_view path, std::string_view kind) const {
    if (!n.IsScalar()) fail(n, path, std::string(path) + " is " + describe_type(n), "expected " + std::string(kind));
    if (n.Tag() == "!")
      fail(n, path, std::string(path) + " is the quoted text \"" + n.Scalar() + "\"",
           "expected " + std::string(kind) + " written without quotes");
    return n.Scalar();
  }

  std::string source_;
  std::map<std::string, std::string> overridden_;
};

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
  TaskParser(const Reader& reader, const YAML::Node& root, const Task* defaults)
      : r_(reader), root_(root), defaults_(defaults) {}

  Task parse() {
    r_.expect_map(root_, "");
    // A task with its own grid names its own states, so the case study's terminals, starts
    // and labels mean nothing there: they must be given.
    const bool own_grid = root_["grid"].IsDefined();
    const Task* layout_defaults = own_grid ? nullptr : defaults_;

    Task t;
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

  void parse_grid(Task& t, const Task* defaults) {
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
        if (!digits || ec != std::errc() || id < 1 || id > Reader::kMaxStateId)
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

  StateId grid_state(const YAML::Node& n, std::string_view path, const Task& t, std::string_view role) const {
    const StateId s = r_.state_id(n, path);
    if (t.cell_of(s) < 0)
      r_.fail(n, path, std::string(role) + " " + std::to_string(s) + " is not a state of the grid",
              "expected one of the grid's state ids");
    return s;
  }

  void parse_terminals(Task& t, const Task* defaults) {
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

  void parse_designated(Task& t, const Task* defaults) {
    if (!root_["designated"].IsDefined() && defaults) {
      t.designated = defaults->designated;
      marks_.designated.assign(t.designated.size(), {r_.source(), 0, 0});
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

  StateId designated_state(const YAML::Node& n, std::string_view path, const Task& t) const {
    const StateId s = grid_state(n, path, t, "designated state");
    if (!t.terminal(s))
      r_.fail(n, path, "designated state " + std::to_string(s) + " is not a terminal",
              "expected one of the terminals: " + terminal_list(t));
    return s;
  }

  static std::string terminal_list(const Task& t) {
    std::vector<std::string> ids;
    for (const auto& term : t.terminals) ids.push_back(std::to_string(term.state));
    return join_alternatives(ids);
  }

  void parse_start(Task& t, const Task* defaults) {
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

  void parse_rewards(Task& t) {
    static constexpr std::pair<const char*, PerAgent<double> Rewards::*> kEvents[] = {
        {"illegal", &Rewards::illegal}, {"idle", &Rewards::idle}, {"move", &Rewards::move},
        {"explored", &Rewards::explored}, {"collision", &Rewards::collision}};
    if (defaults_) t.rewards = defaults_->rewards;
    const YAML::Node map = root_["rewards"];
    if (map.IsDefined()) r_.expect_map(map, "rewards");
    for (const auto& [event, member] : kEvents) {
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

  void parse_rules(Task& t) {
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

  void parse_labels(Task& t, const Task* defaults) {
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
      l.agent = r_.agent(required(item, path, "agent"), path + ".agent");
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
  void check_reachable(const Task& t) const {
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

  static std::vector<bool> reachable_from(const Task& t, int start) {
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

  const Reader& r_;
  const YAML::Node root_;
  const Task* defaults_;
  Marks marks_;
};

// yaml-cpp's Node::operator= rebinds the referenced data, so walk down by recursion with fresh
// Node handles instead of reassigning one.
void set_at(YAML::Node node, std::span<const std::string> parts, const YAML::Node& value) {
  if (parts.size() == 1) {
    node[parts[0]] = value;
    return;
  }
  YAML::Node child = node[parts[0]];
  // A parent that is not a mapping is the file's own error; the parser reports it there.
  if (child.IsDefined() && !child.IsMap() && !child.IsNull()) return;
  set_at(child, parts.subspan(1), value);
}

// Puts each --set value into the tree at its path, after checking the path is a task key.
void apply_overrides(YAML::Node& root, std::span<const Override> overrides) {
  std::vector<std::string> settable;
  for (const auto& k : all_keys())
    if (k.find('[') == std::string::npos) settable.push_back(k);
  for (const auto& o : overrides) {
    const Location at{o.label(), 0, 0};
    if (std::find(settable.begin(), settable.end(), o.key) == settable.end()) {
      std::string problem = "unknown task key '" + o.key + "'";
      if (auto near = nearest(o.key, settable)) problem += "; did you mean '" + *near + "'?";
      throw InputError(at, problem, "expected a key such as rules.turns, rules.max_steps or rewards.collision.robot");
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
      throw InputError(at, "the value is not valid YAML: " + e.msg, "expected a number, a name or {robot: X, human: Y}");
    }
    std::vector<std::string> parts;
    for (size_t begin = 0;;) {
      const size_t dot = o.key.find('.', begin);
      parts.push_back(o.key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
      if (dot == std::string::npos) break;
      begin = dot + 1;
    }
    set_at(root, parts, value);
  }
}

YAML::Node parse_yaml(std::string_view text, const std::string& source) {
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(std::string(text));
  } catch (const YAML::DeepRecursion& e) {
    throw InputError({source, e.mark.line + 1, e.mark.column + 1}, "the YAML is nested too deeply",
                     "expected a task file of a few levels, as in tasks/workcell.yaml");
  } catch (const YAML::Exception& e) {
    const Location at = e.mark.is_null() ? Location{source, 0, 0} : Location{source, e.mark.line + 1, e.mark.column + 1};
    throw InputError(at, "YAML syntax error: " + e.msg, "expected a valid YAML mapping, as in tasks/workcell.yaml");
  }
  if (docs.size() > 1) {
    const YAML::Mark m = docs[1].Mark();
    throw InputError({source, m.line >= 0 ? m.line + 1 : 0, 0},
                     "the file holds " + std::to_string(docs.size()) + " YAML documents", "expected one task per file");
  }
  if (docs.empty() || docs[0].IsNull())
    throw InputError({source, 0, 0}, "the file has no content, only comments or blank lines",
                     "expected a task: a mapping with keys such as name, grid and rules");
  if (!docs[0].IsMap())
    throw InputError({source, docs[0].Mark().line + 1, docs[0].Mark().column + 1},
                     "the top level is " + describe_type(docs[0]),
                     "expected a mapping with keys such as name, grid and rules");
  return docs[0];
}

Task parse_task(std::string_view text, const std::string& source, std::span<const Override> overrides,
                const Task* defaults) {
  check_text(text, source);
  YAML::Node root = parse_yaml(text, source);
  apply_overrides(root, overrides);
  const Reader reader(source, overrides);
  try {
    return TaskParser(reader, root, defaults).parse();
  } catch (const YAML::Exception& e) {
    // yaml-cpp throws only on a tree shape we failed to check first; still an input problem.
    throw InputError({source, e.mark.line + 1, e.mark.column + 1}, "unexpected YAML structure: " + e.msg);
  }
}

}  // namespace

extern const char* const kBuiltinTaskYaml;  // generated from tasks/workcell.yaml

std::string_view builtin_task_text() { return kBuiltinTaskYaml; }

Task builtin_task(std::span<const Override> overrides) {
  return parse_task(builtin_task_text(), std::string(kBuiltinSource), overrides, nullptr);
}

Task load_task_text(std::string_view text, const std::string& source, std::span<const Override> overrides) {
  static const Task defaults = builtin_task();
  return parse_task(text, source, overrides, &defaults);
}

Task load_task_file(const std::string& path, std::span<const Override> overrides) {
  return load_task_text(read_text_file(path, "task"), path, overrides);
}

Override parse_override(std::string_view argument) {
  const auto eq = argument.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError({"--set " + std::string(argument), 0, 0}, "the setting has no '='", "expected --set KEY=VALUE, such as --set rules.turns=simultaneous");
  return {std::string(argument.substr(0, eq)), std::string(argument.substr(eq + 1))};
}

std::span<const std::string> task_keys() { return all_keys(); }

}  // namespace rarl
