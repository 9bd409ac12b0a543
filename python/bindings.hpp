#pragma once
// The C++ side of the Python module `rarl` (package rarl, extension rarl._core): a file per
// part, each adding its classes to the module. The Python package (python/rarl/) builds the
// PettingZoo and Gymnasium APIs on top of these.
#include <pybind11/pybind11.h>

#include <string>

#include "game/layout.hpp"
#include "task/task_file.hpp"

namespace rarl::python {

namespace py = pybind11;

// A loaded task of either kind, as Python holds it.
struct TaskHandle {
  AnyTask task;
};

// "multi", "single" (the robot alone) or "single-human"; a ValueError otherwise.
Mode grid_mode(const std::string& name);

void bind_task(py::module_& m);
void bind_envs(py::module_& m);
void bind_vec_game(py::module_& m);
void bind_policy(py::module_& m);

}  // namespace rarl::python
