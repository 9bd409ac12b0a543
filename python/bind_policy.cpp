// rarl._core.PolicyCore: the trained robot (and, for adversarial runs, human) of a run folder,
// deciding for a batch of observations in one forward pass, as `rarl eval` and `rarl serve`
// decide (Learner::act; greedy: the most probable legal action).
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "eval/assembly_eval.hpp"
#include "eval/evaluate.hpp"
#include "rl/trainer.hpp"

namespace rarl::python {
namespace {

class PolicyCore {
 public:
  explicit PolicyCore(const std::string& dir) {
    if (run_files::task_kind(dir) == TaskKind::grid) {
      TrainedRun r = load_run(dir);
      robot_ = std::move(r.robot), human_ = std::move(r.human);
      task_ = TaskHandle{std::move(r.task)};
    } else {
      AssemblyRun r = load_assembly_run(dir);
      robot_ = std::move(r.robot), human_ = std::move(r.human);
      task_ = TaskHandle{std::move(r.task)};
    }
  }

  const TaskHandle& task() const { return task_; }
  bool has_human() const { return human_ != nullptr; }

  // observations: [n][observation...] float32; masks: [n][num_actions], nonzero = legal.
  py::array_t<int32_t> act(const std::string& agent,
                           const py::array_t<float, py::array::c_style | py::array::forcecast>& observations,
                           const std::optional<py::array_t<uint8_t, py::array::c_style | py::array::forcecast>>& masks,
                           bool greedy) {
    Learner& learner = learner_of(agent);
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
  Learner& learner_of(const std::string& agent) {
    if (agent == "robot") return *robot_;
    if (agent == "human" && human_) return *human_;
    throw py::value_error(agent == "human" ? "this run has no trained human (only adversarial runs do)"
                                           : "agent: expected 'robot' or 'human'");
  }

  TaskHandle task_{Task{}};
  std::unique_ptr<Learner> robot_, human_;
};

}  // namespace

void bind_policy(py::module_& m) {
  py::class_<PolicyCore>(m, "PolicyCore")
      .def(py::init<const std::string&>(), py::arg("run_dir"))
      .def_property_readonly("task", &PolicyCore::task)
      .def_property_readonly("has_human", &PolicyCore::has_human)
      .def("act", &PolicyCore::act, py::arg("agent"), py::arg("observations"), py::arg("masks") = py::none(),
           py::arg("greedy") = true);
}

}  // namespace rarl::python
