#include "temp_folder.hpp"

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

namespace rarl::testing {
namespace {

struct Folder {
  std::filesystem::path path;
  Folder() : path(std::filesystem::path(::testing::TempDir()) / ("rarl_test_" + std::to_string(getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~Folder() {
    std::error_code ignored;  // a program still writing there must not turn the end into a crash
    std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

const std::filesystem::path& temp_root() {
  static const Folder folder;
  return folder.path;
}

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace rarl::testing
