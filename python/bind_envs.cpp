// The one-game cores of rarl.parallel_env and rarl.env: reset and step written here, in C++,
// dictionaries included, so that a Python step costs one call. Observations are copies (a
// learner may keep them); the rules are the game's own (Game, AssemblyGame).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "game/assembly/assembly_game.hpp"
#include "game/assembly/assembly_humans.hpp"
#include "game/game.hpp"
#include "report/pictures.hpp"
#include "util/random.hpp"

namespace rarl::python {
namespace {

py::array_t<float> copy_of(std::span<const float> values, std::vector<py::ssize_t> shape) {
  py::array_t<float> a(shape);
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::array_t<int8_t> mask_of(std::span<const uint8_t> mask) {
  py::array_t<int8_t> a(static_cast<py::ssize_t>(mask.size()));
  std::copy(mask.begin(), mask.end(), a.mutable_data());
  return a;
}

py::str agent_key(Agent a) { return a == Agent::robot ? py::str("robot") : py::str("human"); }

Agent agent_named(const py::handle& key) {
  const std::string s = py::cast<std::string>(py::str(key));
  if (s == "robot") return Agent::robot;
  if (s == "human") return Agent::human;
  throw py::value_error(fmt::format("actions: unknown agent '{}' (expected 'robot' or 'human')", s));
}

int32_t action_index(const py::handle& v, int num_actions, Agent a) {
  long long x = 0;
  try {
    x = py::cast<long long>(v);
  } catch (const py::cast_error&) {
    throw py::value_error(fmt::format("actions['{}']: expected an action index, not {}", name_of(a),
                                      py::cast<std::string>(py::repr(v))));
  }
  if (x < 0 || x >= num_actions)
    throw py::value_error(fmt::format("actions['{}']: {} is not an action (expected 0 to {})", name_of(a), x, num_actions - 1));
  return static_cast<int32_t>(x);
}

// The actions of the live agents: every live agent must have one; no other agent may.
std::vector<std::optional<int32_t>> read_actions(const py::dict& actions, const std::vector<Agent>& live, int num_actions) {
  std::vector<std::optional<int32_t>> out(kNumAgents);
  for (const auto& [key, value] : actions) {
    const Agent a = agent_named(key);
    if (std::find(live.begin(), live.end(), a) == live.end())
      throw py::value_error(fmt::format("actions: the {} is not a live agent (env.agents)", name_of(a)));
    out[index_of(a)] = action_index(value, num_actions, a);
  }
  for (Agent a : live)
    if (!out[index_of(a)]) throw py::value_error(fmt::format("actions: no action for the {}", name_of(a)));
  return out;
}

// ---- the grid -------------------------------------------------------------------------------

class GridCore {
 public:
  GridCore(const TaskHandle& t, const std::string& mode) : game_(std::get<Task>(t.task), grid_mode(mode)) {
    for (Agent a : game_.layout().agents()) possible_.push_back(a);
    restart();
  }

  py::list possible_agents() const { return names(possible_); }
  py::list agents() const { return names(live()); }
  std::vector<py::ssize_t> observation_shape() const { return {kNumChannels, game_.layout().rows, game_.layout().cols}; }

  py::tuple reset() {
    restart();
    py::dict obs, infos;
    for (Agent a : live()) {
      obs[agent_key(a)] = observation(a);
      infos[agent_key(a)] = py::dict();
    }
    return py::make_tuple(obs, infos);
  }

  py::tuple step(const py::dict& actions) {
    const std::vector<Agent> acting = live();
    if (acting.empty()) throw py::value_error("step() after the episode ended: call reset()");
    const auto chosen = read_actions(actions, acting, kNumActions);
    const auto action = [&](Agent a) {
      return static_cast<Action>(chosen[index_of(a)].value_or(static_cast<int32_t>(Action::wait)));
    };
    const StepOutcome& o = game_.step(action(Agent::robot), action(Agent::human));
    py::dict obs, rewards, terms, truncs, infos;
    frame_.step = game_.state().time_step;
    for (Agent a : acting) {
      const AgentRecord& r = o.agent[index_of(a)];
      if (r.to >= 0 && r.to != path_of(a).back()) path_of(a).push_back(r.to);
      if (game_.state().agent[index_of(a)].done) (a == Agent::robot ? frame_.robot_on_grid : frame_.human_on_grid) = false;
      const py::str k = agent_key(a);
      obs[k] = observation(a);
      rewards[k] = r.reward;
      terms[k] = o.terminated || game_.state().agent[index_of(a)].done;
      truncs[k] = o.truncated;
      py::list events;
      for (const std::string& e : event_names(r)) events.append(e);
      py::dict info;
      info["events"] = events;
      info["shaped_reward"] = r.shaped_reward;
      infos[k] = info;
    }
    return py::make_tuple(obs, rewards, terms, truncs, infos);
  }

  // The global state: the robot's image, which shows both agents' paths (or the one agent's).
  py::array_t<float> state() const { return observation(possible_.front()); }

  // The picture `rarl render` draws: [rows * 40][cols * 40][3] uint8.
  py::array_t<uint8_t> render_rgb() const {
    const Layout& L = game_.layout();
    const std::vector<uint8_t> rgb = frame_rgb(L.task, frame_);
    py::array_t<uint8_t> a({L.rows * kCellPixels, L.cols * kCellPixels, 3});
    std::copy(rgb.begin(), rgb.end(), a.mutable_data());
    return a;
  }

  std::string render() const {
    const Layout& L = game_.layout();
    std::string out;
    for (int r = 0; r < L.rows; ++r) {
      for (int c = 0; c < L.cols; ++c) {
        const int cell = r * L.cols + c;
        if (game_.cell(Agent::robot) == cell) out += "   R";
        else if (game_.cell(Agent::human) == cell) out += "   H";
        else if (L.task.state_at(cell) == 0) out += "   #";
        else out += fmt::format("{:>4}", L.task.state_at(cell));
      }
      out += "\n";
    }
    return out + fmt::format("step {}{}\n", game_.state().time_step, game_.over() ? " (over)" : "");
  }

 private:
  std::vector<Agent> live() const {
    std::vector<Agent> out;
    for (Agent a : possible_)
      if (game_.acts(a)) out.push_back(a);
    return out;
  }
  static py::list names(const std::vector<Agent>& agents) {
    py::list l;
    for (Agent a : agents) l.append(agent_key(a));
    return l;
  }
  py::array_t<float> observation(Agent a) const { return copy_of(game_.observation(a), observation_shape()); }
  std::vector<int>& path_of(Agent a) { return a == Agent::robot ? frame_.robot_path : frame_.human_path; }
  void restart() {
    game_.reset();
    frame_ = Frame{};
    for (Agent a : possible_) path_of(a).push_back(game_.cell(a));
    frame_.robot_on_grid = game_.layout().is_present(Agent::robot);
    frame_.human_on_grid = game_.layout().is_present(Agent::human);
  }

  Game game_;
  std::vector<Agent> possible_;
  Frame frame_;  // each agent's path so far, for render_rgb
};

// ---- assemblies -----------------------------------------------------------------------------

// The operations, their statuses and who works on what, as text.
std::string assembly_text(const AssemblyGame& game) {
  const AssemblyEpisode& ep = game.state();
  const AssemblyTask& t = game.task();
  std::string out = fmt::format("t = {}{}; mistakes left {}, delay left {}\n", ep.t, game.over() ? " (over)" : "",
                                ep.mistakes_left, ep.delay_left);
  for (OpIndex x = 0; x < t.size(); ++x) {
    std::string who;
    for (Agent a : kAgents)
      if (ep.agent[index_of(a)].op == x) who = fmt::format("  <- {} ({})", name_of(a), name_of(ep.agent[index_of(a)].work));
    out += fmt::format("  {:<16} {}{}\n", t.op(x).id, name_of(game.status(x)), who);
  }
  return out;
}

// What an agent of an assembly observes, as the environments give it: {"observation", "action_mask"}.
py::dict observation_dict(const AssemblyGame& game, Agent a) {
  py::dict d;
  d["observation"] = copy_of(game.observation(a), {game.layout().obs_size});
  d["action_mask"] = mask_of(game.mask(a));
  return d;
}

// Both agents, in the PettingZoo parallel API: every live agent gives an action each step; an
// agent that does not decide has only `wait` in its mask, and its action is ignored.
class AssemblyCore {
 public:
  explicit AssemblyCore(const TaskHandle& t) : game_(std::get<AssemblyTask>(t.task)) {}

  int observation_size() const { return game_.layout().obs_size; }
  int num_actions() const { return game_.layout().num_actions; }
  py::list agents() const {
    py::list l;
    if (!game_.over()) l.append("robot"), l.append("human");
    return l;
  }

  py::tuple reset() {
    game_.reset();
    py::dict obs, infos;
    for (Agent a : kAgents) {
      obs[agent_key(a)] = observation(a);
      infos[agent_key(a)] = info(a);
    }
    return py::make_tuple(obs, infos);
  }

  py::tuple step(const py::dict& actions) {
    if (game_.over()) throw py::value_error("step() after the episode ended: call reset()");
    const auto chosen = read_actions(actions, {Agent::robot, Agent::human}, num_actions());
    AssemblyAction act[kNumAgents];
    for (Agent a : kAgents) {
      if (!game_.decides(a)) continue;  // its action is ignored, as its mask says
      act[index_of(a)] = action_at(*chosen[index_of(a)], game_.layout().n);
      if (const std::string why = game_.explain(a, act[index_of(a)]); !why.empty())
        throw py::value_error(fmt::format("actions['{}']: {} is masked out: {}", name_of(a), *chosen[index_of(a)], why));
    }
    const AssemblyStepOutcome& o = game_.step(act[0], act[1]);
    py::dict obs, rewards, terms, truncs, infos;
    for (Agent a : kAgents) {
      const py::str k = agent_key(a);
      obs[k] = observation(a);
      rewards[k] = o.reward[index_of(a)];
      terms[k] = o.terminated;
      truncs[k] = o.truncated;
      infos[k] = info(a);
    }
    return py::make_tuple(obs, rewards, terms, truncs, infos);
  }

  py::array_t<float> state() const { return copy_of(game_.observation(Agent::robot), {observation_size()}); }

  std::string render() const { return assembly_text(game_); }

  py::dict observation(Agent a) const { return observation_dict(game_, a); }

 private:
  py::dict info(Agent a) const {
    py::dict d;
    d["deciding"] = game_.decides(a);
    d["t"] = game_.state().t;
    return d;
  }

  AssemblyGame game_;
};

// The robot alone against a scripted human (assembly_humans.hpp), in the Gymnasium API: between
// two robot decisions the human plays by itself; the robot's reward sums over them.
class AssemblyWithHuman {
 public:
  AssemblyWithHuman(const TaskHandle& t, const std::string& human)
      : game_(std::get<AssemblyTask>(t.task)), human_(make_scripted_human(human, game_.task())) {}

  int observation_size() const { return game_.layout().obs_size; }
  int num_actions() const { return game_.layout().num_actions; }

  py::tuple reset(uint64_t seed) {
    rng_ = SplitMix64(seed);
    game_.reset();
    const double r = advance();
    (void)r;
    return py::make_tuple(observation(), info());
  }

  py::tuple step(int64_t action) {
    if (game_.over()) throw py::value_error("step() after the episode ended: call reset()");
    const int32_t i = action_index(py::int_(action), num_actions(), Agent::robot);
    const AssemblyAction robot = action_at(i, game_.layout().n);
    if (const std::string why = game_.explain(Agent::robot, robot); !why.empty())
      throw py::value_error(fmt::format("action {} is masked out: {}", i, why));
    double reward = play(robot);
    reward += advance();
    const AssemblyEpisode& ep = game_.state();
    return py::make_tuple(observation(), reward, ep.terminated, ep.truncated, info());
  }

  std::string render() const { return assembly_text(game_); }

  py::dict observation() const { return observation_dict(game_, Agent::robot); }

 private:
  py::dict info() const {
    py::dict d;
    d["t"] = game_.state().t;
    return d;
  }
  // One step with the robot's action; the human's choice when it decides too.
  double play(AssemblyAction robot) {
    AssemblyAction h;
    if (game_.decides(Agent::human))
      h = human_->act({game_.layout(), game_.state(), game_.view(), game_.mask(Agent::human), robot}, rng_);
    return game_.step(robot, h).reward[index_of(Agent::robot)];
  }
  // The human's steps until the robot decides or the episode ends.
  double advance() {
    double reward = 0;
    while (!game_.over() && !game_.decides(Agent::robot)) reward += play({});
    return reward;
  }

  AssemblyGame game_;
  std::unique_ptr<ScriptedHuman> human_;
  SplitMix64 rng_{1};
};

}  // namespace

Mode grid_mode(const std::string& m) {
  if (m == "multi") return Mode::multi;
  if (m == "single") return Mode::single;
  if (m == "single-human") return Mode::single_human;
  throw py::value_error(fmt::format("mode: expected 'multi', 'single' (the robot alone) or 'single-human', not '{}'", m));
}

void bind_envs(py::module_& m) {
  py::class_<GridCore>(m, "GridCore")
      .def(py::init<const TaskHandle&, const std::string&>(), py::arg("task"), py::arg("mode") = "multi")
      .def_property_readonly("possible_agents", &GridCore::possible_agents)
      .def_property_readonly("agents", &GridCore::agents)
      .def_property_readonly("observation_shape", &GridCore::observation_shape)
      .def("reset", &GridCore::reset)
      .def("step", &GridCore::step)
      .def("state", &GridCore::state)
      .def("render", &GridCore::render)
      .def("render_rgb", &GridCore::render_rgb);
  py::class_<AssemblyCore>(m, "AssemblyCore")
      .def(py::init<const TaskHandle&>(), py::arg("task"))
      .def_property_readonly("agents", &AssemblyCore::agents)
      .def_property_readonly("observation_size", &AssemblyCore::observation_size)
      .def_property_readonly("num_actions", &AssemblyCore::num_actions)
      .def("reset", &AssemblyCore::reset)
      .def("step", &AssemblyCore::step)
      .def("state", &AssemblyCore::state)
      .def("render", &AssemblyCore::render);
  py::class_<AssemblyWithHuman>(m, "AssemblyWithHuman")
      .def(py::init<const TaskHandle&, const std::string&>(), py::arg("task"), py::arg("human") = "cooperative")
      .def_property_readonly("observation_size", &AssemblyWithHuman::observation_size)
      .def_property_readonly("num_actions", &AssemblyWithHuman::num_actions)
      .def("reset", &AssemblyWithHuman::reset, py::arg("seed") = 1)
      .def("step", &AssemblyWithHuman::step)
      .def("render", &AssemblyWithHuman::render)
      .def("observation", &AssemblyWithHuman::observation);
}

}  // namespace rarl::python
