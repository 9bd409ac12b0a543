// `rarl assembly import | generate | solve | gantt | graph`: real and synthetic products as
// assembly tasks, their exact values, and pictures of their schedules and precedence graphs.
#include <chrono>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/assembly/assembly_commands.hpp"
#include "kinds/assembly/assembly_loader.hpp"
#include "kinds/assembly/assembly_values_text.hpp"
#include "kinds/assembly/product_import.hpp"
#include "kinds/assembly/solve/values.hpp"
#include "util/atomic_file.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

// Who can do what, as import and generate take it.
struct AssignmentOptions {
  double robot_factor = 1.0;
  double human_only = 0, robot_only = 0;
  uint64_t seed = 1;
  int mistakes = 1, delay = 2;
  std::string turns = "alternating";

  void add_to(CLI::App& cmd) {
    cmd.add_option("--robot-factor", robot_factor, "the robot's duration is ceil(FACTOR x task time); default 1")
        ->check(CLI::Range(0.01, 100.0));
    cmd.add_option("--human-only", human_only, "share of operations only the human can do (0..1); default 0")->check(CLI::Range(0.0, 1.0));
    cmd.add_option("--robot-only", robot_only, "share of operations only the robot can do (0..1); default 0")->check(CLI::Range(0.0, 1.0));
    cmd.add_option("--seed", seed, "which operations are human-only or robot-only (and, for generate, the graph); default 1");
    cmd.add_option("--mistakes", mistakes, "the human's mistake budget K written into the task; default 1")->check(CLI::Range(0, kMaxBudget));
    cmd.add_option("--delay", delay, "the human's delay budget D written into the task; default 2")->check(CLI::Range(0, kMaxBudget));
    cmd.add_option("--turns", turns, "alternating or simultaneous; default alternating")
        ->check(CLI::IsMember({"alternating", "simultaneous"}));
  }
  AgentAssignment assignment() const {
    if (human_only + robot_only > 1 + 1e-9)
      throw InputError({"--human-only/--robot-only", 0, 0}, fmt::format("the shares add up to {:g}", human_only + robot_only),
                       "expected shares that add up to at most 1");
    return {robot_factor, human_only, robot_only, seed, {mistakes, delay},
            turns == "simultaneous" ? Turns::simultaneous : Turns::alternating};
  }
};

// The task to stdout, or to --out (atomically) with a line saying what was written.
void write_task(const AssemblyTask& t, const std::string& out, const std::string& what) {
  if (out.empty()) {
    std::cout << to_yaml(t);
    return;
  }
  write_file_atomic(out, to_yaml(t));
  std::cerr << what << " -> " << out << "\n";
}

struct Solve {
  static constexpr double kQuietSeconds = 2;
  TaskOptions task;
  std::optional<int> mistakes, delay;
  bool json = false, plan = false, progress = false;
  int64_t max_states = 4'000'000;
  double milp_seconds = 10;

  int run() const {
    const AssemblyTask t = load_assembly(task);
    ValueOptions o;
    o.budget = {mistakes.value_or(t.human.mistakes), delay.value_or(t.human.delay)};
    o.max_states = max_states;
    o.milp_seconds = milp_seconds;
    // Progress on stderr once the command has run a while (or from the start with --progress):
    // silent where it answers at once, telling what it does where a search takes minutes.
    const auto begin = std::chrono::steady_clock::now();
    o.progress = [begin, quiet = progress ? 0.0 : kQuietSeconds](const std::string& line) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      if (seconds >= quiet) std::cerr << fmt::format("[{:6.1f} s] {}\n", seconds, line) << std::flush;
    };
    const AssemblyValues v = compute_values(t, o);
    if (json) {
      Json j = values_json(t, v);
      if (plan) {
        j["plan"] = {{"nominal", schedule_json(t, v.nominal_plan)},
                     {"robust", v.robust_line ? schedule_json(t, *v.robust_line) : Json(nullptr)}};
      }
      std::cout << j.dump(2) << "\n";
      return 0;
    }
    std::cout << values_text(t, v);
    if (plan) {
      std::cout << "\nnominal plan (start, end, agent, work, operation):\n" << schedule_text(t, v.nominal_plan);
      if (v.robust_line)
        std::cout << "\nrobust plan against its worst-case human:\n" << schedule_text(t, *v.robust_line);
    }
    return 0;
  }
};

}  // namespace

AssemblyTask load_assembly(const TaskOptions& task) {
  if (task.file.empty())
    throw InputError({"task", 0, 0}, "no task file given", "expected an assembly task file, such as tasks/gearbox_assembly.yaml");
  return expect_kind(task.load(), "assembly", task.file).as<AssemblyTask>();
}

void add_assembly_commands(CLI::App& app, std::vector<Command>& commands) {
  CLI::App* assembly = app.add_subcommand("assembly", "shared-state assembly tasks: import, generate, solve, draw");
  assembly->require_subcommand(1);
  assembly->footer(
      "These take an assembly task file (kind: assembly; see tasks/gearbox_assembly.yaml and\n"
      "docs/assembly-model.md). Run `rarl assembly COMMAND --help` for options and examples.");

  struct Import {
    std::string file, out;
    AssignmentOptions who;
  };
  auto im = std::make_shared<Import>();
  CLI::App* import = assembly->add_subcommand("import", "turn a SALBP .IN2 or SALBPGen .alb precedence graph into an assembly task");
  import->add_option("file", im->file, "the .IN2 or .alb file")->required();
  import->add_option("--out", im->out, "write the task here (default: standard output)")->type_name("FILE");
  im->who.add_to(*import);
  import->footer(
      "The human's duration is the task time, the robot's ceil(FACTOR x time); shares of the operations\n"
      "only one agent can do are drawn from --seed. Reads the published files as they are: CRLF, text\n"
      "after the end mark, arcs after the end mark (ignored), a trailing 0x1A, a missing end mark, a\n"
      "decimal comma. What was skipped is said on standard error.\n\n"
      "Examples:\n"
      "  rarl assembly import MITCHELL.IN2 --out tasks/mitchell.yaml\n"
      "  rarl assembly import instance_n=20_1.alb --robot-factor 1.5 --human-only 0.2 --robot-only 0.1 --seed 3");
  commands.push_back({import, [im] {
                        const PrecedenceGraph g = read_precedence_file(im->file);
                        for (const auto& w : g.warnings) std::cerr << "warning: " << im->file << ": " << w << "\n";
                        const AssemblyTask t = to_assembly(g, im->who.assignment());
                        std::string what = fmt::format("{}: {} operations, {} arcs, order strength {:.3f}", im->file, t.size(),
                                                       g.arcs.size(), order_strength(t));
                        if (g.order_strength) what += fmt::format(" (the file states {:g})", *g.order_strength);
                        write_task(t, im->out, what);
                        return 0;
                      }});

  struct Generate {
    GeneratorSettings settings;
    std::string out;
    AssignmentOptions who;
  };
  auto ge = std::make_shared<Generate>();
  CLI::App* generate = assembly->add_subcommand("generate", "make a synthetic assembly with a target order strength");
  generate->add_option("--ops", ge->settings.ops, "number of operations")->required()->check(CLI::Range(1, kMaxOperations));
  generate->add_option("--order-strength", ge->settings.order_strength, "share of operation pairs ordered by precedence, 0..1")
      ->required()
      ->check(CLI::Range(0.0, 1.0));
  generate->add_option("--min-time", ge->settings.min_time, "shortest task time; default 1")->check(CLI::Range(1, kMaxDuration));
  generate->add_option("--max-time", ge->settings.max_time, "longest task time; default 10")->check(CLI::Range(1, kMaxDuration));
  generate->add_option("--out", ge->out, "write the task here (default: standard output)")->type_name("FILE");
  ge->who.add_to(*generate);
  generate->footer(
      "In the spirit of SALBPGen: operations numbered in a topological order, arcs added at random\n"
      "between unordered pairs until the order strength reaches the target (the achieved value is\n"
      "reported), redundant arcs removed, task times uniform in [min-time, max-time].\n\n"
      "Example:\n  rarl assembly generate --ops 20 --order-strength 0.6 --seed 2 --out tasks/gen20.yaml");
  commands.push_back({generate, [ge] {
                        if (ge->settings.min_time > ge->settings.max_time)
                          throw InputError({"--min-time", 0, 0}, "--min-time is above --max-time", "expected min-time <= max-time");
                        GeneratorSettings s = ge->settings;
                        s.seed = ge->who.seed;
                        const PrecedenceGraph g = generate_product(s);
                        const AssemblyTask t = to_assembly(g, ge->who.assignment());
                        const std::string what = fmt::format("generated {} operations, {} arcs, order strength {:.3f} (target {:g})",
                                                             t.size(), g.arcs.size(), *g.order_strength, s.order_strength);
                        if (ge->out.empty()) std::cerr << what << "\n";
                        write_task(t, ge->out, what);
                        return 0;
                      }});

  auto so = std::make_shared<Solve>();
  CLI::App* solve = assembly->add_subcommand("solve", "exact nominal and robust makespans, and the baselines' worst cases");
  so->task.add_to(*solve, /*positional=*/true);
  solve->add_option("--mistakes", so->mistakes, "the human's mistake budget K (default: the task's)")->check(CLI::Range(0, kMaxBudget));
  solve->add_option("--delay", so->delay, "the human's delay budget D (default: the task's)")->check(CLI::Range(0, kMaxBudget));
  solve->add_flag("--json", so->json, "print JSON: nominal, robust, exact, states, seconds, baselines, bounds");
  solve->add_flag("--plan", so->plan, "also print the plans: the nominal one, and the robust robot against its worst human");
  solve->add_flag("--progress", so->progress,
                  "print each stage and each question of a threshold search on stderr from the start (by default once the command has run 2 s)");
  solve->add_option("--max-states", so->max_states, "give up the exact programme past this many states (a million take at most 0.2-0.4 GB, more with more operations); past it, the threshold search keeps as many in its cache and meets up to 8 times as many; default 4000000")
      ->check(CLI::Range(int64_t{1}, int64_t{1'000'000'000}));
  solve->add_option("--milp-seconds", so->milp_seconds, "time limit of the MILP for T_nom past the exact programme; default 10")
      ->check(CLI::Range(0.1, 86400.0));
  solve->footer(
      "T_nom: both agents planned together, no mistakes, no delay. T_rob(K, D): the least makespan a\n"
      "robot can guarantee against every human with K mistakes and D units of delay, who also picks\n"
      "freely among correct work. Exact by dynamic programming over the game's states; past the state\n"
      "limit, bounds (critical path, load, energetic reasoning; list schedules; a MILP solved by CBC)\n"
      "said to be bounds. Baselines: critical-path list scheduling and the nominal plan replayed.\n\n"
      "Examples:\n"
      "  rarl assembly solve tasks/gearbox_assembly.yaml\n"
      "  rarl assembly solve tasks/gearbox_assembly.yaml --mistakes 2 --delay 0 --json\n"
      "  rarl assembly solve tasks/gearbox_assembly.yaml --plan");
  commands.push_back({solve, [so] { return so->run(); }});

  add_assembly_picture_commands(*assembly, commands);
}

}  // namespace rarl::cli
