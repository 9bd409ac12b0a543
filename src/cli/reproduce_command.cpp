// `rarl reproduce`: the paper's experiment, several seeds, one report folder.
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "cli/task_options.hpp"
#include "report/reproduce.hpp"

namespace rarl::cli {
namespace {

struct Reproduce {
  TaskOptions task;
  std::string config_file, out = "reports/reproduction";
  int seeds = 3, episodes = 100, workers = 2;

  int run() const {
    ReproduceOptions o;
    o.seeds = seeds;
    o.episodes = episodes;
    o.workers = workers;
    o.out = out;
    o.config = load_train_config(config_file, task.train_overrides());
    o.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    const Task t = task.load();
    std::cerr << "reproducing on '" << t.name << "': " << seeds << " seeds x (robot alone, robot with a learning human)\n";
    const auto index = reproduce(t, o);
    std::cout << index.string() << "\n";
    std::cerr << "report: " << index.string() << " (open it in a browser)\n";
    return 0;
  }
};

}  // namespace

void add_reproduce_command(CLI::App& app, std::vector<Command>& commands) {
  auto r = std::make_shared<Reproduce>();
  r->task.takes_train_settings = true;
  CLI::App* cmd = app.add_subcommand("reproduce", "the paper's experiment: train alone and adversarially for several seeds, "
                                                  "evaluate against every human model, write an HTML report");
  r->task.add_to(*cmd);
  cmd->add_option("--config", r->config_file, "training config for every run (YAML, train: mapping)")->type_name("FILE");
  cmd->add_option("--seeds", r->seeds, "seeds 1..N")->check(CLI::Range(1, 100));
  cmd->add_option("--episodes", r->episodes, "greedy episodes per evaluation cell")->check(CLI::Range(1, 100000));
  cmd->add_option("--workers", r->workers, "runs trained at once")->check(CLI::Range(1, 64));
  cmd->add_option("--out", r->out, "report folder")->type_name("DIR");
  cmd->footer("Example:\n  rarl reproduce --seeds 3 --out reports/reproduction\n"
              "--set train.KEY=VALUE changes every run's config; other --set keys change the task.");
  commands.push_back({cmd, [r] { return r->run(); }});
}

}  // namespace rarl::cli
