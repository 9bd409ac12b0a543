#include "kinds/grid/grid_reproduction.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "kinds/grid/grid_eval.hpp"
#include "kinds/grid/grid_frames.hpp"
#include "kinds/grid/grid_humans.hpp"
#include "kinds/grid/grid_pictures.hpp"
#include "report/html.hpp"
#include "report/parallel_runs.hpp"
#include "report/returns_plot.hpp"
#include "rl/trained_run.hpp"
#include "rl/trainer.hpp"
#include "util/atomic_file.hpp"

namespace rarl {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct Job {
  std::string mode;
  int seed;
  fs::path dir;
};

struct Row {
  std::string robot, human_model;
  int seed;
  GridEvaluation ev;
};

std::string pct(double x) { return fmt::format("{:.0f}%", 100 * x); }

std::string terminals_text(const AgentEvaluation& a, int episodes) {
  std::string s;
  for (const auto& [state, n] : a.terminals) s += fmt::format("{}{}: {}", s.empty() ? "" : ", ", state, pct(double(n) / episodes));
  if (a.no_terminal) s += fmt::format("{}none: {}", s.empty() ? "" : ", ", pct(double(a.no_terminal) / episodes));
  return s;
}

Json agent_json(const AgentEvaluation& a, int episodes) {
  Json t = Json::object();
  for (const auto& [s, n] : a.terminals) t[std::to_string(s)] = double(n) / episodes;
  return {{"terminal_rate", t}, {"mean_return", a.mean_return}};
}

// The finding, stated from the numbers: where the trained pair ends, and what fixed humans do.
std::string finding(const std::vector<Row>& rows, int seeds) {
  int paper = 0;
  for (const Row& r : rows)
    if (r.robot == "adversarial" && r.human_model == "trained" && r.ev.completion_rate == 1.0 &&
        r.ev.human.terminals.count(20) && r.ev.human.terminals.at(20) == r.ev.episodes)
      ++paper;
  std::string s = fmt::format(
      "With the trained adversary, {} of {} seeds reach the paper's outcome: the human goes to the correct "
      "product and the robot follows, every greedy episode completed.",
      paper, seeds);
  // Which robot lets a human who gives way through to completion.
  for (const char* robot : {"single", "adversarial"}) {
    double rate = 0;
    int n = 0;
    for (const Row& r : rows)
      if (r.robot == robot && r.human_model.rfind("yielding", 0) == 0) rate += r.ev.completion_rate, ++n;
    if (n)
      s += fmt::format(" The robot {} lets the yielding human through to completion in {:.0f}% of episodes (mean over "
                       "seeds).",
                       std::string(robot) == "single" ? "trained alone" : "trained with the learning human", 100 * rate / n);
  }
  for (const Row& r : rows) {
    if (r.seed != 1 || r.robot != "adversarial") continue;
    if (r.ev.completion_rate == 0 && r.ev.collisions_per_episode > 0)
      s += fmt::format(" Against the {} human no episode completes: {:.0f} blocked moves per episode, and the robot "
                       "is paid {:+.0f} for them (its collision reward exceeds its move reward).",
                       r.human_model, r.ev.collisions_per_episode, r.ev.robot.mean_return);
  }
  return s;
}

}  // namespace

fs::path reproduce_paper(const TaskFile& task_file, const ReproduceOptions& o) {
  const GridTask& task = task_file.as<GridTask>();
  fs::create_directories(o.out / "runs");
  auto say = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };

  // Train every run, o.workers at a time; each run is single-threaded and deterministic.
  std::vector<Job> jobs;
  for (int seed = 1; seed <= o.seeds; ++seed)
    for (const char* mode : {"single", "adversarial"})
      jobs.push_back({mode, seed, o.out / "runs" / fmt::format("{}-seed{}", mode, seed)});
  const bool reports = train_in_parallel(jobs.size(), o.workers, [&](size_t i) {
    const Job& j = jobs[i];
    fs::remove_all(j.dir);
    TrainConfig c = o.config;
    c.mode = j.mode;
    c.seed = static_cast<uint64_t>(j.seed);
    Trainer(c, task_file, j.dir).run();
    return fmt::format("trained {} seed {} -> {}", j.mode, j.seed, j.dir.string());
  }, o.progress, o.ranks);
  if (!reports) return {};  // another rank's share: rank 0 reports

  // Evaluate every robot against every human model (the trained adversary of the same seed).
  std::vector<Row> rows;
  const std::vector<std::string> models = {"trained", "random", "wrong-terminal", "noisy-expert", "yielding", "turn-back", "stubborn"};
  for (int seed = 1; seed <= o.seeds; ++seed) {
    TrainedRun single = load_trained_run(o.out / "runs" / fmt::format("single-seed{}", seed));
    TrainedRun adversarial = load_trained_run(o.out / "runs" / fmt::format("adversarial-seed{}", seed));
    for (auto* run : {&single, &adversarial}) {
      for (const auto& m : models) {
        auto human = make_grid_human(m, task, adversarial.human.get(), true, static_cast<uint64_t>(seed), "reproduce");
        rows.push_back({run->config().mode, human->name(), seed,
                        evaluate_with_human(task, learner_policy(*run->robot, true), *human, o.episodes, true)});
      }
    }
    say(fmt::format("evaluated seed {}", seed));
  }

  // Figures: Figure 3 per seed, and the first seed's adversarial episode as in Figure 2.
  for (int seed = 1; seed <= o.seeds; ++seed) {
    const ReturnSeries series = read_returns(o.out / "runs" / fmt::format("adversarial-seed{}", seed) / run_files::kMetrics);
    plot_returns(series, o.out / fmt::format("figure3-seed{}.png", seed));
    plot_returns(series, o.out / fmt::format("figure3-seed{}.svg", seed));
    for (const char* ext : {".png", ".svg"}) plot_late_returns(series, o.out / fmt::format("figure3-late-seed{}{}", seed, ext));
  }
  const Row& shown = *std::find_if(rows.begin(), rows.end(), [](const Row& r) {
    return r.seed == 1 && r.robot == "adversarial" && r.human_model == "trained";
  });
  const std::vector<GridFrame> frames = episode_frames(task, shown.ev.moves, true);
  render_frame(task, frames.front(), o.out / "start.png");
  render_frame(task, frames.back(), o.out / "grid.png");
  render_frame(task, frames.back(), o.out / "grid.svg");
  write_gif(task, frames, o.out / "episode.gif");
  say("drew the figures");

  // The tables, three ways.
  Json results;
  results["task"] = task.name;
  results["seeds"] = o.seeds;
  results["episodes_per_cell"] = o.episodes;
  results["total_steps_per_run"] = o.config.total_steps;
  results["finding"] = finding(rows, o.seeds);
  results["rows"] = Json::array();
  std::string md = fmt::format("# Reproduction: {}\n\n{}\n\n", task.name, finding(rows, o.seeds));
  md += "| seed | robot | human model | completion | steps | collisions / episode | wrong product | robot return | human return | human ends at |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|\n";
  std::string table = "<table><tr><th>seed</th><th>robot</th><th>human model</th><th>completion</th><th>steps</th>"
                      "<th>collisions / episode</th><th>wrong product</th><th>robot return</th><th>human return</th>"
                      "<th>human ends at</th></tr>\n";
  for (const Row& r : rows) {
    const GridEvaluation& ev = r.ev;
    const std::string cells[] = {std::to_string(r.seed), r.robot == "single" ? "trained alone" : "trained with the human",
                                 r.human_model, pct(ev.completion_rate),
                                 ev.completion_rate > 0 ? fmt::format("{:.1f}", ev.mean_steps_to_completion) : "-",
                                 fmt::format("{:.2f}", ev.collisions_per_episode), pct(ev.wrong_product_rate),
                                 fmt::format("{:.2f}", ev.robot.mean_return),
                                 fmt::format("{:.2f}", ev.human.mean_return), terminals_text(ev.human, ev.episodes)};
    md += "|";
    table += "<tr>";
    for (const auto& c : cells) md += " " + c + " |", table += "<td>" + html_escape(c) + "</td>";
    md += "\n";
    table += "</tr>\n";
    results["rows"].push_back({{"seed", r.seed}, {"robot", r.robot}, {"human_model", r.human_model},
                               {"completion_rate", ev.completion_rate}, {"mean_steps_to_completion", ev.mean_steps_to_completion},
                               {"collisions_per_episode", ev.collisions_per_episode},
                               {"wrong_product_rate", ev.wrong_product_rate}, {"robot", agent_json(ev.robot, ev.episodes)},
                               {"human", agent_json(ev.human, ev.episodes)}});
  }
  table += "</table>\n";
  std::string figures;
  for (int seed = 1; seed <= o.seeds; ++seed)
    figures += fmt::format("<figure><a href=\"figure3-seed{0}.svg\"><img src=\"figure3-seed{0}.png\" width=\"720\"></a>"
                           "<figcaption>Seed {0}: per-episode return (dots) and mean of the last 50 episodes (lines); "
                           "robot red, human green.</figcaption></figure>\n"
                           "<figure><a href=\"figure3-late-seed{0}.svg\"><img src=\"figure3-late-seed{0}.png\" width=\"720\"></a>"
                           "<figcaption>Seed {0}, the late phase: the same after the first 10% of episodes, on its own "
                           "scale (the early returns of -1,500 flatten it above).</figcaption></figure>\n",
                           seed);
  const std::string html = fmt::format(R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>rarl reproduction: {0}</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:4px 8px;font-size:14px}}figure{{display:inline-block;margin:1em}}</style></head>
<body><h1>Robust adversarial RL for collaborative assembly: reproduction on '{0}'</h1>
<p>{1}</p>
<p>{2} seeds; each run {3} environment time steps; {4} greedy episodes per table cell.
Files: <a href="results.md">results.md</a>, <a href="results.json">results.json</a>.</p>
<h2>The trained pair (seed 1), as in the paper's Figure 2</h2>
<figure><img src="start.png"><figcaption>Start</figcaption></figure>
<figure><a href="grid.svg"><img src="grid.png"></a><figcaption>End: the paths (robot red, human green)</figcaption></figure>
<figure><img src="episode.gif"><figcaption>The episode</figcaption></figure>
<h2>Training, as in the paper's Figure 3</h2>
{5}
<h2>Robustness: every robot against every human model</h2>
{6}
</body></html>
)",
                                       html_escape(task.name), html_escape(finding(rows, o.seeds)), o.seeds,
                                       o.config.total_steps, o.episodes, figures, table);
  write_file_atomic(o.out / "results.json", results.dump(2) + "\n");
  write_file_atomic(o.out / "results.md", md);
  write_file_atomic(o.out / "index.html", html);
  return o.out / "index.html";
}

}  // namespace rarl
