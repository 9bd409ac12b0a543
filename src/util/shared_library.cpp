#include "util/shared_library.hpp"

#include <dlfcn.h>

#include <filesystem>

namespace rarl {

void* SharedLibrary::symbol(const char* name) {
  std::call_once(loaded_, [this] {
    for (const std::string& c : candidates_) {
      if (c.find('/') != std::string::npos && !std::filesystem::exists(c)) continue;
      handle_ = dlopen(c.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle_) {
        loaded_from_ = c;
        return;
      }
      error_ += std::string(error_.empty() ? "" : "; ") + dlerror();
    }
    if (error_.empty()) error_ = "not found";
  });
  if (!handle_) {
    std::string where;
    for (const std::string& c : candidates_) where += (where.empty() ? "" : ", ") + c;
    throw std::runtime_error("cannot load " + candidates_.back() + " (looked for " + where + "): " + error_);
  }
  void* s = dlsym(handle_, name);
  if (!s) throw std::runtime_error(loaded_from_ + " has no " + name + ": a library of another version");
  return s;
}

std::string folder_of(const void* address) {
  Dl_info info{};
  if (!dladdr(address, &info) || !info.dli_fname) return {};
  return std::filesystem::path(info.dli_fname).parent_path().string();
}

}  // namespace rarl
