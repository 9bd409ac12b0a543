#include "util/shared_library.hpp"

#include <dlfcn.h>

namespace rarl {

void* SharedLibrary::symbol(const char* name) {
  std::call_once(loaded_, [this] {
    handle_ = dlopen(file_.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_) error_ = dlerror();
  });
  if (!handle_) throw std::runtime_error("cannot load " + file_ + ": " + error_);
  void* s = dlsym(handle_, name);
  if (!s) throw std::runtime_error(file_ + " has no " + name + ": a library of another version");
  return s;
}

}  // namespace rarl
