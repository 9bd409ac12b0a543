#include "kinds/assembly/assembly_eval_text.hpp"

#include <ostream>

#include <fmt/format.h>

#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/assembly_pictures.hpp"
#include "kinds/assembly/assembly_values_text.hpp"
#include "util/input_error.hpp"

namespace rarl {

namespace fs = std::filesystem;

namespace {

std::string percent_over(int value, int reference) {
  return fmt::format("{:+.1f}%", 100.0 * (value - reference) / reference);
}

void certify_run(TrainedRun& run, const EvalRequest& o, std::ostream& out) {
  const AssemblyTask& task = assembly_task(run);
  ValueOptions options;
  options.budget = task.human;
  options.max_states = o.max_states;
  options.threads = o.threads;
  options.milp_seconds = o.milp_seconds;
  const Certificate c = certify(run, options);
  const AssemblyValues& v = c.values;
  const WorstCase& w = c.learned_worst;
  if (o.json) {
    Json j = values_json(task, v);
    Json learned = {{"nominal", c.learned_nominal_complete ? Json(c.learned_nominal) : Json(nullptr)},
                    {"worst", value_json(w.value)},
                    {"worst_exact", w.value.has_value() || w.unbounded},
                    {"worst_unbounded", w.unbounded},
                    {"worst_at_most", value_json(w.value ? w.value : w.at_most)},
                    {"worst_states", w.states},
                    {"worst_seconds", w.seconds}};
    if (!w.value && !w.unbounded) {
      learned["worst_why_not"] = w.why_not;
      learned["worst_found"] = value_json(c.learned_worst_found);
      learned["worst_found_by"] = c.learned_worst_found_by;
      learned["worst_cut_off_at"] = value_json(c.learned_cut_off_at);
      learned["worst_cut_off_by"] = c.learned_cut_off_by;
    }
    // learned right after exact, as the table orders them.
    Json ordered;
    for (auto it = j.begin(); it != j.end(); ++it) {
      ordered[it.key()] = it.value();
      if (it.key() == "exact") ordered["learned"] = learned;
    }
    ordered["run"] = run.folder.dir.string();
    out << ordered.dump(2) << "\n";
    return;
  }
  const std::string worst = learned_worst_text(c);
  out << "certification of " << run.folder.dir.string() << " (the learned robot plays greedily)\n\n";
  out << values_text(task, v,
                           {{"learned", c.learned_nominal_complete ? std::to_string(c.learned_nominal) : "cut off", worst}});
  out << "\nthe learned robot:\n";
  if (v.nominal.value && c.learned_nominal_complete)
    out << fmt::format("  with the cooperative human {:>5}  T_nom {:>5}  {}\n", c.learned_nominal, *v.nominal.value,
                             percent_over(c.learned_nominal, *v.nominal.value));
  if (w.value && v.robust.value)
    out << fmt::format("  T_worst                    {:>5}  T_rob {:>5}  {}   (exact: {} states, {:.2f} s)\n", *w.value,
                             *v.robust.value, percent_over(*w.value, *v.robust.value), w.states, w.seconds);
  else if (w.unbounded)
    out << "  T_worst unbounded: " << w.why_not << " (exact: " << w.states << " states)\n";
  else if (!w.value)
    out << "  T_worst beyond the exact programme (" << w.why_not << "): " << worst
        << (w.at_most ? "; the bound holds against every human within the budgets" : "")
        << "\n";
}

}  // namespace

void evaluate_assembly_runs(std::span<TrainedRun> runs, const EvalRequest& o, std::ostream& out) {
  if (o.matrix)
    throw InputError({"--matrix", 0, 0}, "applies to runs trained on a grid task",
                     "expected grid runs; for an assembly run: --human MODEL, or --certify");
  TrainedRun& run = runs.front();
  const AssemblyTask& task = assembly_task(run);
  if (o.certify) return certify_run(run, o, out);
  const AssemblyEvaluation ev = evaluate_assembly(run, o.human, o.episodes, o.greedy, o.seed, o.max_states, "--human", o.threads);
  if (!o.gantt.empty() && !ev.first.schedule.work.empty()) {
    fs::path base(o.gantt);
    if (base.extension() == ".png" || base.extension() == ".svg") base.replace_extension();
    if (!base.parent_path().empty()) fs::create_directories(base.parent_path());
    GanttMarks marks;
    marks.title = fmt::format("{}: learned robot, {} human", task.name, ev.human);
    for (const char* ext : {".png", ".svg"}) draw_gantt(task, ev.first.schedule, marks, base.string() + ext);
    if (o.progress) o.progress("gantt chart of the first episode -> " + base.string() + ".png, .svg");
  }
  if (o.json) {
    Json j = {{"run", run.folder.dir.string()}, {"human_model", ev.human}, {"episodes", ev.episodes}, {"greedy", o.greedy || ev.worst_case},
              {"completed", ev.completed}, {"mean_makespan", ev.completed ? Json(ev.mean_makespan) : Json(nullptr)},
              {"best", ev.completed ? Json(ev.best) : Json(nullptr)}, {"worst", ev.completed ? Json(ev.worst) : Json(nullptr)},
              {"mean_mistakes", ev.mean_mistakes}, {"mean_delay", ev.mean_delay}};
    if (ev.worst_case) {
      const WorstCase& w = *ev.worst_case;
      j["worst_case"] = {{"value", value_json(w.value)}, {"unbounded", w.unbounded}, {"at_most", value_json(w.value ? w.value : w.at_most)},
                         {"states", w.states}, {"seconds", w.seconds}};
      if (!ev.worst_case->value) j["worst_case"]["why_not"] = ev.worst_case->why_not;
    }
    j["first_episode"] = schedule_json(task, ev.first.schedule);
    out << j.dump(2) << "\n";
    return;
  }
  if (ev.worst_case) {
    const WorstCase& w = *ev.worst_case;
    if (!w.value) {
      out << "T_worst of the learned robot: " << (w.unbounded ? "unbounded: " : "beyond the exact programme: ") << w.why_not;
      if (w.at_most) out << "; it never exceeds " << *w.at_most << " (bound)";
      out << "\n";
      return;
    }
    out << fmt::format("T_worst of the learned robot (greedy) on '{}', K = {}, D = {}: {}  (exact: {} states, {:.2f} s)\n",
                             task.name, task.human.mistakes, task.human.delay, *w.value, w.states, w.seconds);
  } else {
    out << fmt::format("{} episodes, {} robot, task '{}', human: {}\n", ev.episodes, o.greedy ? "greedy" : "sampled",
                             task.name, ev.human);
    out << fmt::format("completed {} of {}", ev.completed, ev.episodes);
    if (ev.completed) out << fmt::format("; makespan mean {:.2f}, best {}, worst {}", ev.mean_makespan, ev.best, ev.worst);
    out << fmt::format("\nthe human used per episode: {:.2f} mistakes, {:.2f} units of delay\n", ev.mean_mistakes, ev.mean_delay);
  }
  out << "\nfirst episode (start, end, agent, work, operation):\n" << schedule_text(task, ev.first.schedule);
}

}  // namespace rarl
