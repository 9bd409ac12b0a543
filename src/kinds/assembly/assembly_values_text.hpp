#pragma once
// The exact values of an assembly task as text and JSON, one wording for `rarl assembly solve`
// and `rarl eval --certify` (the same names in both: nominal, robust, exact, baselines).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinds/assembly/solve/values.hpp"

namespace rarl {

using Json = nlohmann::ordered_json;

Json value_json(const std::optional<int>& v);  // null when unknown
Json bounds_json(const ValueBounds& v);
Json schedule_json(const AssemblyTask& t, const Schedule& s);
std::string schedule_text(const AssemblyTask& t, const Schedule& s);

// task, budget, nominal, robust, exact, states, seconds, bounds, baselines, robust_robot, max_time.
Json values_json(const AssemblyTask& t, const AssemblyValues& v);

// A further row of the robots' table: a robot's makespan with the cooperative human and its
// worst case, as text.
struct RobotRow {
  std::string name, nominal, worst;
};
// T_nom, T_rob and the robots' table, as `rarl assembly solve` prints them.
std::string values_text(const AssemblyTask& t, const AssemblyValues& v, const std::vector<RobotRow>& extra = {});

}  // namespace rarl
