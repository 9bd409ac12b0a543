#pragma once
// Pictures of assembly tasks:
//   Gantt chart      a schedule in two lanes, robot and human: correct work in the agent's
//                    colour, mistakes crossed out, rework hatched, holds and dawdling marked;
//                    the makespan and the guaranteed bound T_rob drawn as vertical lines.
//   precedence graph laid out by Graphviz (dot), each operation with its durations, coloured by
//                    who can do it.
// PNG or SVG by the file's extension; written to a temporary name and renamed.
#include <filesystem>
#include <optional>
#include <string>

#include "kinds/assembly/assembly_task.hpp"
#include "kinds/assembly/schedule.hpp"
#include "report/colours.hpp"

namespace rarl {

struct GanttMarks {
  std::string title;
  std::optional<int> nominal;  // T_nom, a dotted line
  std::optional<int> robust;   // T_rob(K, D), a dashed line: the bound the robot can guarantee
};

void draw_gantt(const AssemblyTask& task, const Schedule& schedule, const GanttMarks& marks,
                const std::filesystem::path& path);

// Throws std::runtime_error when Graphviz cannot lay out or render the graph.
void draw_precedence_graph(const AssemblyTask& task, const std::filesystem::path& path);

// Colours of the Gantt chart, for tests and legends.
inline constexpr Rgb kMistakeColour{95, 60, 150};
inline constexpr Rgb kReworkColour{240, 160, 40};
inline constexpr Rgb kHoldColour{110, 110, 110};
inline constexpr Rgb kRobustLineColour{30, 80, 200};

}  // namespace rarl
