// `rarl assembly gantt` (a plan or a scripted rollout as a Gantt chart) and `rarl assembly graph`
// (the precedence graph laid out by Graphviz). Each writes a PNG and an SVG.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "cli/assembly_script.hpp"
#include "cli/commands.hpp"
#include "cli/task_options.hpp"
#include "report/assembly_pictures.hpp"
#include "solve/baselines.hpp"
#include "solve/bounds.hpp"
#include "solve/plan.hpp"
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

std::optional<int> exact_value(const AssemblyTask& t, Objective objective, int64_t max_states) {
  SolveRequest r;
  r.objective = objective;
  r.budget = t.human;
  r.max_states = max_states;
  const SolveResult res = ExactSolver(t, r).solve();
  return res.exact ? std::optional<int>(res.value) : std::nullopt;
}

struct Gantt {
  TaskOptions task;
  std::string plan = "robust";
  std::optional<std::string> robot, human;
  std::string out;
  int64_t max_states = 4'000'000;

  int run() const {
    AssemblyTask t = task.load_assembly();
    GanttMarks marks;
    marks.nominal = exact_value(t, Objective::nominal, max_states);
    marks.robust = exact_value(t, Objective::robust, max_states);
    Schedule schedule;
    std::string what;
    if (robot || human) {
      schedule = play_script(t, robot, human).schedule;
      what = "rollout";
      marks.title = fmt::format("{}: scripted rollout", t.name);
    } else if (plan == "nominal") {
      SolveRequest r;
      r.objective = Objective::nominal;
      r.max_states = max_states;
      ExactSolver solver(t, r);
      if (solver.solve().exact) {
        schedule = play(planning_task(t), solver_robot(solver), solver_human(solver)).schedule;
        marks.title = fmt::format("{}: an optimal nominal plan (T_nom = {})", t.name, schedule.end_time);
      } else {
        schedule = list_schedule(t).schedule;
        marks.title = fmt::format("{}: the best list schedule (the exact programme stopped)", t.name);
      }
      what = "nominal";
    } else {
      if (!marks.robust)
        throw InputError({"--plan " + plan, 0, 0}, "the worst case of this task is beyond the exact programme's state limit",
                         "expected --plan nominal, a smaller task, or a larger --max-states");
      SolveRequest r;
      r.budget = t.human;
      r.max_states = max_states;
      std::optional<PriorityRule> rule;
      if (plan == "critical-path") rule = critical_path_rule(t);
      if (plan == "nominal-plan") {
        SolveRequest n;
        n.objective = Objective::nominal;
        n.max_states = max_states;
        ExactSolver nominal(t, n);
        const Schedule p = nominal.solve().exact ? play(planning_task(t), solver_robot(nominal), solver_human(nominal)).schedule
                                                 : list_schedule(t).schedule;
        rule = plan_rule(t, p);
      }
      if (rule) {
        r.objective = Objective::worst_case;
        r.robot = &*rule;
      }
      ExactSolver solver(t, r);
      if (!solver.solve().exact)
        throw InputError({"--plan " + plan, 0, 0}, "the worst case of this robot is beyond the exact programme's state limit",
                         "expected a smaller task or a larger --max-states");
      schedule = play(t, rule ? rule_chooser(*rule, Agent::robot) : solver_robot(solver), solver_human(solver)).schedule;
      marks.title = rule ? fmt::format("{}: the {} robot against its worst-case human (K = {}, D = {})", t.name, plan,
                                       t.human.mistakes, t.human.delay)
                         : fmt::format("{}: the robust robot against its worst-case human (K = {}, D = {})", t.name,
                                       t.human.mistakes, t.human.delay);
      what = plan;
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
                        const AssemblyTask t = gr->task.load_assembly();
                        const auto [png, svg] = picture_paths(gr->out, t.name + "-graph");
                        draw_precedence_graph(t, png);
                        draw_precedence_graph(t, svg);
                        std::cout << png.string() << "\n" << svg.string() << "\n";
                        return 0;
                      }});
}

}  // namespace rarl::cli
