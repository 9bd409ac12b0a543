// `rarl assembly gantt` (a plan or a scripted rollout as a Gantt chart) and `rarl assembly graph`
// (the precedence graph laid out by Graphviz). Each writes a PNG and an SVG.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "cli/assembly/assembly_commands.hpp"
#include "kinds/assembly/assembly_pictures.hpp"
#include "kinds/assembly/assembly_script.hpp"
#include "kinds/assembly/solve/baselines.hpp"
#include "kinds/assembly/solve/plan.hpp"
#include "kinds/assembly/solve/values.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

namespace fs = std::filesystem;

// "out/chart" or "out/chart.png" or "out/chart.svg" -> both files.
std::pair<fs::path, fs::path> picture_paths(const std::string& out, const std::string& fallback) {
  fs::path base = out.empty() ? fs::path(fallback) : fs::path(out);
  if (base.extension() == ".png" || base.extension() == ".svg") base.replace_extension();
  if (!base.parent_path().empty()) fs::create_directories(base.parent_path());
  return {fs::path(base.string() + ".png"), fs::path(base.string() + ".svg")};
}

// The plan of a baseline robot or of the robust one against its worst-case human.
Schedule worst_case_line(const AssemblyTask& t, ExactSolver& solver, const std::optional<PriorityRule>& rule,
                         const std::string& plan) {
  if (!solver.solve().exact)
    throw InputError({"--plan " + plan, 0, 0}, "the worst case of this robot is beyond the exact programme's state limit",
                     "expected --plan nominal, a smaller task, or a larger --max-states");
  return play(t, rule ? rule_chooser(*rule, Agent::robot) : solver_robot(solver), solver_human(solver)).schedule;
}

struct Gantt {
  TaskOptions task;
  std::string plan = "robust";
  std::optional<std::string> robot, human;
  std::string out;
  int64_t max_states = 4'000'000;

  int run() const {
    const AssemblyTask t = load_assembly(task);
    // T_nom and a nominal plan as `rarl assembly solve` finds them; T_rob when it is exact.
    ValueOptions o;
    o.budget = t.human;
    o.max_states = max_states;
    Schedule nominal_plan;
    const ValueBounds nominal = nominal_makespan(t, o, nominal_plan);
    SolveRequest r;
    r.budget = t.human;
    r.max_states = max_states;
    ExactSolver robust(t, r);
    const SolveResult t_rob = robust.solve();
    GanttMarks marks;
    marks.nominal = nominal.value;
    if (t_rob.exact) marks.robust = t_rob.value;
    const std::string budget = fmt::format("(K = {}, D = {})", t.human.mistakes, t.human.delay);
    Schedule schedule;
    std::string what = plan;
    if (robot || human) {
      schedule = play_script(t, robot, human).schedule;
      what = "rollout";
      marks.title = fmt::format("{}: scripted rollout", t.name);
    } else if (plan == "nominal") {
      schedule = nominal_plan;
      marks.title = nominal.exact() ? fmt::format("{}: an optimal nominal plan (T_nom = {})", t.name, *nominal.value)
                                    : fmt::format("{}: the best nominal plan known ({})", t.name, nominal.method);
    } else if (plan == "robust") {
      schedule = worst_case_line(t, robust, std::nullopt, plan);
      marks.title = fmt::format("{}: the robust robot against its worst-case human {}", t.name, budget);
    } else {
      const PriorityRule rule = plan == "critical-path" ? critical_path_rule(t) : plan_rule(t, nominal_plan);
      r.objective = Objective::worst_case;
      r.robot = &rule;
      ExactSolver worst(t, r);
      schedule = worst_case_line(t, worst, rule, plan);
      marks.title = fmt::format("{}: the {} robot against its worst-case human {}", t.name, plan, budget);
    }
    const auto [png, svg] = picture_paths(out, t.name + "-" + what + "-gantt");
    draw_gantt(t, schedule, marks, png);
    draw_gantt(t, schedule, marks, svg);
    std::cout << png.string() << "\n" << svg.string() << "\n";
    return 0;
  }
};

}  // namespace

void add_assembly_picture_commands(CLI::App& assembly, std::vector<Command>& commands) {
  auto g = std::make_shared<Gantt>();
  CLI::App* gantt = assembly.add_subcommand("gantt", "draw a schedule as a Gantt chart (PNG and SVG): a solved plan or a rollout");
  g->task.add_to(*gantt, /*positional=*/true);
  gantt->add_option("--plan", g->plan,
                    "robust (the robust robot against its worst human, the default), nominal (an optimal plan), "
                    "critical-path or nominal-plan (that baseline robot against its worst human)")
      ->check(CLI::IsMember({"robust", "nominal", "critical-path", "nominal-plan"}));
  gantt->add_option("--robot", g->robot, "draw a rollout instead: the robot's tokens, as for rarl rollout")->type_name("ACTIONS");
  gantt->add_option("--human", g->human, "the human's tokens of the rollout")->type_name("ACTIONS");
  gantt->add_option("--out", g->out, "file name (.png and .svg are both written); default TASK-PLAN-gantt")->type_name("FILE");
  gantt->add_option("--max-states", g->max_states, "state limit of the exact programme; default 4000000")
      ->check(CLI::Range(int64_t{1}, int64_t{1'000'000'000}));
  gantt->footer(
      "Lanes for the robot and the human; mistakes crossed out, rework hatched, holds and dawdling\n"
      "(waits that used the delay budget) in grey; the makespan, T_nom and T_rob drawn as lines.\n"
      "Budgets are the task's (change them with --set human.mistakes=K --set human.delay=D).\n\n"
      "Examples:\n"
      "  rarl assembly gantt tasks/gearbox_assembly.yaml --out reports/gearbox-robust\n"
      "  rarl assembly gantt tasks/gearbox_assembly.yaml --plan critical-path\n"
      "  rarl assembly gantt tasks/gearbox_assembly.yaml --human start:housing --robot wait,start:shaft");
  commands.push_back({gantt, [g] { return g->run(); }});

  struct Graph {
    TaskOptions task;
    std::string out;
  };
  auto gr = std::make_shared<Graph>();
  CLI::App* graph = assembly.add_subcommand("graph", "draw the precedence graph, laid out by Graphviz (PNG and SVG)");
  gr->task.add_to(*graph, /*positional=*/true);
  graph->add_option("--out", gr->out, "file name (.png and .svg are both written); default TASK-graph")->type_name("FILE");
  graph->footer(
      "Each operation with its robot (R) and human (H) durations; red: only the robot can do it,\n"
      "green: only the human.\n\nExample:\n  rarl assembly graph tasks/gearbox_assembly.yaml --out reports/gearbox-graph");
  commands.push_back({graph, [gr] {
                        const AssemblyTask t = load_assembly(gr->task);
                        const auto [png, svg] = picture_paths(gr->out, t.name + "-graph");
                        draw_precedence_graph(t, png);
                        draw_precedence_graph(t, svg);
                        std::cout << png.string() << "\n" << svg.string() << "\n";
                        return 0;
                      }});
}

}  // namespace rarl::cli
