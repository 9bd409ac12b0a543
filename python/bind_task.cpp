// rarl._core.Task and load_task: a task file of any kind, with --set style overrides.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "core/kind.hpp"

namespace rarl::python {

py::object to_python(const Json& j) {
  if (j.is_null()) return py::none();
  if (j.is_boolean()) return py::bool_(j.get<bool>());
  if (j.is_number_integer()) return py::int_(j.get<int64_t>());
  if (j.is_number()) return py::float_(j.get<double>());
  if (j.is_string()) return py::str(j.get_ref<const std::string&>());
  if (j.is_array()) {
    py::list l;
    for (const Json& v : j) l.append(to_python(v));
    return l;
  }
  py::dict d;
  for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
  return d;
}

// A fact of the task (Kind::facts), None where its kind gives none.
static py::object fact(const TaskHandle& t, const char* key) {
  const Json facts = t.task.kind().facts(t.task);
  const auto it = facts.find(key);
  return it == facts.end() ? py::none() : to_python(*it);
}

void bind_task(py::module_& m) {
  py::class_<TaskHandle>(m, "Task", "A loaded task: the grid world or a shared-state assembly")
      .def_property_readonly("kind", [](const TaskHandle& t) { return std::string(t.task.kind().name()); })
      .def_property_readonly("name", [](const TaskHandle& t) { return t.task.name(); })
      .def_property_readonly("rows", [](const TaskHandle& t) { return fact(t, "rows"); }, "a grid's rows (None otherwise)")
      .def_property_readonly("cols", [](const TaskHandle& t) { return fact(t, "cols"); }, "a grid's columns (None otherwise)")
      .def_property_readonly("operations", [](const TaskHandle& t) { return fact(t, "operations"); },
                             "an assembly's operation ids (None otherwise)")
      .def("to_yaml", [](const TaskHandle& t) { return to_yaml(t.task); }, "The task as a complete task file")
      // Pickled as its task file, so that environments holding it can be pickled and copied.
      .def(py::pickle([](const TaskHandle& t) { return to_yaml(t.task); },
                      [](const std::string& text) { return TaskHandle{load_task_text(text, "<pickled task>")}; }))
      .def("__repr__", [](const TaskHandle& t) {
        return "<rarl.Task " + std::string(t.task.kind().name()) + " '" + t.task.name() + "'>";
      });

  m.def(
      "load_task",
      [](const std::optional<std::string>& path, const std::vector<std::pair<std::string, std::string>>& sets) {
        std::vector<Override> overrides;
        for (const auto& [key, value] : sets) overrides.push_back({key, value});
        if (!path) return TaskHandle{builtin_task(overrides)};
        return TaskHandle{load_task_file(*path, overrides)};
      },
      py::arg("path"), py::arg("overrides"));
}

}  // namespace rarl::python
