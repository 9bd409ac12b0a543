#pragma once
// A shared library loaded the first time something in it is needed, so that a program starts
// without it: libtorch (behind the learner plugin) and CBC take most of a program's start-up
// otherwise, and most commands use neither.
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace rarl {

class SharedLibrary {
 public:
  // The places to load it from, tried in order: paths, or file names for the system's library
  // search.
  explicit SharedLibrary(std::vector<std::string> candidates) : candidates_(std::move(candidates)) {}
  explicit SharedLibrary(std::string file) : SharedLibrary(std::vector<std::string>{std::move(file)}) {}

  // The function `name` of the library, loading it first. Throws std::runtime_error saying what
  // could not be loaded (and where it was looked for) or found.
  template <class Function>
  Function* function(const char* name) {
    return reinterpret_cast<Function*>(symbol(name));
  }

 private:
  void* symbol(const char* name);

  std::vector<std::string> candidates_;
  std::once_flag loaded_;
  void* handle_ = nullptr;
  std::string loaded_from_, error_;
};

// The folder of the program or shared object that holds `address` (the code asking), for
// libraries that are kept beside it.
std::string folder_of(const void* address);

}  // namespace rarl
