// rarl._core.PolicyCore: the trained robot (and, for adversarial runs, human) of a run folder,
// deciding for a batch of observations in one forward pass, as `rarl eval` and `rarl serve`
// decide (Policy::act; greedy: the most probable legal action).
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "core/kind.hpp"
#include "rl/trained_run.hpp"

namespace rarl::python {
namespace {

class PolicyCore {
 public:
  explicit PolicyCore(const std::string& dir) : run_(load_trained_run(dir)), task_{run_.task()} {}

  const TaskHandle& task() const { return task_; }
  bool has_human() const { return run_.human != nullptr; }
  std::vector<int> observation_shape() const { return run_.kind().observation_spec(run_.task()).shape; }

  // observations: [n][observation...] float32; masks: [n][num_actions], nonzero = legal.
  py::array_t<int32_t> act(const std::string& agent,
                           const py::array_t<float, py::array::c_style | py::array::forcecast>& observations,
                           const std::optional<py::array_t<uint8_t, py::array::c_style | py::array::forcecast>>& masks,
                           bool greedy) {
    Policy& learner = learner_of(agent);
    const py::ssize_t obs_size = learner.observation_size(), num_actions = learner.num_actions();
    if (observations.ndim() < 1 || observations.shape(0) * obs_size != observations.size())
      throw py::value_error(fmt::format("observations: expected [n][{} values] (one observation per row)", obs_size));
    const auto n = static_cast<int>(observations.shape(0));
    if (masks && masks->size() != n * num_actions) throw py::value_error(fmt::format("masks: expected [{}][{}]", n, num_actions));
    py::array_t<int32_t> actions(n);
    if (n == 0) return actions;
    learner.act({observations.data(), static_cast<size_t>(observations.size())},
                masks ? std::span<const uint8_t>(masks->data(), static_cast<size_t>(masks->size())) : std::span<const uint8_t>{},
                n, greedy, {actions.mutable_data(), static_cast<size_t>(n)}, {}, {});
    return actions;
  }

 private:
  Policy& learner_of(const std::string& name) {
    const std::optional<Agent> agent = agent_named(name);
    if (agent == Agent::robot) return *run_.robot;
    if (agent == Agent::human && run_.human) return *run_.human;
    throw py::value_error(agent == Agent::human ? "this run has no trained human (only adversarial runs do)"
                                                : "agent: expected 'robot' or 'human'");
  }

  TrainedRun run_;
  TaskHandle task_;
};

}  // namespace

void bind_policy(py::module_& m) {
  py::class_<PolicyCore>(m, "PolicyCore")
      .def(py::init<const std::string&>(), py::arg("run_dir"))
      .def_property_readonly("task", &PolicyCore::task)
      .def_property_readonly("has_human", &PolicyCore::has_human)
      .def_property_readonly("observation_shape", &PolicyCore::observation_shape)
      .def("act", &PolicyCore::act, py::arg("agent"), py::arg("observations"), py::arg("masks") = py::none(),
           py::arg("greedy") = true);
}

}  // namespace rarl::python
