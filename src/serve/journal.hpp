#pragma once
// The service's append-only record of accepted changes: one JSON object per line, written and
// flushed to the disk (fdatasync) before the service answers, so a reply means it is kept.
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/json.hpp"

namespace rarl {

class Journal {
 public:
  explicit Journal(std::filesystem::path file);  // opens it for appending (std::runtime_error)
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  void append(const Json& entry);  // std::runtime_error when the disk refuses it

 private:
  std::filesystem::path path_;
  FILE* f_ = nullptr;
};

}  // namespace rarl
