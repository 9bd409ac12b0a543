#pragma once
// A shared library loaded the first time something in it is needed, so that a program starts
// without it: libtorch (behind the learner plugin) and CBC take most of a program's start-up
// otherwise, and most commands use neither.
#include <mutex>
#include <stdexcept>
#include <string>

namespace rarl {

class SharedLibrary {
 public:
  // `file`: a path, or a file name found by the library search of the program that asks (its
  // run path, LD_LIBRARY_PATH, the system's folders).
  explicit SharedLibrary(std::string file) : file_(std::move(file)) {}

  // The function `name` of the library, loading it first. Throws std::runtime_error saying what
  // could not be loaded or found.
  template <class Function>
  Function* function(const char* name) {
    return reinterpret_cast<Function*>(symbol(name));
  }

 private:
  void* symbol(const char* name);

  std::string file_;
  std::once_flag loaded_;
  void* handle_ = nullptr;
  std::string error_;
};

}  // namespace rarl
