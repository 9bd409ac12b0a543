#include "kinds/assembly/assembly_loader.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "util/text_file.hpp"
#include "util/yaml_reader.hpp"

namespace rarl {
namespace {

const std::vector<std::string>& all_keys() {
  static const std::vector<std::string> keys = {
      "kind", "name", "description", "source", "operations", "operations[].id", "operations[].after",
      "operations[].robot", "operations[].human", "operations[].rework", "human", "human.mistakes",
      "human.delay", "rules", "rules.turns", "rules.robot_hold", "rules.max_time"};
  return keys;
}

const YamlSchema& schema() {
  static const YamlSchema s{"assembly task", all_keys(), "human.mistakes, human.delay or rules.turns"};
  return s;
}

class AssemblyParser {
 public:
  AssemblyParser(const YamlReader& reader, const YAML::Node& root) : r_(reader), root_(root) {}

  AssemblyTask parse() {
    r_.expect_map(root_, "");
    AssemblyTask t;
    if (const YAML::Node kind = root_["kind"]; !kind.IsDefined() || r_.text(kind, "kind") != "assembly")
      r_.fail(kind.IsDefined() ? kind : root_, "kind", "this is not an assembly task", "expected kind: assembly");
    t.name = r_.text(required(root_, "", "name"), "name");
    if (t.name.empty()) r_.fail(root_["name"], "name", "name is empty", "expected a short name for the task");
    if (const YAML::Node n = root_["description"]; n.IsDefined()) t.description = r_.text(n, "description");
    if (const YAML::Node n = root_["source"]; n.IsDefined()) t.source = r_.text(n, "source");
    parse_operations(t);
    parse_budget(t);
    parse_rules(t);
    return t;
  }

 private:
  YAML::Node required(const YAML::Node& map, std::string_view parent, std::string_view key) const {
    const YAML::Node n = map[std::string(key)];
    if (!n.IsDefined())
      r_.fail(map, join_path(parent, key), "missing key '" + join_path(parent, key) + "'",
              "expected " + join_path(parent, key) + ": ...");
    return n;
  }

  int positive(const YAML::Node& n, std::string_view path, std::string_view hint) const {
    return static_cast<int>(
        r_.integer(n, path, 1, kMaxDuration, fmt::format("a whole number of time units from 1 to {}; {}", kMaxDuration, hint)));
  }

  void parse_operations(AssemblyTask& t) {
    const YAML::Node list = root_["operations"];
    if (!list.IsDefined())
      r_.fail(root_, "operations", "missing key 'operations'", "expected a list of operations, such as operations: [{id: a, robot: 2}]");
    r_.expect_list(list, "operations", "{id: NAME, after: [NAME, ...], robot: TIME, human: TIME}");
    if (list.size() == 0) r_.fail(list, "operations", "operations is empty", "expected at least one operation");
    if (list.size() > kMaxOperations)
      r_.fail(list, "operations", fmt::format("the task has {} operations", list.size()),
              fmt::format("expected at most {}", kMaxOperations));
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string path = item_path("operations", i);
      r_.expect_map(item, path);
      Operation op;
      const YAML::Node id = required(item, path, "id");
      op.id = r_.text(id, path + ".id");
      if (const std::string bad = check_operation_id(op.id); !bad.empty())
        r_.fail(id, path + ".id", "operation id '" + op.id + "' " + bad,
                "expected letters, digits, '_', '-' or '.', at most 64 characters");
      if (auto [it, fresh] = index.emplace(op.id, i); !fresh)
        r_.fail(id, path + ".id", fmt::format("operation id '{}' is used twice: by operations {} and {}", op.id, it->second + 1, i + 1),
                "expected each id once");
      for (Agent a : kAgents)
        if (const YAML::Node n = item[std::string(name_of(a))]; n.IsDefined())
          op.duration[a] = positive(n, path + "." + std::string(name_of(a)),
                                    "leave the key out when the " + std::string(name_of(a)) + " cannot do the operation");
      if (!op.can(Agent::robot) && !op.can(Agent::human))
        r_.fail(item, path, "operation '" + op.id + "' has no agent",
                "expected a duration for the robot, the human or both: {id: " + op.id + ", robot: 3, human: 4}");
      if (const YAML::Node n = item["rework"]; n.IsDefined())
        op.rework = positive(n, path + ".rework", "leave it out to rework in the reworker's own duration");
      t.operations.push_back(std::move(op));
    }
    // Predecessors name operations anywhere in the list, so they are resolved once all are known.
    std::vector<std::string> ids;
    for (const auto& op : t.operations) ids.push_back(op.id);
    after_nodes_.resize(list.size());
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node after = list[i]["after"];
      if (!after.IsDefined()) continue;
      const std::string path = item_path("operations", i) + ".after";
      std::vector<YAML::Node> names;
      if (after.IsScalar()) {  // `after: housing` reads as the one-element list
        names.push_back(after);
      } else {
        r_.expect_list(after, path, "operation ids, such as [housing, shaft]");
        for (size_t j = 0; j < after.size(); ++j) names.push_back(after[j]);
      }
      for (size_t j = 0; j < names.size(); ++j) {
        const std::string item = after.IsScalar() ? path : item_path(path, j);
        const std::string name = r_.text(names[j], item);
        const auto it = index.find(name);
        if (it == index.end()) {
          std::string problem = "operation '" + t.operations[i].id + "' comes after '" + name + "', which is not an operation";
          if (auto near = nearest(name, ids)) problem += "; did you mean '" + *near + "'?";
          r_.fail(names[j], item, problem, "expected the id of an operation of this task");
        }
        auto& preds = t.operations[i].after;
        const OpIndex p = static_cast<OpIndex>(it->second);
        if (std::find(preds.begin(), preds.end(), p) != preds.end())
          r_.fail(names[j], item, "operation '" + t.operations[i].id + "' lists '" + name + "' twice in after", "expected each predecessor once");
        preds.push_back(p);
        after_nodes_[i].push_back({names[j], item});
      }
    }
    check_acyclic(t);
  }

  // Depth-first search along `after`; a predecessor met again while still on the path closes a
  // cycle, which is reported in precedence order at the `after` entry that closes it.
  void check_acyclic(const AssemblyTask& t) const {
    enum Colour : uint8_t { white, grey, black };
    std::vector<Colour> colour(t.operations.size(), white);
    struct Frame {
      OpIndex op;
      size_t next;
    };
    for (int root = 0; root < t.size(); ++root) {
      if (colour[root] != white) continue;
      std::vector<Frame> stack{{root, 0}};
      colour[root] = grey;
      while (!stack.empty()) {
        Frame& f = stack.back();
        const auto& preds = t.operations[f.op].after;
        if (f.next == preds.size()) {
          colour[f.op] = black;
          stack.pop_back();
          continue;
        }
        const size_t j = f.next++;
        const OpIndex p = preds[j];
        if (colour[p] == white) {
          colour[p] = grey;
          stack.push_back({p, 0});
        } else if (colour[p] == grey) {
          // The path runs from p (somewhere on the stack) to f.op, each after the one before it.
          std::vector<std::string> cycle;
          auto it = std::find_if(stack.begin(), stack.end(), [p](const Frame& s) { return s.op == p; });
          for (; it != stack.end(); ++it) cycle.push_back(t.operations[it->op].id);
          std::reverse(cycle.begin(), cycle.end());
          cycle.push_back(cycle.front());
          std::string text;
          for (const auto& id : cycle) text += (text.empty() ? "" : " -> ") + id;
          const auto& [node, path] = after_nodes_[f.op][j];
          r_.fail(node, path, "the precedence has a cycle: " + text, "expected operations that can be done in some order: no cycle of after");
        }
      }
    }
  }

  void parse_budget(AssemblyTask& t) {
    const YAML::Node map = root_["human"];
    if (!map.IsDefined()) return;
    r_.expect_map(map, "human");
    const std::string range = fmt::format("a whole number from 0 to {}", kMaxBudget);
    if (const YAML::Node n = map["mistakes"]; n.IsDefined())
      t.human.mistakes = static_cast<int>(r_.integer(n, "human.mistakes", 0, kMaxBudget, range));
    if (const YAML::Node n = map["delay"]; n.IsDefined())
      t.human.delay = static_cast<int>(r_.integer(n, "human.delay", 0, kMaxBudget, range));
  }

  void parse_rules(AssemblyTask& t) {
    const YAML::Node map = root_["rules"];
    if (!map.IsDefined()) return;
    r_.expect_map(map, "rules");
    if (const YAML::Node n = map["turns"]; n.IsDefined())
      t.rules.turns = r_.choice<Turns>(n, "rules.turns", {{"alternating", Turns::alternating}, {"simultaneous", Turns::simultaneous}});
    if (const YAML::Node n = map["robot_hold"]; n.IsDefined()) t.rules.robot_hold = r_.boolean(n, "rules.robot_hold");
    if (const YAML::Node n = map["max_time"]; n.IsDefined())
      t.rules.max_time = static_cast<int>(r_.integer(n, "rules.max_time", 1, kMaxTime, fmt::format("a whole number from 1 to {}", kMaxTime)));
  }

  const YamlReader& r_;
  const YAML::Node root_;
  std::vector<std::vector<std::pair<YAML::Node, std::string>>> after_nodes_;  // [op][j]: node, path
};

}  // namespace

std::string check_operation_id(std::string_view id) {
  if (id.empty()) return "is empty";
  if (id.size() > 64) return "is longer than 64 characters";
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return fmt::format("holds the character '{}'", c);
  return {};
}

AssemblyTask load_assembly_text(std::string_view text, const std::string& source, std::span<const Override> overrides,
                                const YAML::Node* document) {
  check_text(text, source);
  YAML::Node root = parse_yaml_mapping(text, source, schema(), document);
  apply_overrides(root, overrides, schema());
  const YamlReader reader(source, overrides, schema());
  try {
    return AssemblyParser(reader, root).parse();
  } catch (const YAML::Exception& e) {
    throw InputError({source, e.mark.line + 1, e.mark.column + 1}, "unexpected YAML structure: " + e.msg);
  }
}

AssemblyTask load_assembly_file(const std::string& path, std::span<const Override> overrides) {
  return load_assembly_text(read_text_file(path, "task"), path, overrides);
}

namespace {
// Ids are plain words; the few that YAML reads as null must be quoted to stay text.
std::string id_text(const std::string& id) {
  return (id == "null" || id == "Null" || id == "NULL") ? yaml_quoted(id) : id;
}
}  // namespace

std::string to_yaml(const AssemblyTask& t) {
  std::string out = "kind: assembly\n";
  out += "name: " + yaml_quoted(t.name) + "\n";
  out += "description: " + yaml_quoted(t.description) + "\n";
  if (!t.source.empty()) out += "source: " + yaml_quoted(t.source) + "\n";
  out += "operations:\n";
  for (const auto& op : t.operations) {
    out += "  - {id: " + id_text(op.id);
    if (!op.after.empty()) {
      out += ", after: [";
      for (size_t j = 0; j < op.after.size(); ++j) out += (j ? ", " : "") + id_text(t.operations[op.after[j]].id);
      out += "]";
    }
    for (Agent a : kAgents)
      if (op.can(a)) out += fmt::format(", {}: {}", name_of(a), op.duration[a]);
    if (op.rework > 0) out += fmt::format(", rework: {}", op.rework);
    out += "}\n";
  }
  out += fmt::format("human:\n  mistakes: {}\n  delay: {}\n", t.human.mistakes, t.human.delay);
  out += fmt::format("rules:\n  turns: {}\n  robot_hold: {}\n  max_time: {}\n", name_of(t.rules.turns),
                     t.rules.robot_hold ? "true" : "false", t.rules.max_time);
  return out;
}

}  // namespace rarl
