// `rarl reproduce`: the paper's experiment (the grid), or with --suite assembly the study of
// robust robots on assembly products; several seeds, one report folder.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/task_options.hpp"
#include "report/assembly_study.hpp"
#include "report/reproduce.hpp"
#include "task/task_file.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

struct Reproduce {
  TaskOptions task;
  std::string config_file, out, suite = "paper";
  int seeds = 3, episodes = 100, workers = 2;
  std::vector<std::string> products = {"tasks/gearbox_assembly.yaml", "tasks/pump.yaml", "tasks/drive_unit.yaml"};
  std::vector<int> sizes = {10, 20, 50};
  int64_t max_states = 4'000'000;

  int run() const {
    if (suite == "assembly") return assembly();
    ReproduceOptions o;
    o.seeds = seeds;
    o.episodes = episodes;
    o.workers = workers;
    o.out = out.empty() ? "reports/reproduction" : out;
    o.config = load_train_config(config_file, task.train_overrides());
    o.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    const Task t = task.load();
    std::cerr << "reproducing on '" << t.name << "': " << seeds << " seeds x (robot alone, robot with a learning human)\n";
    const auto index = reproduce(t, o);
    std::cout << index.string() << "\n";
    std::cerr << "report: " << index.string() << " (open it in a browser)\n";
    return 0;
  }

  int assembly() const {
    if (!task.file.empty())
      throw InputError({"--task", 0, 0}, "the assembly suite takes its products from --products and --sizes",
                       "expected --products FILE... (assembly task files)");
    AssemblyStudyOptions o;
    o.seeds = seeds;
    o.workers = workers;
    o.out = out.empty() ? "reports/assembly" : out;
    // The suite's defaults: the same budget for every product, and the worst-case human
    // refreshed every 5 iterations, set so the whole study of 3 seeds fits in 15 minutes on two
    // cores (README, "The assembly study"); --set train.KEY=VALUE overrides them.
    std::vector<Override> overrides = {{"train.total_steps", "200000"}, {"train.oracle_every", "5"}};
    for (const auto& s : task.train_overrides()) overrides.push_back(s);
    o.config = load_train_config(config_file, overrides);
    o.values.max_states = max_states;
    o.progress = [](const std::string& line) { std::cerr << line << "\n"; };
    std::vector<StudyProduct> list;
    for (const auto& f : products) {
      AnyTask t = load_any_task_file(f);
      if (kind_of(t) != TaskKind::assembly)
        throw InputError({f, 0, 0}, "is a grid task", "expected assembly task files (kind: assembly)");
      StudyProduct p;
      p.task = std::get<AssemblyTask>(std::move(t));
      p.name = p.task.name;
      p.origin = "example " + f;
      list.push_back(std::move(p));
    }
    for (int n : sizes) list.push_back(generated_product(n, 1));
    std::cerr << fmt::format("assembly study: {} products x {} seeds, adversarial training, {} steps per run\n", list.size(),
                             seeds, o.config.total_steps);
    const auto index = study_assemblies(list, o);
    std::cout << index.string() << "\n";
    std::cerr << "report: " << index.string() << " (open it in a browser)\n";
    return 0;
  }
};

}  // namespace

void add_reproduce_command(CLI::App& app, std::vector<Command>& commands) {
  auto r = std::make_shared<Reproduce>();
  r->task.takes_train_settings = true;
  CLI::App* cmd = app.add_subcommand("reproduce", "the paper's experiment (train alone and adversarially, evaluate against "
                                                  "every human model), or --suite assembly: robust robots on assembly "
                                                  "products, certified; writes an HTML report");
  r->task.add_to(*cmd);
  cmd->add_option("--suite", r->suite, "paper (the grid case study, default) or assembly")
      ->check(CLI::IsMember({"paper", "assembly"}));
  cmd->add_option("--config", r->config_file, "training config for every run (YAML, train: mapping)")->type_name("FILE");
  cmd->add_option("--seeds", r->seeds, "seeds 1..N")->check(CLI::Range(1, 100));
  cmd->add_option("--episodes", r->episodes, "paper: greedy episodes per evaluation cell")->check(CLI::Range(1, 100000));
  cmd->add_option("--workers", r->workers, "runs trained at once")->check(CLI::Range(1, 64));
  cmd->add_option("--out", r->out, "report folder; default reports/reproduction, or reports/assembly")->type_name("DIR");
  cmd->add_option("--products", r->products, "assembly: the example products (task files)")->type_name("FILE...");
  cmd->add_option("--sizes", r->sizes, "assembly: generated products of these many operations; default 10 20 50")
      ->check(CLI::Range(1, kMaxOperations));
  cmd->add_option("--max-states", r->max_states, "assembly: the exact programme's state limit; default 4000000")
      ->check(CLI::Range(int64_t{1}, int64_t{1'000'000'000}));
  cmd->footer("Examples:\n  rarl reproduce --seeds 3 --out reports/reproduction\n"
              "  rarl reproduce --suite assembly            the assembly study (about 10 minutes on two cores)\n"
              "  rarl reproduce --suite assembly --seeds 1 --sizes 10 --products tasks/pump.yaml\n"
              "--set train.KEY=VALUE changes every run's config; other --set keys change the task (paper suite).");
  commands.push_back({cmd, [r] { return r->run(); }});
}

}  // namespace rarl::cli
