#include "kinds/assembly/assembly_study.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "kinds/assembly/assembly_eval.hpp"
#include "kinds/assembly/assembly_kind.hpp"
#include "kinds/assembly/assembly_pictures.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/baselines.hpp"
#include "report/chart.hpp"
#include "report/html.hpp"
#include "report/parallel_runs.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"
#include "util/atomic_file.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr double kGoal = 0.05;  // the goal: within 5%

// How a robust robot is trained: against a learning human (RARL, the paper's approach), or
// against the exact worst-case human, the best response to its own latest policy, on each
// product; or across generated products (the generalist: its humans and products are the
// study's options), then played on each product it never saw.
struct Recipe {
  std::string name, mode, human, what;
  bool across = false;
};
const std::vector<Recipe>& recipes() {
  static const std::vector<Recipe> r = {
      {"rarl", "adversarial", "cooperative", "against a learning human (RARL)"},
      {"oracle", "single", "worst-case", "against the exact worst-case human (best response to its latest self)"},
      {"generalist", "single", "", "on generated products only, one graph policy played zero-shot on each product", true}};
  return r;
}

// The generalist's base task: a generated product the study itself does not use.
StudyProduct generalist_base(int seed) {
  StudyProduct p = generated_product(10, 7000 + static_cast<uint64_t>(seed));
  p.task.name = p.name = "generalist-base";
  return p;
}

struct RunResult {
  std::string recipe;
  int seed = 0;
  fs::path dir;
  Certificate cert;
  std::vector<double> makespans;  // per completed training episode
};

struct ProductResult {
  const StudyProduct* product = nullptr;
  AssemblyValues values;
  std::vector<RunResult> runs;
  // Baselines whose T_worst is past the exact programme: the worst the trained adversaries and
  // the scripted humans reached against them (a lower bound).
  std::map<std::string, WorstFound> baseline_found;

  int ops() const { return product->task.size(); }
  std::optional<int> t_rob() const { return values.robust.value; }
};

std::optional<int> learned_worst(const RunResult& r) { return r.cert.learned_worst.value; }

std::optional<double> gap(int value, std::optional<int> reference) {
  if (!reference || *reference <= 0) return std::nullopt;
  return static_cast<double>(value - *reference) / *reference;
}

std::string pct(std::optional<double> g) { return g ? fmt::format("{:+.1f}%", 100 * *g) : "–"; }
std::string num(std::optional<int> v) { return v ? std::to_string(*v) : "–"; }
std::string bounds_text(const ValueBounds& b) {
  if (b.value) return std::to_string(*b.value);
  return b.upper ? fmt::format("{}–{}", b.lower, *b.upper) : fmt::format("≥ {}", b.lower);
}

std::string nominal_text(const Certificate& c) {
  return c.learned_nominal_complete ? std::to_string(c.learned_nominal) : fmt::format("cut off at {}", c.learned_nominal);
}

std::string worst_text(const RunResult& r) { return learned_worst_text(r.cert); }

// The best (lowest) worst case among the baselines, exact or found.
std::optional<int> best_baseline_worst(const ProductResult& p, bool& exact) {
  std::optional<int> best;
  exact = true;
  for (const auto& b : p.values.baselines) {
    std::optional<int> v = b.worst;
    if (!v) {
      exact = false;
      auto it = p.baseline_found.find(b.name);
      if (it != p.baseline_found.end()) v = it->second.value;
    }
    if (v && (!best || *v < *best)) best = v;
  }
  return best;
}

std::vector<double> read_makespans(const fs::path& metrics) {
  std::ifstream in(metrics);
  std::vector<double> out;
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"makespan\"") == std::string::npos || line.find("\"robot\"") == std::string::npos) continue;
    const Json j = Json::parse(line);
    out.push_back(j.at("makespan").get<double>());
  }
  return out;
}

// The certification table: one row per run.
struct Table {
  std::vector<std::string> head;
  std::vector<std::vector<std::string>> rows;
  std::string markdown() const {
    std::string s = "|";
    for (const auto& h : head) s += " " + h + " |";
    s += "\n|";
    for (size_t i = 0; i < head.size(); ++i) s += i < 2 ? "---|" : "---:|";
    s += "\n";
    for (const auto& r : rows) {
      s += "|";
      for (const auto& c : r) s += " " + c + " |";
      s += "\n";
    }
    return s;
  }
  std::string html() const {
    std::string s = "<table>\n<tr>";
    for (const auto& h : head) s += "<th>" + html_escape(h) + "</th>";
    s += "</tr>\n";
    for (const auto& r : rows) {
      s += "<tr>";
      for (const auto& c : r) s += "<td>" + html_escape(c) + "</td>";
      s += "</tr>\n";
    }
    return s + "</table>\n";
  }
};

Table certification_table(const std::vector<ProductResult>& results) {
  Table t;
  t.head = {"product", "trained", "seed", "ops", "T_nom", "T_rob", "learned: cooperative", "vs T_nom", "learned: T_worst", "vs T_rob"};
  for (const auto& b : results.front().values.baselines) t.head.push_back(b.name + " (coop / worst)");
  t.head.push_back("robust robot (coop / worst)");
  t.head.push_back("robust, then fast (coop / worst)");
  for (const auto& p : results)
    for (const auto& r : p.runs) {
      std::vector<std::string> row = {p.product->name, r.recipe, std::to_string(r.seed), std::to_string(p.ops()),
                                      bounds_text(p.values.nominal), bounds_text(p.values.robust),
                                      nominal_text(r.cert),
                                      r.cert.learned_nominal_complete ? pct(gap(r.cert.learned_nominal, p.values.nominal.value)) : "–",
                                      worst_text(r), learned_worst(r) ? pct(gap(*learned_worst(r), p.t_rob())) : "–"};
      for (const auto& b : p.values.baselines) {
        std::string worst = num(b.worst);
        if (!b.worst) {
          auto it = p.baseline_found.find(b.name);
          const bool found = it != p.baseline_found.end() && it->second.value;
          if (found && b.worst_upper) worst = fmt::format("{}–{}", *it->second.value, *b.worst_upper);
          else if (found) worst = fmt::format("≥ {}", *it->second.value);
          else if (b.worst_upper) worst = fmt::format("≤ {}", *b.worst_upper);
        }
        row.push_back(fmt::format("{} / {}", b.nominal, worst));
      }
      row.push_back(p.values.robust_cooperative ? fmt::format("{} / {}", *p.values.robust_cooperative, num(p.t_rob())) : "–");
      row.push_back(p.values.fastest_cooperative ? fmt::format("{} / {}", *p.values.fastest_cooperative, num(p.t_rob())) : "–");
      t.rows.push_back(row);
    }
  return t;
}

// The finding for one recipe, stated from the numbers.
std::string recipe_finding(const std::vector<ProductResult>& results, const Recipe& recipe, int seeds) {
  int exact_products = 0, robust_products = 0, exact_runs = 0, robust_runs = 0, unbounded = 0, nominal_runs = 0,
      nominal_ok = 0, beat_products = 0, compared_products = 0, all_runs = 0;
  std::vector<double> gaps;
  std::vector<std::string> beat, not_beat, trained_on;
  for (const auto& p : results) {
    int ok = 0, below = 0, compared = 0, mine_runs = 0;
    bool baseline_exact = true;
    const std::optional<int> best_baseline = best_baseline_worst(p, baseline_exact);
    for (const auto& r : p.runs) {
      if (r.recipe != recipe.name) continue;
      ++all_runs, ++mine_runs;
      if (r.cert.learned_worst.unbounded) ++unbounded;
      if (p.values.nominal.value) {
        ++nominal_runs;
        if (r.cert.learned_nominal_complete && *gap(r.cert.learned_nominal, p.values.nominal.value) <= kGoal + 1e-12) ++nominal_ok;
      }
      if (p.t_rob() && learned_worst(r)) {
        ++exact_runs;
        const double g = *gap(*learned_worst(r), p.t_rob());
        gaps.push_back(g);
        if (g <= kGoal + 1e-12) ++ok, ++robust_runs;
      } else if (p.t_rob()) {
        ++exact_runs;  // unbounded: counted, and not within the goal
      }
      std::optional<int> mine = learned_worst(r);
      const bool never_done = r.cert.learned_worst.unbounded || r.cert.learned_cut_off_at.has_value();
      if (!mine && !p.t_rob()) mine = r.cert.learned_worst_found;  // none when never done
      if (best_baseline && (mine || never_done)) {
        ++compared;
        below += mine && *mine < *best_baseline;
      }
    }
    if (!mine_runs) continue;
    trained_on.push_back(p.product->name);
    if (p.t_rob()) {
      ++exact_products;
      robust_products += ok == seeds;
    }
    if (compared) {
      ++compared_products;
      // Most seeds below the best baseline's worst case.
      if (2 * below > compared) beat_products++, beat.push_back(p.product->name);
      else not_beat.push_back(p.product->name);
    }
  }
  if (!all_runs) return "";
  std::sort(gaps.begin(), gaps.end());
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s.empty() ? std::string("none") : s;
  };
  std::string s = fmt::format(
      "Trained {} ({}): on {} of {} products with exact values, T_worst is within 5% of T_rob for {} "
      "({} of {} runs; median gap {}, largest {}).",
      recipe.what, join(trained_on), robust_products, exact_products, seeds == 1 ? std::string("its one seed") : fmt::format("all {} seeds", seeds),
      robust_runs, exact_runs,
      gaps.empty() ? "–" : pct(gaps[gaps.size() / 2]), gaps.empty() ? "–" : pct(gaps.back()));
  if (unbounded)
    s += fmt::format(" {} of {} of these robots can be stalled for ever by a human within the budgets (T_worst "
                     "unbounded): the greedy policy repeats a hold or a wait in a state the training never punished.",
                     unbounded, all_runs);
  s += fmt::format(" With the cooperative human the makespan is within 5% of T_nom in {} of {} runs.", nominal_ok, nominal_runs);
  s += fmt::format(" T_worst is below the best conventional baseline's on {} of {} products (most seeds): {}; not on: {}.",
                   beat_products, compared_products, join(beat), join(not_beat));
  return s;
}

std::string finding(const std::vector<ProductResult>& results, int seeds) {
  std::string s;
  for (const auto& r : recipes()) {
    const std::string f = recipe_finding(results, r, seeds);
    if (!f.empty()) s += (s.empty() ? "" : " ") + f;
  }
  return s;
}

Json run_json(const ProductResult& p, const RunResult& r) {
  const WorstCase& w = r.cert.learned_worst;
  Json j = {{"recipe", r.recipe}, {"seed", r.seed}, {"run", r.dir.string()}};
  j["learned"] = {{"nominal", r.cert.learned_nominal_complete ? Json(r.cert.learned_nominal) : Json(nullptr)},
                  {"nominal_cut_off_at", r.cert.learned_nominal_complete ? Json(nullptr) : Json(r.cert.learned_nominal)},
                  {"worst", w.value ? Json(*w.value) : Json(nullptr)},
                  {"worst_exact", w.value.has_value() || w.unbounded},
                  {"worst_unbounded", w.unbounded},
                  {"worst_at_most", w.value ? Json(*w.value) : w.at_most ? Json(*w.at_most) : Json(nullptr)},
                  {"worst_found", r.cert.learned_worst_found ? Json(*r.cert.learned_worst_found) : Json(nullptr)},
                  {"worst_found_by", r.cert.learned_worst_found_by},
                  {"worst_cut_off_at", r.cert.learned_cut_off_at ? Json(*r.cert.learned_cut_off_at) : Json(nullptr)},
                  {"worst_cut_off_by", r.cert.learned_cut_off_by},
                  {"worst_states", w.states}};
  const auto g = w.value ? gap(*w.value, p.t_rob()) : std::nullopt;
  j["gap_to_robust"] = g ? Json(*g) : Json(nullptr);
  j["training_episodes"] = r.makespans.size();
  return j;
}

Json bounds_json(const ValueBounds& b) {
  return {{"value", b.value ? Json(*b.value) : Json(nullptr)}, {"lower", b.lower},
          {"upper", b.upper ? Json(*b.upper) : Json(nullptr)}, {"method", b.method}, {"states", b.states}};
}

}  // namespace

StudyProduct generated_product(int ops, uint64_t seed) {
  GeneratorSettings g;
  g.ops = ops;
  g.order_strength = 0.5;
  g.seed = seed;
  AgentAssignment who;
  who.seed = seed;
  who.human = {1, 2};
  StudyProduct p;
  p.task = to_assembly(generate_product(g), who);
  p.name = fmt::format("gen{}", ops);
  p.origin = fmt::format("generated: {} operations, order strength {:.2f} (target 0.5), times 1..10, seed {}", ops,
                         order_strength(p.task), seed);
  p.task.name = p.name;
  return p;
}

fs::path study_assemblies(const std::vector<StudyProduct>& products, const AssemblyStudyOptions& o) {
  fs::create_directories(o.out / "runs");
  auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };

  // The exact values of each product, once.
  std::vector<ProductResult> results(products.size());
  for (size_t i = 0; i < products.size(); ++i) {
    results[i].product = &products[i];
    ValueOptions v = o.values;
    v.budget = products[i].task.human;
    results[i].values = compute_values(products[i].task, v);
    say(fmt::format("{}: T_nom {}, T_rob({}, {}) {} ({:.1f} s)", products[i].name, bounds_text(results[i].values.nominal),
                    v.budget.mistakes, v.budget.delay, bounds_text(results[i].values.robust), results[i].values.seconds));
  }

  // Train every run, o.workers at a time; each run is single-threaded and deterministic.
  // The worst-case human needs the exact programme: products past it train with RARL alone.
  struct Job {
    size_t product;
    const Recipe* recipe;
    int seed;
    fs::path dir;
  };
  auto run_dir = [&](const std::string& product, const Recipe& r, int seed) {
    return o.out / "runs" / (r.across ? fmt::format("{}-seed{}", r.name, seed) : fmt::format("{}-{}-seed{}", product, r.name, seed));
  };
  std::vector<Job> jobs;
  for (const auto& r : recipes()) {
    if (r.across) {  // one run per seed for every product
      for (int seed = 1; seed <= o.seeds; ++seed) {
        if (o.generalist_products.empty()) fs::remove_all(run_dir("", r, seed));  // none of an earlier study either
        else jobs.push_back({products.size(), &r, seed, run_dir("", r, seed)});
      }
      continue;
    }
    for (size_t i = 0; i < products.size(); ++i) {
      if (r.human == "worst-case" && !results[i].t_rob()) continue;
      for (int seed = 1; seed <= o.seeds; ++seed) jobs.push_back({i, &r, seed, run_dir(products[i].name, r, seed)});
    }
  }
  const bool reports = train_in_parallel(jobs.size(), o.workers, [&](size_t k) {
    const Job& j = jobs[k];
    fs::remove_all(j.dir);
    TrainConfig c = o.config;
    c.mode = j.recipe->mode;
    c.human = j.recipe->across ? o.generalist_humans : j.recipe->human;
    c.seed = static_cast<uint64_t>(j.seed);
    if (j.recipe->across) {
      c.network = "graph";
      c.generate = o.generalist_products;
      if (!o.generalist_teacher.empty()) c.teach = 1, c.teacher = o.generalist_teacher, c.teach_until = 0.5;
      Trainer(c, assembly_task_file(generalist_base(j.seed).task), j.dir).run();
      return fmt::format("trained the generalist seed {} -> {}", j.seed, j.dir.string());
    }
    Trainer(c, assembly_task_file(products[j.product].task), j.dir).run();
    return fmt::format("trained {} ({}) seed {} -> {}", products[j.product].name, j.recipe->name, j.seed, j.dir.string());
  }, o.progress, o.ranks);
  if (!reports) return {};  // another rank's share: rank 0 reports

  // Certify every run; draw each product's pictures.
  for (auto& p : results) {
    const AssemblyTask& task = p.product->task;
    const std::string& name = p.product->name;
    ValueOptions v = o.values;
    v.budget = task.human;
    // Past the exact T_rob the learned robots' worst case is rarely within reach either, and
    // every state asks the network: a smaller limit, then the humans' lower bound.
    if (!p.t_rob()) v.max_states = std::min<int64_t>(v.max_states, o.worst_case_states);
    std::vector<TrainedRun> adversaries;  // the RARL runs: their trained humans
    const TaskFile product_file = assembly_task_file(task);
    for (const auto& recipe : recipes()) {
      std::vector<TrainedRun> loaded;
      std::vector<RunResult> mine;
      for (int seed = 1; seed <= o.seeds; ++seed) {
        const fs::path dir = run_dir(name, recipe, seed);
        if (!fs::exists(dir / run_files::kPolicy)) continue;
        RunResult r;
        r.recipe = recipe.name;
        r.seed = seed;
        r.dir = dir;
        loaded.push_back(recipe.across ? load_trained_run(dir, &product_file) : load_trained_run(dir));
        r.cert = certify(loaded.back(), p.values, v);
        r.makespans = read_makespans(dir / run_files::kMetrics);
        mine.push_back(std::move(r));
      }
      if (mine.empty()) continue;
      // Pictures: seed 1's robot with the cooperative human and against its worst human; the
      // learning curves of every seed.
      const std::string stem = name + "-" + recipe.name;
      GanttMarks marks;
      marks.nominal = p.values.nominal.value;
      marks.robust = p.t_rob();
      const PlayedEpisode coop = play(task, learned_chooser(*loaded.front().robot, Agent::robot, true),
                                      scripted_chooser("cooperative", task, 1, "study"));
      marks.title = fmt::format("{}: the robot trained {} (seed 1) with the cooperative human, makespan {}", name,
                                recipe.name, coop.end.t);
      for (const char* ext : {".png", ".svg"}) draw_gantt(task, coop.schedule, marks, o.out / (stem + "-cooperative" + ext));
      const WorstCase& w = mine.front().cert.learned_worst;
      if (w.value) {
        marks.title = fmt::format("{}: the robot trained {} (seed 1) against its worst-case human, T_worst {}", name,
                                  recipe.name, *w.value);
        for (const char* ext : {".png", ".svg"}) draw_gantt(task, w.episode.schedule, marks, o.out / (stem + "-worst" + ext));
      }
      if (recipe.across) {  // its curve is of the training products, the same for every product
        for (auto& r : mine) p.runs.push_back(std::move(r));
        continue;
      }
      Chart curve;
      curve.title = fmt::format("{}, trained {}: makespan per training episode (dots), mean of the last 100 (lines)",
                                name, recipe.name);
      curve.x_label = "training episode";
      curve.y_label = "makespan";
      const Rgb seed_colours[] = {kRobotColour, {30, 80, 200}, {230, 140, 20}, {120, 60, 160}, {20, 150, 150}};
      for (const auto& r : mine) {
        const Rgb colour = seed_colours[(r.seed - 1) % 5];
        ChartSeries dots{"", colour, {}, r.makespans, true, false, 0.08};
        for (size_t i = 0; i < r.makespans.size(); ++i) dots.x.push_back(static_cast<double>(i));
        ChartSeries mean{fmt::format("seed {}", r.seed), colour, dots.x, running_mean(r.makespans, 100), false, true};
        curve.series.push_back(std::move(dots));
        curve.series.push_back(std::move(mean));
      }
      if (p.values.nominal.value) curve.lines.push_back({"T_nom", static_cast<double>(*p.values.nominal.value), {90, 90, 90}});
      if (p.t_rob()) curve.lines.push_back({"T_rob", static_cast<double>(*p.t_rob()), kRobustLineColour});
      for (const char* ext : {".png", ".svg"}) draw_chart(curve, o.out / (stem + "-curve" + ext));
      for (auto& r : mine) p.runs.push_back(std::move(r));
      if (recipe.mode == "adversarial")
        for (auto& run : loaded) adversaries.push_back(std::move(run));
    }
    // Baselines past the exact programme: their worst case as the trained adversaries and the
    // scripted humans find it.
    for (const auto& b : p.values.baselines) {
      if (b.worst) continue;
      const PriorityRule rule = b.name == "critical-path" ? critical_path_rule(task) : plan_rule(task, p.values.nominal_plan);
      std::vector<NamedChooser> humans;
      for (auto& run : adversaries)
        humans.push_back({fmt::format("trained (seed {})", run.config().seed), learned_chooser(*run.human, Agent::human, true), 1});
      for (const char* m : {"random", "sloppy", "slow"}) humans.push_back({m, scripted_chooser(m, task, 1, "study"), 20});
      p.baseline_found[b.name] = worst_found(task, rule_chooser(rule, Agent::robot), humans);
    }
    say(fmt::format("certified {}", name));
  }

  // (T_worst - T_rob) / T_rob against the number of operations.
  Chart g;
  g.title = "How far each learned robot's worst case is from the robust optimum";
  g.x_label = "operations";
  g.y_label = "(T_worst - T_rob) / T_rob, %";
  ChartSeries rarl{"trained with RARL (each seed)", kRobotColour, {}, {}, true, false, 0.7};
  ChartSeries oracle{"trained against the worst case", {30, 80, 200}, {}, {}, true, false, 0.7};
  ChartSeries generalist{"generalist, zero-shot", {230, 140, 20}, {}, {}, true, false, 0.7};
  ChartSeries baseline{"best baseline", {110, 110, 110}, {}, {}, true, false, 0.7};
  for (const auto& p : results) {
    if (!p.t_rob()) continue;
    for (const auto& r : p.runs) {
      if (!learned_worst(r)) continue;
      ChartSeries& s = r.recipe == "rarl" ? rarl : r.recipe == "oracle" ? oracle : generalist;
      s.x.push_back(p.ops());
      s.y.push_back(100 * *gap(*learned_worst(r), p.t_rob()));
    }
    bool exact = true;
    const auto best = best_baseline_worst(p, exact);
    if (best && exact) baseline.x.push_back(p.ops()), baseline.y.push_back(100 * *gap(*best, p.t_rob()));
  }
  g.series = {baseline, rarl, oracle, generalist};
  g.lines.push_back({"goal: 5%", 5, kRobustLineColour});
  g.y_min = 0;
  for (const char* ext : {".png", ".svg"}) draw_chart(g, o.out / (std::string("gap") + ext));

  // The report.
  const Table table = certification_table(results);
  const std::string found = finding(results, o.seeds);
  Json j;
  j["finding"] = found;
  j["seeds"] = o.seeds;
  j["total_steps"] = o.config.total_steps;
  Json list = Json::array();
  for (const auto& p : results) {
    Json pj = {{"name", p.product->name}, {"origin", p.product->origin}, {"operations", p.ops()},
               {"budget", {{"mistakes", p.values.budget.mistakes}, {"delay", p.values.budget.delay}}},
               {"nominal", bounds_json(p.values.nominal)}, {"robust", bounds_json(p.values.robust)}};
    Json baselines = Json::object();
    for (const auto& b : p.values.baselines) {
      auto it = p.baseline_found.find(b.name);
      baselines[b.name] = {{"nominal", b.nominal},
                           {"worst", b.worst ? Json(*b.worst) : Json(nullptr)},
                           {"worst_at_most", b.worst ? Json(*b.worst) : b.worst_upper ? Json(*b.worst_upper) : Json(nullptr)},
                           {"worst_found", it != p.baseline_found.end() && it->second.value ? Json(*it->second.value) : Json(nullptr)}};
    }
    pj["baselines"] = baselines;
    pj["robust_robot"] = {{"nominal", p.values.robust_cooperative ? Json(*p.values.robust_cooperative) : Json(nullptr)},
                          {"worst", p.t_rob() ? Json(*p.t_rob()) : Json(nullptr)}};
    pj["robust_fast_robot"] = {{"nominal", p.values.fastest_cooperative ? Json(*p.values.fastest_cooperative) : Json(nullptr)},
                               {"worst", p.t_rob() ? Json(*p.t_rob()) : Json(nullptr)}};
    Json runs = Json::array();
    for (const auto& r : p.runs) runs.push_back(run_json(p, r));
    pj["runs"] = runs;
    list.push_back(pj);
  }
  j["products"] = list;
  write_file_atomic(o.out / "results.json", j.dump(2) + "\n");

  std::string md = "# Robust robots for assemblies: the study\n\n" + found + "\n\n";
  md += fmt::format("{} seeds per product and recipe, {} environment steps per run; rarl: adversarial training with a "
                    "learning human ({} schedule); oracle: training against the exact worst-case human, refreshed every "
                    "{} iterations (products the exact programme can solve); generalist: one graph policy per seed "
                    "trained on generated products only ({}, humans {}, teacher {}), played on each product zero-shot. "
                    "T_worst of a learned robot is exact (dynamic programming against its greedy policy) where the "
                    "programme can run; \"≥\" marks the worst the trained adversaries and the scripted humans reached. "
                    "\"coop\": with the cooperative human.\n\n",
                    o.seeds, o.config.total_steps, o.config.schedule, o.config.oracle_every, o.generalist_products,
                    o.generalist_humans, o.generalist_teacher.empty() ? "none" : o.generalist_teacher + " until half the run");
  md += table.markdown() + "\n";
  for (const auto& p : results) md += fmt::format("- {}: {}\n", p.product->name, p.product->origin);
  md += "\n![gap](gap.png)\n";
  write_file_atomic(o.out / "results.md", md);

  std::string html = "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>rarl: assembly study</title>\n"
                     "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto}table{border-collapse:collapse;"
                     "font-size:13px}td,th{border:1px solid #ccc;padding:3px 6px;text-align:right}img{max-width:100%}"
                     "</style></head><body>\n<h1>Robust robots for assemblies</h1>\n";
  html += "<p><b>Finding.</b> " + html_escape(found) + "</p>\n";
  html += table.html();
  const auto figure = [](const std::string& png, const std::string& caption) {
    return "<figure><a href=\"" + png.substr(0, png.size() - 4) + ".svg\"><img src=\"" + png + "\"></a><figcaption>" +
           html_escape(caption) + "</figcaption></figure>\n";
  };
  html += "<h2>Worst case against the number of operations</h2>\n" +
          figure("gap.png", "(T_worst - T_rob) / T_rob of every learned robot and of the best baseline, where T_rob is exact, "
                            "against the product's number of operations; the dashed line is the 5% goal.");
  for (const auto& p : results) {
    const std::string& name = p.product->name;
    html += "<h2>" + html_escape(name) + "</h2>\n<p>" + html_escape(p.product->origin) + "</p>\n";
    for (const auto& r : recipes()) {
      const RunResult* first = nullptr;
      for (const auto& run : p.runs)
        if (run.recipe == r.name && !first) first = &run;
      if (!first) continue;
      const std::string stem = name + "-" + r.name;
      if (fs::exists(o.out / (stem + "-curve.png")))
        html += figure(stem + "-curve.png", fmt::format("{}, trained {}: the makespan of every training episode, each seed "
                                                        "(dots), and the mean of the last 100 (lines), against T_nom and T_rob.",
                                                        name, r.name));
      if (fs::exists(o.out / (stem + "-cooperative.png")))
        html += figure(stem + "-cooperative.png", fmt::format("{}, trained {} (seed {}): the learned robot with the cooperative "
                                                              "human, makespan {}.",
                                                              name, r.name, first->seed, nominal_text(first->cert)));
      if (fs::exists(o.out / (stem + "-worst.png")))
        html += figure(stem + "-worst.png", fmt::format("{}, trained {} (seed {}): the learned robot against its exact worst-case "
                                                        "human, T_worst {}.",
                                                        name, r.name, first->seed, worst_text(*first)));
      else  // say why there is no picture rather than leave a hole
        html += "<p class=\"missing\">" +
                html_escape(fmt::format("{}, trained {} (seed {}): no worst-case chart: its T_worst is {} ({}).", name, r.name,
                                        first->seed, worst_text(*first),
                                        first->cert.learned_worst.unbounded ? "a human within the budgets keeps it from finishing"
                                                                            : "past the exact programme: no worst human's episode to draw")) +
                "</p>\n";
    }
  }
  html += "</body></html>\n";
  write_file_atomic(o.out / "index.html", html);
  return o.out / "index.html";
}

}  // namespace rarl
