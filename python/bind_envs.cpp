// rarl._core.EnvCore: one game of any kind (its Kind's Environment) for rarl.parallel_env and
// rarl.env, with reset and step written here, in C++, dictionaries included, so that a Python
// step costs one call. Observations are copies (a learner may keep them).
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "core/kind.hpp"

namespace rarl::python {
namespace {

py::str agent_key(Agent a) { return a == Agent::robot ? py::str("robot") : py::str("human"); }

Agent agent_given(const std::string& s, const char* what) {
  if (const auto a = agent_named(s)) return *a;
  throw py::value_error(fmt::format("{}: unknown agent '{}' (expected 'robot' or 'human')", what, s));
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

py::list names(std::span<const Agent> agents) {
  py::list l;
  for (Agent a : agents) l.append(agent_key(a));
  return l;
}

class EnvCore {
 public:
  EnvCore(const TaskHandle& t, const std::string& mode, const std::string& human, const std::optional<std::string>& alone) {
    PlaySettings s{mode, human, std::nullopt, 0.0};
    if (alone) s.alone = agent_given(*alone, "agent");
    env_ = t.task.kind().make_environment(t.task, s);
  }

  py::list possible_agents() const { return names(env_->possible_agents()); }
  py::list agents() const { return names(env_->agents()); }
  std::vector<int> observation_shape() const { return env_->observation_spec().shape; }
  float observation_low() const { return env_->observation_spec().low; }
  float observation_high() const { return env_->observation_spec().high; }
  bool masked() const { return env_->observation_spec().masked; }
  int num_actions() const { return env_->num_actions(); }
  bool draws_pictures() const { return env_->draws_pictures(); }

  py::tuple reset(uint64_t seed) {
    env_->reset(seed);
    py::dict obs, infos;
    for (Agent a : env_->agents()) {
      obs[agent_key(a)] = observation(a);
      infos[agent_key(a)] = info(a);
    }
    return py::make_tuple(obs, infos);
  }

  // Every live agent gives an action; no other agent may.
  py::tuple step(const py::dict& actions) {
    const std::vector<Agent> acting(env_->agents().begin(), env_->agents().end());
    if (acting.empty()) throw py::value_error("step() after the episode ended: call reset()");
    int32_t chosen[kNumAgents] = {0, 0};
    bool given[kNumAgents] = {false, false};
    for (const auto& [key, value] : actions) {
      const Agent a = agent_given(py::cast<std::string>(py::str(key)), "actions");
      if (std::find(acting.begin(), acting.end(), a) == acting.end())
        throw py::value_error(fmt::format("actions: the {} is not a live agent (env.agents)", name_of(a)));
      chosen[index_of(a)] = action_index(value, env_->num_actions(), a);
      given[index_of(a)] = true;
    }
    for (Agent a : acting)
      if (!given[index_of(a)]) throw py::value_error(fmt::format("actions: no action for the {}", name_of(a)));
    env_->step(chosen);
    py::dict obs, rewards, terms, truncs, infos;
    for (Agent a : acting) {
      const py::str k = agent_key(a);
      obs[k] = observation(a);
      rewards[k] = env_->reward(a);
      terms[k] = env_->terminated(a);
      truncs[k] = env_->truncated(a);
      infos[k] = info(a);
    }
    return py::make_tuple(obs, rewards, terms, truncs, infos);
  }

  py::array_t<float> state() const { return copy_of(env_->state()); }
  std::string render() const { return env_->text(); }

  // [height][width][3] uint8.
  py::array_t<uint8_t> render_rgb() const {
    const Picture p = env_->picture();
    py::array_t<uint8_t> a({p.height, p.width, 3});
    std::copy(p.rgb.begin(), p.rgb.end(), a.mutable_data());
    return a;
  }

 private:
  py::array_t<float> copy_of(std::span<const float> values) const {
    const auto& shape = env_->observation_spec().shape;
    py::array_t<float> a(std::vector<py::ssize_t>(shape.begin(), shape.end()));
    std::copy(values.begin(), values.end(), a.mutable_data());
    return a;
  }

  // A masked observation is {"observation", "action_mask"}.
  py::object observation(Agent a) const {
    if (!env_->observation_spec().masked) return copy_of(env_->observation(a));
    const auto mask = env_->mask(a);
    py::array_t<int8_t> m(static_cast<py::ssize_t>(mask.size()));
    std::copy(mask.begin(), mask.end(), m.mutable_data());
    py::dict d;
    d["observation"] = copy_of(env_->observation(a));
    d["action_mask"] = m;
    return d;
  }

  py::dict info(Agent a) const {
    entries_.clear();
    env_->info(a, entries_);
    py::dict d;
    for (const InfoEntry& e : entries_)
      std::visit([&](const auto& v) { d[e.key] = py::cast(v); }, e.value);
    return d;
  }

  std::unique_ptr<Environment> env_;
  mutable std::vector<InfoEntry> entries_;  // reused: info() allocates no vector per step
};

}  // namespace

void bind_envs(py::module_& m) {
  py::class_<EnvCore>(m, "EnvCore")
      .def(py::init<const TaskHandle&, const std::string&, const std::string&, const std::optional<std::string>&>(),
           py::arg("task"), py::arg("mode") = "multi", py::arg("human") = "", py::arg("alone") = py::none())
      .def_property_readonly("possible_agents", &EnvCore::possible_agents)
      .def_property_readonly("agents", &EnvCore::agents)
      .def_property_readonly("observation_shape", &EnvCore::observation_shape)
      .def_property_readonly("observation_low", &EnvCore::observation_low)
      .def_property_readonly("observation_high", &EnvCore::observation_high)
      .def_property_readonly("masked", &EnvCore::masked)
      .def_property_readonly("num_actions", &EnvCore::num_actions)
      .def_property_readonly("draws_pictures", &EnvCore::draws_pictures)
      .def("reset", &EnvCore::reset, py::arg("seed") = 1)
      .def("step", &EnvCore::step)
      .def("state", &EnvCore::state)
      .def("render", &EnvCore::render)
      .def("render_rgb", &EnvCore::render_rgb);
}

}  // namespace rarl::python
