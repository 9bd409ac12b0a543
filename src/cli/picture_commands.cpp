// `rarl plot RUN` (Figure 3, any run) and `rarl render RUN` (pictures of one greedy episode, as the
// run's kind draws them: for the grid, Figure 2 frames and an animated GIF).
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "core/kind.hpp"
#include "report/returns_plot.hpp"
#include "rl/trained_run.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

namespace fs = std::filesystem;

fs::path output_dir(const std::string& out, const std::string& run) {
  const fs::path dir = out.empty() ? fs::path(run) : fs::path(out);
  fs::create_directories(dir);
  return dir;
}

struct Plot {
  std::string run, out;
  int run_it() const {
    run_files::require_run(run);
    const ReturnSeries series = read_returns(fs::path(run) / run_files::kMetrics);
    if (series.robot.empty() && series.human.empty())
      throw InputError({run, 0, 0}, "has no finished episodes in metrics.jsonl", "expected a run that trained");
    const fs::path dir = output_dir(out, run);
    for (const char* name : {"figure3.png", "figure3.svg"}) {
      plot_returns(series, dir / name);
      std::cout << (dir / name).string() << "\n";
    }
    for (const char* name : {"figure3-late.png", "figure3-late.svg"}) {
      plot_late_returns(series, dir / name);
      std::cout << (dir / name).string() << "\n";
    }
    return 0;
  }
};

struct Render {
  std::string run, out;
  RenderRequest request;
  int run_it() {
    TrainedRun r = load_trained_run(run);
    request.out = out.empty() ? fs::path(run) : fs::path(out);
    for (const fs::path& file : r.kind().render(r, request)) std::cout << file.string() << "\n";
    return 0;
  }
};

}  // namespace

void add_picture_commands(CLI::App& app, std::vector<Command>& commands) {
  auto p = std::make_shared<Plot>();
  CLI::App* plot = app.add_subcommand("plot", "draw the paper's Figure 3 for a run: returns per episode, robot red, human green");
  plot->add_option("run", p->run, "the run folder")->required();
  plot->add_option("--out", p->out, "folder for figure3.png and figure3.svg; default: the run folder")->type_name("DIR");
  plot->footer("Example:\n  rarl plot runs/workcell-adversarial-seed1");
  commands.push_back({plot, [p] { return p->run_it(); }});

  auto r = std::make_shared<Render>();
  CLI::App* render = app.add_subcommand("render", "draw one greedy evaluation episode as in the paper's Figure 2, and as a GIF");
  render->add_option("run", r->run, "the run folder")->required();
  render->add_option("--human", r->request.human, "the human model to play against (see rarl eval --help)")->type_name("MODEL");
  render->add_option("--seed", r->request.seed, "seed of a random human model");
  render->add_option("--out", r->out, "folder for start.png, grid.png, grid.svg and episode.gif; default: the run folder")
      ->type_name("DIR");
  render->footer("Example:\n  rarl render runs/workcell-adversarial-seed1 --out pictures");
  commands.push_back({render, [r] { return r->run_it(); }});
}

}  // namespace rarl::cli
