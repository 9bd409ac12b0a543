// rarl._core.Task and load_task: a task file of either kind, with --set style overrides.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "task/assembly_loader.hpp"
#include "task/task_loader.hpp"

namespace rarl::python {

void bind_task(py::module_& m) {
  py::class_<TaskHandle>(m, "Task", "A loaded task: the grid world or a shared-state assembly")
      .def_property_readonly("kind", [](const TaskHandle& t) { return std::string(name_of(kind_of(t.task))); })
      .def_property_readonly("name", [](const TaskHandle& t) { return name_of(t.task); })
      .def_property_readonly("rows", [](const TaskHandle& t) -> std::optional<int> {
        if (const auto* g = std::get_if<Task>(&t.task)) return g->rows;
        return std::nullopt;
      })
      .def_property_readonly("cols", [](const TaskHandle& t) -> std::optional<int> {
        if (const auto* g = std::get_if<Task>(&t.task)) return g->cols;
        return std::nullopt;
      })
      .def_property_readonly("operations", [](const TaskHandle& t) {
        std::vector<std::string> ids;
        if (const auto* a = std::get_if<AssemblyTask>(&t.task))
          for (const Operation& op : a->operations) ids.push_back(op.id);
        return ids;
      })
      .def("to_yaml", [](const TaskHandle& t) { return to_yaml(t.task); }, "The task as a complete task file")
      .def("__repr__", [](const TaskHandle& t) {
        return "<rarl.Task " + std::string(name_of(kind_of(t.task))) + " '" + name_of(t.task) + "'>";
      });

  m.def(
      "load_task",
      [](const std::optional<std::string>& path, const std::vector<std::pair<std::string, std::string>>& sets) {
        std::vector<Override> overrides;
        for (const auto& [key, value] : sets) overrides.push_back({key, value});
        if (!path) return TaskHandle{builtin_task(overrides)};
        return TaskHandle{load_any_task_file(*path, overrides)};
      },
      py::arg("path"), py::arg("overrides"));
}

}  // namespace rarl::python
