// `rarl reproduce`: the paper's experiment (the grid), or with --suite assembly the study of
// robust robots on assembly products; several seeds, one report folder.
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/rank_launcher.hpp"
#include "cli/task_options.hpp"
#include "core/kind.hpp"
#include "core/kind_registry.hpp"

namespace rarl::cli {
namespace {

// The kinds' studies by suite name; a file without `kind:` is the paper's, whose study is the default.
std::vector<std::string> suites() {
  std::vector<std::string> names;
  for (const Kind* k : registered_kinds()) names.emplace_back(k->suite());
  return names;
}

namespace fs = std::filesystem;

struct Reproduce {
  TaskOptions task;
  std::string suite{find_kind(kUnnamedKind)->suite()};
  ReproduceRequest request;
  int nproc = 0;

  Reproduce() {
    request.products = {"tasks/gearbox_assembly.yaml", "tasks/pump.yaml", "tasks/drive_unit.yaml"};
    request.sizes = {10, 20, 50};
  }

  int run() {
    if (nproc > 0) return launch_ranks(nproc, command_line_of_a_rank());
    return run_as_a_rank([this](Collective* ranks) { return reproduce(ranks); });
  }

  int reproduce(Collective* ranks) {
    request.ranks = ranks;
    const std::string who = ranks && ranks->rank() > 0 ? fmt::format("rank {}: ", ranks->rank()) : "";
    const Kind* kind = nullptr;
    for (const Kind* k : registered_kinds())
      if (k->suite() == suite) kind = k;
    request.task_file = task.file;
    request.task_overrides = task.task_overrides();
    request.train_overrides = task.train_overrides();
    request.progress = [who](const std::string& line) { std::cerr << who << line << "\n"; };
    const fs::path index = kind->reproduce(request);
    if (index.empty()) return 0;  // another rank's: rank 0 reports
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
  cmd->add_option("--suite", r->suite, "paper (the grid case study, default) or assembly")->check(CLI::IsMember(suites()));
  cmd->add_option("--config", r->request.config_file, "training config for every run (YAML, train: mapping)")->type_name("FILE");
  cmd->add_option("--seeds", r->request.seeds, "seeds 1..N")->check(CLI::Range(1, 100));
  cmd->add_option("--episodes", r->request.episodes, "paper: greedy episodes per evaluation cell")->check(CLI::Range(1, 100000));
  cmd->add_option("--workers", r->request.workers, "runs trained at once")->check(CLI::Range(1, 64));
  cmd->add_option("--nproc", r->nproc,
                  "spread the runs over N ranks started on this machine (run i on rank i mod N, --workers at a time "
                  "each); rank 0 evaluates and reports once all are trained. On several machines sharing the --out "
                  "folder set MASTER_ADDR, MASTER_PORT, WORLD_SIZE and RANK instead, as for rarl train")
      ->type_name("N")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--out", r->request.out, "report folder; default reports/reproduction, or reports/assembly")->type_name("DIR");
  cmd->add_option("--products", r->request.products, "assembly: the example products (task files)")->type_name("FILE...");
  cmd->add_option("--sizes", r->request.sizes, "assembly: generated products of these many operations; default 10 20 50")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-states", r->request.max_states, "assembly: the exact programme's state limit; default 4000000")
      ->check(CLI::Range(int64_t{1}, int64_t{1'000'000'000}));
  cmd->footer("Examples:\n  rarl reproduce --seeds 3 --out reports/reproduction\n"
              "  rarl reproduce --suite assembly            the assembly study (about 10 minutes on two cores)\n"
              "  rarl reproduce --suite assembly --seeds 1 --sizes 10 --products tasks/pump.yaml\n"
              "  rarl reproduce --seeds 3 --nproc 2 --workers 1     the runs spread over two ranks\n"
              "--set train.KEY=VALUE changes every run's config; other --set keys change the task (paper suite).");
  commands.push_back({cmd, [r] { return r->run(); }});
}

}  // namespace rarl::cli
