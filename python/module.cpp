// rarl._core: the games, tasks and trained policies of rarl for Python.
#include "bindings.hpp"

#include "util/input_error.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "rarl's C++ games, tasks and trained policies (use the rarl package, not this module)";
  // Bad input is a ValueError carrying the same located message as the command line.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const rarl::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  rarl::python::bind_task(m);
  rarl::python::bind_envs(m);
  rarl::python::bind_vec_game(m);
  rarl::python::bind_policy(m);
}
