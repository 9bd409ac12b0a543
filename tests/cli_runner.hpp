#pragma once
// Runs the `rarl` binary as a user would and captures what it printed.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rarl::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;

  std::vector<nlohmann::json> json_lines() const {
    std::vector<nlohmann::json> lines;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
    return lines;
  }
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline CliResult run_rarl(const std::vector<std::string>& args) {
  static int counter = 0;
  const std::string err_file = ::testing::TempDir() + "rarl_stderr_" + std::to_string(getpid()) + "_" + std::to_string(++counter);
  std::string cmd = shell_quote(RARL_BIN);
  // append() rather than operator+: GCC 12 warns falsely (-Wrestrict) on "literal" + string.
  for (const auto& a : args) cmd.append(" ").append(shell_quote(a));
  cmd.append(" 2>").append(shell_quote(err_file)).append(" </dev/null");
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  std::remove(err_file.c_str());
  return r;
}

}  // namespace rarl::testing
