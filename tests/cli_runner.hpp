#pragma once
// Runs the `rarl` binary as a user would and captures what it printed.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "temp_folder.hpp"

extern char** environ;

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

// `env`: NAME=VALUE settings added to the environment it runs in.
inline CliResult run_rarl(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
  static int counter = 0;
  const std::string err_file = (temp_root() / ("rarl_stderr_" + std::to_string(++counter))).string();
  std::string cmd = env.empty() ? std::string() : std::string("env");
  for (const auto& e : env) cmd.append(" ").append(shell_quote(e));
  cmd.append(env.empty() ? "" : " ").append(shell_quote(RARL_BIN));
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

// `rarl ARGS` in the background: its stdout to `out`, its stderr to `err` (thrown away by
// default), with the settings `env` (NAME=VALUE) added to its environment.
inline pid_t spawn_rarl(const std::vector<std::string>& args, const std::string& out = "/dev/null",
                        const std::vector<std::string>& env = {}, const std::string& err = "/dev/null") {
  std::vector<std::string> all = {RARL_BIN};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&io, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> vars(env);
  for (char** e = environ; *e; ++e) vars.push_back(*e);  // the first of a name wins: the given ones
  std::vector<char*> envp;
  for (auto& v : vars) envp.push_back(v.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  posix_spawn(&pid, RARL_BIN, &io, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&io);
  return pid;
}

// An empty folder of its own under the test process's temporary folder.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto p = temp_root() / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace rarl::testing
