#pragma once
// Bad input (task files, configs, checkpoints, command lines) is reported with one of these:
// it carries where the problem is, what is wrong and what was expected. `src/cli` catches it
// once and prints `error: FILE:LINE:COL: what is wrong (what was expected)` with exit code 2.
#include <stdexcept>
#include <string>

namespace rarl {

struct Location {
  std::string source;  // a file path, "<built-in workcell>", or "--set KEY=VALUE"
  int line = 0;        // 1-based; 0 when the problem has no line (a whole file, an argument)
  int column = 0;      // 1-based; 0 when unknown

  std::string str() const;
};

class InputError : public std::runtime_error {
 public:
  InputError(Location where, std::string problem, std::string expected = {});

  const Location& where() const { return where_; }
  const std::string& problem() const { return problem_; }
  const std::string& expected() const { return expected_; }

 private:
  Location where_;
  std::string problem_;
  std::string expected_;
};

}  // namespace rarl
