// `rarl rollout`: plays scripted actions through the game and prints every agent action as a
// JSON line, then a summary line. The shared tool of tests, users and debugging.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/assembly_rollout.hpp"
#include "cli/commands.hpp"
#include "cli/task_options.hpp"
#include "game/action.hpp"
#include "game/game.hpp"
#include "util/input_error.hpp"

namespace rarl::cli {
namespace {

using Json = nlohmann::ordered_json;

// Rewards are sums of a few decimal task values; print them without binary noise (-0.9, not
// -0.8999999999999999).
double tidy(double v) {
  const double r = std::round(v * 1e9) / 1e9;
  return r == 0 ? 0.0 : r;
}

Json position(const Task& task, int cell) {
  const Cell c = task.cell_coords(cell);
  return Json::array({c.row + 1, c.col + 1});
}

Json record_json(const Task& task, int step, Agent agent, const AgentRecord& rec) {
  Json j;
  j["step"] = step;
  j["agent"] = name_of(agent);
  j["action"] = std::string(1, letter_of(rec.action));
  j["from"] = position(task, rec.from);
  j["to"] = position(task, rec.to);
  j["state"] = task.state_at(rec.to);
  j["events"] = event_names(rec);
  j["reward"] = tidy(rec.reward);
  j["shaped_reward"] = tidy(rec.shaped_reward);
  j["terminated"] = rec.terminated;
  j["truncated"] = rec.truncated;
  return j;
}

Mode parse_mode(const std::string& name) {
  if (name == "single") return Mode::single;
  if (name == "single-human") return Mode::single_human;
  return Mode::multi;
}

// The same records as a table for people.
constexpr const char* kTextRow = "{:>4}  {:<5}  {:<6}  {:<11} {:<26} {:>6} {:>7}{}\n";
std::string record_text(const Task& task, int step, Agent agent, const AgentRecord& rec) {
  std::string ev;
  for (const auto& e : event_names(rec)) ev += (ev.empty() ? "" : ",") + e;
  const std::string move = std::to_string(task.state_at(rec.from)) + " -> " + std::to_string(task.state_at(rec.to));
  return fmt::format(kTextRow, step, name_of(agent), std::string(1, letter_of(rec.action)),
                     move, ev, fmt::format("{:g}", tidy(rec.reward)), fmt::format("{:g}", tidy(rec.shaped_reward)),
                     rec.terminated ? "  terminated" : rec.truncated ? "  truncated" : "");
}

struct Rollout {
  TaskOptions task;
  std::string mode;
  std::string format = "jsonl";
  std::optional<std::string> robot, human;

  int run() const {
    const AnyTask any = task.load_any();
    if (const AssemblyTask* assembly = std::get_if<AssemblyTask>(&any)) {
      if (!mode.empty())
        throw InputError({"rollout", 0, 0}, "--mode was given for an assembly task, where both agents always work",
                         "expected no --mode");
      return assembly_rollout(*assembly, robot, human, format == "text");
    }
    const Task& t = std::get<Task>(any);
    const Mode m = mode.empty() ? (human ? Mode::multi : Mode::single) : parse_mode(mode);
    const Location usage{"rollout", 0, 0};
    if (m == Mode::single && human)
      throw InputError(usage, "--human was given with --mode single, where only the robot is on the grid",
                       "expected --mode multi, or no --human");
    if (m == Mode::single_human && robot)
      throw InputError(usage, "--robot was given with --mode single-human", "expected only --human ACTIONS");
    if (m != Mode::single_human && !robot) throw InputError(usage, "--robot ACTIONS is missing", "expected e.g. --robot DDRRDDD");
    if (m != Mode::single && !human) throw InputError(usage, "--human ACTIONS is missing", "expected e.g. --human DRRDDD");
    const std::vector<Action> robot_actions = robot ? parse_actions(*robot, "--robot") : std::vector<Action>{};
    const std::vector<Action> human_actions = human ? parse_actions(*human, "--human") : std::vector<Action>{};

    const bool text = format == "text";
    if (text) std::cout << fmt::format(kTextRow, "step", "agent", "action", "states", "events", "reward", "shaped", "");
    Game game(t, m);
    size_t next[kNumAgents] = {0, 0};
    const std::vector<Action>* script[kNumAgents] = {&robot_actions, &human_actions};
    while (!game.over()) {
      // A time step is played only when every agent that still acts has a letter left.
      bool ready = true;
      Action joint[kNumAgents] = {Action::wait, Action::wait};
      for (Agent a : kAgents) {
        if (!game.acts(a)) continue;
        const int i = index_of(a);
        if (next[i] >= script[i]->size()) ready = false;
        else joint[i] = (*script[i])[next[i]];
      }
      if (!ready) break;
      for (Agent a : kAgents)
        if (game.acts(a)) ++next[index_of(a)];
      const int step = game.state().time_step;
      const StepOutcome& out = game.step(joint[0], joint[1]);
      for (Agent a : {Agent::human, Agent::robot})
        if (out.agent[index_of(a)].acted)
          std::cout << (text ? record_text(t, step, a, out.agent[index_of(a)])
                             : record_json(t, step, a, out.agent[index_of(a)]).dump() + "\n");
    }
    const EpisodeState& s = game.state();
    Json returns = Json::object(), shaped = Json::object();
    for (Agent a : game.layout().agents()) {
      returns[std::string(name_of(a))] = tidy(s.returns[index_of(a)]);
      shaped[std::string(name_of(a))] = tidy(s.shaped_returns[index_of(a)]);
    }
    if (text) {
      std::string r, sh;
      for (Agent a : game.layout().agents()) {
        r += fmt::format(" {} {:g}", name_of(a), tidy(s.returns[index_of(a)]));
        sh += fmt::format(" {} {:g}", name_of(a), tidy(s.shaped_returns[index_of(a)]));
      }
      std::cout << fmt::format("episode: {} steps, {}; returns{}; shaped returns{}\n", s.time_step,
                               s.terminated ? "terminated" : s.truncated ? "truncated" : "not finished (script ended)", r, sh);
      return 0;
    }
    Json summary;
    summary["summary"] = true;
    summary["steps"] = s.time_step;
    summary["terminated"] = s.terminated;
    summary["truncated"] = s.truncated;
    summary["returns"] = returns;
    summary["shaped_returns"] = shaped;
    std::cout << summary.dump() << std::endl;
    return 0;
  }
};

}  // namespace

void add_rollout_command(CLI::App& app, std::vector<Command>& commands) {
  auto r = std::make_shared<Rollout>();
  CLI::App* cmd = app.add_subcommand("rollout", "play scripted actions and print each agent action as JSON Lines (grid or assembly)");
  r->task.add_to(*cmd);
  cmd->add_option("--mode", r->mode,
                  "single (robot alone), single-human (human alone) or multi (both); "
                  "default: multi when --human is given, else single")
      ->check(CLI::IsMember({"single", "single-human", "multi"}));
  cmd->add_option("--robot", r->robot,
                  "the robot's actions: on a grid, letters U D L R W (spaces and commas ignored); on an assembly, "
                  "tokens start:ID, rework:ID, hold:ID, wait separated by commas")
      ->type_name("ACTIONS");
  cmd->add_option("--human", r->human, "the human's actions, as for --robot")->type_name("ACTIONS");
  cmd->add_option("--format", r->format, "jsonl (one JSON object per line, the default) or text (a table)")
      ->check(CLI::IsMember({"jsonl", "text"}));
  cmd->footer(
      "Each line: step, agent, action, from and to ([row, col], 1-based), state, events, reward,\n"
      "shaped_reward, terminated, truncated; the last line is the summary. Records come human first.\n"
      "The rollout stops when the episode ends or an acting agent runs out of actions.\n\n"
      "Examples:\n"
      "  rarl rollout --robot DDRRDDD                       the red path, robot alone\n"
      "  rarl rollout --mode multi --human DRRDDD --robot DDRRDDD\n"
      "  rarl rollout --human UU --robot W --set rules.turns=simultaneous\n\n"
      "On an assembly task (kind: assembly) each agent's tokens are taken in turn whenever it decides;\n"
      "each line: t, agent, action, op, event (start, mistake, finish, defective, rework, hold, wait,\n"
      "delay), mistakes_left, delay_left, reward; the summary has makespan (null unless complete),\n"
      "terminated, truncated, mistakes_used, delay_used and returns. An action the rules refuse is an\n"
      "error (exit code 2) and nothing of it is printed.\n"
      "  rarl rollout --task tasks/gearbox_assembly.yaml --human start:housing,wait --robot wait,start:shaft");
  commands.push_back({cmd, [r] { return r->run(); }});
}

}  // namespace rarl::cli
