#pragma once
// The C++ side of the Python module `rarl` (package rarl, extension rarl._core): a file per
// part, each adding its classes to the module. Every part works through the task's Kind, so
// the module is the same for every kind of task; the Python package (python/rarl/) builds the
// PettingZoo and Gymnasium APIs on top of these.
#include <pybind11/pybind11.h>

#include <string>

#include "core/json.hpp"
#include "core/task_file.hpp"

namespace rarl::python {

namespace py = pybind11;

// A loaded task of any kind, as Python holds it.
struct TaskHandle {
  TaskFile task;
};

// JSON values as Python's own (None, bool, int, float, str, list, dict).
py::object to_python(const Json& j);

void bind_task(py::module_& m);
void bind_envs(py::module_& m);
void bind_vec_game(py::module_& m);
void bind_policy(py::module_& m);

}  // namespace rarl::python
