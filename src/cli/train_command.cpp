// `rarl train`: PPO training of the robot; a run folder per run; --resume continues one.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli/commands.hpp"
#include "cli/rank_launcher.hpp"
#include "cli/task_options.hpp"
#include "core/kind.hpp"
#include "rl/trainer.hpp"
#include "util/input_error.hpp"
#include "util/text_file.hpp"

namespace rarl::cli {
namespace {

namespace fs = std::filesystem;

std::string duration(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}h{:02}m", s / 3600, s / 60 % 60) : fmt::format("{}m{:02}s", s / 60, s % 60);
}

struct Train {
  TaskOptions task;
  std::string config_file, mode = "single", out, resume, generate, init;
  std::vector<std::string> products;
  std::optional<uint64_t> seed;
  int nproc = 0;

  bool across_products() const { return !products.empty() || !generate.empty(); }

  // --task repeated, or a folder: the first task file (in name order) is the run's task, the
  // others are products to train across, before those of --products.
  void resolve_tasks() {
    std::vector<std::string> others = task.more;
    if (!task.file.empty() && fs::is_directory(task.file)) {
      const std::vector<std::string> files = yaml_files_in(task.file);
      others.insert(others.begin(), files.begin() + 1, files.end());
      task.file = files.front();
    }
    products.insert(products.begin(), others.begin(), others.end());
  }

  std::vector<Override> train_overrides() const {
    // Across products the network is the graph one (the only one that reads any size), unless --set says otherwise.
    std::vector<Override> train;
    if (across_products()) train.push_back({"train.network", "graph"});
    const std::vector<Override> given = task.train_overrides();
    train.insert(train.end(), given.begin(), given.end());
    if (!products.empty()) {
      std::string list;
      for (const auto& p : products) list += (list.empty() ? "" : ",") + p;
      train.push_back({"train.products", list});
    }
    if (!generate.empty()) train.push_back({"train.generate", generate});
    if (!init.empty()) train.push_back({"train.robot_init", init});
    if (seed) train.push_back({"train.seed", std::to_string(*seed)});
    train.push_back({"train.mode", mode});
    return train;
  }

  fs::path default_out(const std::string& name, uint64_t s) const {
    const fs::path base = fs::path("runs") / fmt::format("{}-{}-seed{}", name, mode, s);
    fs::path p = base;
    for (int i = 2; fs::exists(p); ++i) p = base.string() + "-" + std::to_string(i);
    return p;
  }

  // --nproc N: this command again as N ranks, each without --nproc and all with one --out.
  int launch() const {
    std::vector<std::string> args = command_line_of_a_rank();
    if (resume.empty()) {
      // Bad settings said once, here, rather than by every rank.
      const TrainConfig config = load_train_config(config_file, train_overrides());
      const TaskFile t = task.load();
      if (out.empty()) {  // every rank must name the same folder
        args.push_back("--out");
        args.push_back(default_out(t.name(), config.seed).string());
      }
    }
    return launch_ranks(nproc, args);
  }

  int run() const {
    if (nproc > 0) return launch();
    return run_as_a_rank([this](Collective* ranks) { return train(ranks); },
                         "The run's last checkpoint stays: continue it with `rarl train --resume RUN` and the same world size.");
  }

  int train(Collective* ranks) const {
    // The other ranks keep quiet: rank 0 speaks for the run.
    const bool speaks = !ranks || ranks->rank() == 0;
    std::unique_ptr<Trainer> trainer;
    fs::path dir;
    if (!resume.empty()) {
      if (!task.file.empty() || !config_file.empty() || !task.sets.empty() || seed || !out.empty() || across_products() ||
          !init.empty())
        throw InputError({"train", 0, 0}, "--resume continues a run with its own config and task",
                         "expected only --resume RUN");
      dir = resume;
      trainer = Trainer::resume(dir, ranks);
      if (speaks) std::cerr << "resuming " << dir.string() << "\n";
    } else {
      const TrainConfig config = load_train_config(config_file, train_overrides());
      const TaskFile t = task.load();
      dir = out.empty() ? default_out(t.name(), config.seed) : fs::path(out);
      trainer = std::make_unique<Trainer>(config, t, dir, ranks);
      const std::string who = config.mode == "adversarial" ? "the robot against a learning human (" + config.schedule + ")"
                                                           : "the robot " + t.kind().partner(config);
      const std::string more = across_products() ? " and the products of --task/--products/--generate" : "";
      const std::string split = ranks ? fmt::format(" over {} ranks", ranks->world_size()) : "";
      if (speaks)
        std::cerr << fmt::format("training {} on '{}'{} for {} steps ({} games x {} steps per iteration{}) -> {}\n", who,
                                 t.name(), more, config.total_steps, config.num_games, config.rollout_steps, split, dir.string());
    }
    const bool tty = speaks && isatty(STDERR_FILENO);
    const bool adversarial = trainer->config().mode == "adversarial";
    int64_t last_printed = -1;
    const TrainOutcome outcome = trainer->run([&](const TrainProgress& p) {
      // On a terminal one line that updates in place; in a log, about twenty lines in all.
      if (!speaks) return true;
      const int64_t tenth = p.iteration * 20 / std::max<int64_t>(1, p.iterations);
      if (!tty && tenth == last_printed && p.iteration != p.iterations) return true;
      last_printed = tenth;
      const std::string human = adversarial ? fmt::format(" human {:>7.2f}", p.mean_return[1]) : "";
      std::cerr << fmt::format("{}step {:>9}/{}  {:>7.0f} steps/s  episodes {:>6}  mean return (last 50) robot {:>7.2f}{}  left {}{}",
                               tty ? "\r" : "", p.step, p.total_steps, p.steps_per_second, p.episodes, p.mean_return[0],
                               human, duration(p.seconds_left), tty ? "   " : "\n");
      return true;
    });
    if (tty) std::cerr << "\n";
    if (outcome.diverged) {
      std::cerr << "error: " << outcome.message << "\n";
      return 3;
    }
    if (!speaks) return 0;
    std::cout << dir.string() << "\n";
    std::cerr << "done: run folder " << dir.string() << "; evaluate with: rarl eval " << dir.string() << " --greedy\n";
    return 0;
  }
};

}  // namespace

void add_train_command(CLI::App& app, std::vector<Command>& commands) {
  auto t = std::make_shared<Train>();
  t->task.takes_train_settings = true;
  CLI::App* cmd = app.add_subcommand("train", "train the robot with PPO; writes a run folder");
  t->task.add_to(*cmd, false, true);
  cmd->add_option("--config", t->config_file, "training config (YAML with a train: mapping); default: built-in")
      ->type_name("FILE");
  cmd->add_option("--mode", t->mode,
                  "single: the robot alone on the grid, or with a scripted human (train.human) on an assembly; "
                  "adversarial: the robot against a learning human")
      ->check(CLI::IsMember({"single", "adversarial"}));
  cmd->add_option("--seed", t->seed, "random seed (train.seed)");
  cmd->add_option("--out", t->out, "run folder; default runs/TASK-MODE-seedN")->type_name("DIR");
  cmd->add_option("--resume", t->resume, "continue the run in RUN from its last checkpoint")->type_name("RUN");
  cmd->add_option("--products", t->products,
                  "assembly: train across these products too (task files, or folders of them), in one batch, each "
                  "episode on one drawn at random; sets train.network=graph (train.products)")
      ->type_name("FILE|DIR");
  cmd->add_option("--generate", t->generate,
                  "assembly: train across generated products too, drawn once from the seed with the task's budget and "
                  "rules: ops=A..B,order-strength=X..Y[,count=N][,min-time=T][,max-time=T] (default count 32; "
                  "train.generate); sets train.network=graph")
      ->type_name("SPEC");
  cmd->add_option("--init", t->init,
                  "start the robot from RUN's final policy (train.robot_init): fine-tune a graph policy on this task")
      ->type_name("RUN");
  cmd->add_option("--nproc", t->nproc,
                  "data-parallel training (DD-PPO): start N ranks of this command on this machine, each playing "
                  "train.num_games games of its own, gradients averaged with PyTorch's c10d over Gloo, so that an "
                  "iteration is N times the steps; on several machines set MASTER_ADDR, MASTER_PORT, WORLD_SIZE and RANK "
                  "instead, as torchrun does")
      ->type_name("N")
      ->check(CLI::Range(1, 256));
  cmd->footer(
      "--set train.KEY=VALUE sets a hyperparameter (see the README for the list); other --set keys change the task.\n"
      "Exit code 0 when done, 2 on bad input, 3 when a NaN or infinite loss stopped training, 4 when another rank\n"
      "of a distributed run died or stopped answering within RARL_DIST_TIMEOUT seconds (default 30).\n\n"
      "Examples:\n"
      "  rarl train                                 the robot alone on the built-in case study\n"
      "  rarl train --mode adversarial --set train.schedule=alternating\n"
      "  rarl train --seed 3 --set train.total_steps=500000 --out runs/long\n"
      "  rarl train --task tasks/gearbox_assembly.yaml --mode adversarial --out runs/gearbox\n"
      "  rarl train --task tasks/gearbox_assembly.yaml --generate ops=6..30,order-strength=0.2..0.6 --out runs/generalist\n"
      "  rarl train --task tasks/pump.yaml --task tasks/drive_unit.yaml    one graph policy for both (or --task FOLDER)\n"
      "  rarl train --task tasks/pump.yaml --init runs/generalist --set train.total_steps=50000\n"
      "  rarl train --nproc 2 --out runs/two-ranks    two ranks on this machine\n"
      "  MASTER_ADDR=host0 MASTER_PORT=29500 WORLD_SIZE=2 RANK=0 rarl train --out runs/big   (RANK=1 on host1)\n"
      "  rarl train --resume runs/long");
  commands.push_back({cmd, [t] {
    t->resolve_tasks();
    return t->run();
  }});
}

}  // namespace rarl::cli
