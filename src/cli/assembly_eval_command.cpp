#include "cli/assembly_eval_command.hpp"

#include <iostream>

#include <fmt/format.h>

#include "cli/assembly_values_text.hpp"
#include "eval/assembly_eval.hpp"
#include "report/assembly_pictures.hpp"
#include "rl/trainer.hpp"
#include "task/task_file.hpp"

namespace rarl::cli {

namespace fs = std::filesystem;

namespace {

std::string percent_over(int value, int reference) {
  return fmt::format("{:+.1f}%", 100.0 * (value - reference) / reference);
}

int certify_run(AssemblyRun& run, const AssemblyEvalOptions& o) {
  ValueOptions options;
  options.budget = run.task.human;
  options.max_states = o.max_states;
  options.milp_seconds = o.milp_seconds;
  const Certificate c = certify(run, options);
  const AssemblyValues& v = c.values;
  const WorstCase& w = c.learned_worst;
  if (o.json) {
    Json j = values_json(run.task, v);
    Json learned = {{"nominal", c.learned_nominal_complete ? Json(c.learned_nominal) : Json(nullptr)},
                    {"worst", value_json(w.value)},
                    {"worst_exact", w.value.has_value() || w.unbounded},
                    {"worst_unbounded", w.unbounded},
                    {"worst_states", w.states},
                    {"worst_seconds", w.seconds}};
    if (!w.value && !w.unbounded) {
      learned["worst_why_not"] = w.why_not;
      learned["worst_found"] = value_json(c.learned_worst_found);
      learned["worst_found_by"] = c.learned_worst_found_by;
    }
    // learned right after exact, as the table orders them.
    Json out;
    for (auto it = j.begin(); it != j.end(); ++it) {
      out[it.key()] = it.value();
      if (it.key() == "exact") out["learned"] = learned;
    }
    out["run"] = o.run;
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  const std::string worst = w.value ? std::to_string(*w.value)
                            : w.unbounded            ? "unbounded"
                            : c.learned_worst_found ? fmt::format(">= {} ({})", *c.learned_worst_found, c.learned_worst_found_by)
                                                    : "?";
  std::cout << "certification of " << o.run << " (the learned robot plays greedily)\n\n";
  std::cout << values_text(run.task, v,
                           {{"learned", c.learned_nominal_complete ? std::to_string(c.learned_nominal) : "cut off", worst}});
  std::cout << "\nthe learned robot:\n";
  if (v.nominal.value && c.learned_nominal_complete)
    std::cout << fmt::format("  with the cooperative human {:>5}  T_nom {:>5}  {}\n", c.learned_nominal, *v.nominal.value,
                             percent_over(c.learned_nominal, *v.nominal.value));
  if (w.value && v.robust.value)
    std::cout << fmt::format("  T_worst                    {:>5}  T_rob {:>5}  {}   (exact: {} states, {:.2f} s)\n", *w.value,
                             *v.robust.value, percent_over(*w.value, *v.robust.value), w.states, w.seconds);
  else if (w.unbounded)
    std::cout << "  T_worst unbounded: " << w.why_not << " (exact: " << w.states << " states)\n";
  else if (!w.value)
    std::cout << "  T_worst beyond the exact programme (" << w.why_not << "); " << worst
              << " is the worst the other human models reached\n";
  return 0;
}

}  // namespace

int eval_assembly_run(const AssemblyEvalOptions& o) {
  AssemblyRun run = load_assembly_run(o.run);
  if (o.certify) return certify_run(run, o);
  const AssemblyEvaluation ev = evaluate_assembly(run, o.human, o.episodes, o.greedy, o.seed, o.max_states, "--human");
  if (!o.gantt.empty() && !ev.first.schedule.work.empty()) {
    fs::path base(o.gantt);
    if (base.extension() == ".png" || base.extension() == ".svg") base.replace_extension();
    if (!base.parent_path().empty()) fs::create_directories(base.parent_path());
    GanttMarks marks;
    marks.title = fmt::format("{}: learned robot, {} human", run.task.name, ev.human);
    for (const char* ext : {".png", ".svg"}) draw_gantt(run.task, ev.first.schedule, marks, base.string() + ext);
    std::cerr << "gantt chart of the first episode -> " << base.string() << ".png, .svg\n";
  }
  if (o.json) {
    Json j = {{"run", o.run}, {"human_model", ev.human}, {"episodes", ev.episodes}, {"greedy", o.greedy || ev.worst_case},
              {"completed", ev.completed}, {"mean_makespan", ev.completed ? Json(ev.mean_makespan) : Json(nullptr)},
              {"best", ev.completed ? Json(ev.best) : Json(nullptr)}, {"worst", ev.completed ? Json(ev.worst) : Json(nullptr)},
              {"mean_mistakes", ev.mean_mistakes}, {"mean_delay", ev.mean_delay}};
    if (ev.worst_case) {
      j["worst_case"] = {{"value", value_json(ev.worst_case->value)}, {"unbounded", ev.worst_case->unbounded},
                         {"states", ev.worst_case->states}, {"seconds", ev.worst_case->seconds}};
      if (!ev.worst_case->value) j["worst_case"]["why_not"] = ev.worst_case->why_not;
    }
    j["first_episode"] = schedule_json(run.task, ev.first.schedule);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (ev.worst_case) {
    const WorstCase& w = *ev.worst_case;
    if (!w.value) {
      std::cout << "T_worst of the learned robot: " << (w.unbounded ? "unbounded: " : "beyond the exact programme: ") << w.why_not
                << "\n";
      return 0;
    }
    std::cout << fmt::format("T_worst of the learned robot (greedy) on '{}', K = {}, D = {}: {}  (exact: {} states, {:.2f} s)\n",
                             run.task.name, run.task.human.mistakes, run.task.human.delay, *w.value, w.states, w.seconds);
  } else {
    std::cout << fmt::format("{} episodes, {} robot, task '{}', human: {}\n", ev.episodes, o.greedy ? "greedy" : "sampled",
                             run.task.name, ev.human);
    std::cout << fmt::format("completed {} of {}", ev.completed, ev.episodes);
    if (ev.completed) std::cout << fmt::format("; makespan mean {:.2f}, best {}, worst {}", ev.mean_makespan, ev.best, ev.worst);
    std::cout << fmt::format("\nthe human used per episode: {:.2f} mistakes, {:.2f} units of delay\n", ev.mean_mistakes, ev.mean_delay);
  }
  std::cout << "\nfirst episode (start, end, agent, work, operation):\n" << schedule_text(run.task, ev.first.schedule);
  return 0;
}

}  // namespace rarl::cli
