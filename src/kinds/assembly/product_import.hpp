#pragma once
// Real and synthetic products as assembly tasks (docs/assembly-model.md, section 6):
//   Scholl's SALBP benchmark graphs (.IN2) and Otto, Otto and Scholl's SALBPGen instances (.alb),
//   read with every quirk the published files have; a generator of synthetic precedence graphs
//   with a target order strength; and the reproducible choice of who can do what, which neither
//   format says.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "kinds/assembly/assembly_task.hpp"

namespace rarl {

// A line-balancing instance as the file gives it: task times and direct precedence arcs.
struct PrecedenceGraph {
  std::string name;    // the file's stem, e.g. "MERTENS"
  std::string source;  // the file as named on the command line
  std::string format;  // "SALBP .IN2" or "SALBPGen .alb"
  std::vector<int> times;                  // task i (0-based) takes times[i]
  std::vector<std::pair<int, int>> arcs;   // 0-based (before, after), duplicates dropped
  std::vector<int> arc_lines;              // the line of each arc, for messages
  std::optional<double> order_strength;    // as the .alb file states it
  std::optional<long long> cycle_time;     // as the .alb file states it
  std::vector<std::string> warnings;       // what was skipped or assumed, for the user
};

// Reads a file by its extension (.IN2, .alb; any case), or by its content when it has neither.
// Every problem is an InputError at its line and column; a cycle is one naming the cycle.
PrecedenceGraph read_precedence_file(const std::string& path);
PrecedenceGraph read_in2(std::string_view bytes, const std::string& source);
PrecedenceGraph read_alb(std::string_view bytes, const std::string& source);

// Who can do what, added reproducibly: the human's duration is the task time, the robot's
// ceil(robot_factor * time); a share of the operations (drawn from `seed`) only the human can
// do, and another share only the robot.
struct AgentAssignment {
  double robot_factor = 1.0;
  double human_only = 0.0;  // share of operations, 0..1
  double robot_only = 0.0;  // share of operations, 0..1; the two shares add up to at most 1
  uint64_t seed = 1;
  HumanBudget human{1, 2};
  Turns turns = Turns::alternating;
};

AssemblyTask to_assembly(const PrecedenceGraph& graph, const AgentAssignment& who);

// A synthetic product in the spirit of SALBPGen: `ops` operations numbered in a topological
// order, arcs added at random between unordered pairs until the order strength reaches
// `order_strength` (the achieved value is returned with the graph), task times drawn uniformly
// from [min_time, max_time].
struct GeneratorSettings {
  int ops = 20;
  double order_strength = 0.5;
  int min_time = 1;
  int max_time = 10;
  uint64_t seed = 1;
};
PrecedenceGraph generate_product(const GeneratorSettings& settings);

}  // namespace rarl
